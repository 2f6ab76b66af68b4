# Reliability (issue 8): bad input, faults (SIGKILL, non-convergence), determinism.
# Label `reliability`; every test runs in seconds.
find_program(GRANFLOW_RELIABILITY_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GRANFLOW_RELIABILITY_PYTHON)
  find_program(GRANFLOW_RELIABILITY_PYTHON NAMES python3 REQUIRED)
endif()
set(G ${CMAKE_BINARY_DIR}/granflow)
set(P ${CMAKE_SOURCE_DIR}/parameter_files)
set(S ${CMAKE_CURRENT_SOURCE_DIR})
set(O ${CMAKE_CURRENT_BINARY_DIR})
set(PY ${GRANFLOW_RELIABILITY_PYTHON})

# >= 30 malformed parameter files, values and options over every command (bad_input_cases.txt):
# exit code 2, a message naming the entry, no hang, no result that looks complete.
add_test(NAME reliability_bad_input
  COMMAND ${PY} ${S}/bad_input.py ${G} ${S}/bad_input_cases.txt ${CMAKE_SOURCE_DIR} ${O}/bad_input)

# A coarse dry cell: the machinery is under test, not the solver's accuracy (~1 s per solve).
set(COARSE --set "Mesh/Radial cells=24" --set "Mesh/Vertical cells=10"
           --set "Mesh/Split refinements=1" --set "Output/Quiet=true")

# SIGKILL of a re-run (while solving and while writing) leaves the earlier results intact.
add_test(NAME reliability_solve_killed_keeps_results
  COMMAND ${PY} ${S}/solve_kill.py ${G} ${P}/split_bottom_dry.prm ${O}/solve_kill ${COARSE})

# A solve that cannot converge (one Newton step allowed) into a directory holding a complete
# earlier run: exit 3 with a clear message, no summary.json left claiming convergence.
add_test(NAME reliability_solve_not_converged
  COMMAND bash ${S}/not_converged.sh ${G} ${P}/split_bottom_dry.prm ${O}/not_converged ${COARSE})

# The Newton step criterion at the round-off floor: a tolerance no machine reaches fails
# without it and converges with it (round_off_floor.py says what it asserts).
add_test(NAME reliability_solve_round_off_floor
  COMMAND ${PY} ${S}/round_off_floor.py ${G} ${P}/split_bottom_dry.prm ${O}/round_off_floor
          ${COARSE})

# Determinism: two identical runs give bitwise-identical summary numbers and band tables.
add_test(NAME reliability_solve_deterministic_1_rank
  COMMAND ${PY} ${S}/run_twice.py ${O}/deterministic_1 --dir-entry Output/Directory
          --files shear_band.csv -- ${G} solve ${P}/split_bottom_dry.prm ${COARSE})
# A 5 m deep bed (the issue's exact case, on the file's own mesh): the band leaves the cell;
# those heights are "no band", never a number.
add_test(NAME reliability_solve_band_outside_cell
  COMMAND bash ${S}/no_band.sh ${G} ${P}/split_bottom_dry.prm ${O}/no_band
          --set "Output/Write fields=false")
set(_reliability_tests reliability_bad_input reliability_solve_killed_keeps_results
  reliability_solve_not_converged reliability_solve_round_off_floor
  reliability_solve_deterministic_1_rank
  reliability_solve_band_outside_cell)
find_program(GRANFLOW_RELIABILITY_MPIEXEC NAMES mpirun mpiexec)
if(GRANFLOW_RELIABILITY_MPIEXEC)
  add_test(NAME reliability_solve_deterministic_2_ranks
    COMMAND ${PY} ${S}/run_twice.py ${O}/deterministic_2 --dir-entry Output/Directory
            --files shear_band.csv -- ${GRANFLOW_RELIABILITY_MPIEXEC} --oversubscribe -np 2
            ${G} solve ${P}/split_bottom_dry.prm ${COARSE})
  set_tests_properties(reliability_solve_deterministic_2_ranks PROPERTIES
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1" PROCESSORS 2)
  list(APPEND _reliability_tests reliability_solve_deterministic_2_ranks)
endif()
if(GRANFLOW_WITH_DEM)
  # Two threads, the tiny cell for a short time: energy.csv, torque.csv, summary bitwise.
  add_test(NAME reliability_dem_deterministic_2_threads
    COMMAND ${PY} ${S}/run_twice.py ${O}/dem_deterministic --dir-entry "DEM/Output directory"
            --files energy.csv torque.csv -- ${G} dem ${P}/dem_split_bottom_tiny.prm
            --set "DEM/Threads=2" --set "DEM/End time=0.06"
            --set "DEM/Preparation/Relaxation energy ratio=10"
            --set "DEM/Preparation/Minimum time=0.02" --set "DEM/Output/Progress interval=1000")
  set_tests_properties(reliability_dem_deterministic_2_threads PROPERTIES PROCESSORS 2)
  list(APPEND _reliability_tests reliability_dem_deterministic_2_threads)
endif()
set_tests_properties(${_reliability_tests} PROPERTIES LABELS reliability TIMEOUT 300)
granflow_tests_without_plots()
