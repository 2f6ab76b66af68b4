# Run `granflow migrate` on PRM (shortened) into OUT and check liquid_front.csv, summary.json and
# (when python3 with matplotlib is there) liquid_front.png.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${GRANFLOW} migrate ${PRM}
    --set "Time/End time=10" --set "Output/Directory=${OUT}" --set "Output/Quiet=true"
  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "granflow migrate exited ${code}\n${out}${err}")
endif()
foreach(f liquid_front.csv conservation.csv summary.json fields.pvd parameters.prm)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "missing ${OUT}/${f}")
  endif()
endforeach()
include(${CMAKE_CURRENT_LIST_DIR}/../csv_rows.cmake)
granflow_csv_rows(${OUT}/liquid_front.csv
  "t,z,band_centre,W,x_c_left,x_c_right,x_peak_left,x_peak_right,Q_max,Q_min" lines)
list(LENGTH lines n)
# 11 output times (t = 0, 1, ..., 10 s) at 2 heights.
if(NOT n EQUAL 22)
  message(FATAL_ERROR "liquid_front.csv has ${n} rows, expected 22")
endif()
# Last row (t = 10 s, z = 12 mm): the front has moved out from the band edge, beyond
# sqrt(1.5) W(12 mm) = 10.1 mm, but not near the wall at 33 mm; Q_max > Q_0 = 0.01.
list(GET lines -1 last)
string(REPLACE "," ";" fields "${last}")
list(GET fields 5 xc)
list(GET fields 8 qmax)
if(NOT (xc GREATER 0.0101 AND xc LESS 0.02))
  message(FATAL_ERROR "x_c_right = ${xc} at t = 10 s, z = 12 mm is outside (10.1, 20) mm")
endif()
if(NOT qmax GREATER 0.01)
  message(FATAL_ERROR "Q_max = ${qmax} is not above Q_0")
endif()
file(READ ${OUT}/summary.json summary)
string(JSON err GET "${summary}" max_relative_conservation_error)
message(STATUS "conservation error ${err}, x_c(10 s, 12 mm) = ${xc} m")
# the scheme conserves the total liquid to round-off (as MigrationConservation asserts)
if(NOT err MATCHES "^[0-9.eE+-]+$" OR err GREATER 1e-12)
  message(FATAL_ERROR "max relative change of the total liquid ${err} exceeds 1e-12")
endif()
if(EXISTS /usr/bin/python3)
  execute_process(COMMAND /usr/bin/python3 -c "import matplotlib" RESULT_VARIABLE has_mpl
    OUTPUT_QUIET ERROR_QUIET)
  if(has_mpl EQUAL 0 AND NOT EXISTS ${OUT}/liquid_front.png)
    message(FATAL_ERROR "missing ${OUT}/liquid_front.png")
  endif()
endif()
