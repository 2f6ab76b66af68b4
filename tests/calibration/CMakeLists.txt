# Coarse-graining and calibration: unit tests (GoogleTest) and command-line tests.
add_executable(calibration_test cg_test.cc fit_test.cc import_test.cc nonlocal_fit_test.cc)
target_include_directories(calibration_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(calibration_test PRIVATE
  GRANFLOW_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(calibration_test granflow_calibration GTest::gtest_main)
deal_ii_setup_target(calibration_test)
gtest_discover_tests(calibration_test PROPERTIES LABELS calibration)

# Command-line tests: cg on the hand-written MercuryDPM and LAMMPS files, calibrate on a
# synthetic coarse-grained run, and the calibrated block read back by `granflow rheology`.
set(G ${CMAKE_BINARY_DIR}/granflow)
set(D ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(B ${CMAKE_CURRENT_BINARY_DIR})
add_executable(make_synthetic_cg make_synthetic_cg.cc)
target_link_libraries(make_synthetic_cg granflow_rheology)
deal_ii_setup_target(make_synthetic_cg)

granflow_add_cli_test(NAME calibration_cg_mercury EXIT_CODE 0 LABEL calibration
  MATCH "averaged 2 of 2 snapshots"
  COMMAND ${G} cg ${D}/cg_mercury_test.prm --set "Input/Particle file=${D}/mercury.data"
          --set "Input/Contact file=${D}/mercury.fstat" --set "Output/Directory=${B}/cg_mercury")
granflow_add_cli_test(NAME calibration_cg_lammps EXIT_CODE 0 LABEL calibration
  MATCH "averaged 2 of 2 snapshots"
  COMMAND ${G} cg ${D}/cg_lammps_test.prm --set "Input/Particle file=${D}/lammps_particles.dump"
          --set "Input/Contact file=${D}/lammps_contacts.dump" --set "Output/Directory=${B}/cg_lammps")
granflow_add_cli_test(NAME calibration_cg_no_snapshots EXIT_CODE 2 LABEL calibration
  MATCH "matches no file"
  COMMAND ${G} cg ${D}/cg_mercury_test.prm --set "Input/Format=granflow"
          --set "Input/Snapshot files=${B}/does_not_exist/*.h5")
granflow_add_cli_test(NAME calibration_cg_print_parameters EXIT_CODE 0 LABEL calibration
  MATCH "Line integral points per width" COMMAND ${G} cg --print-parameters)

add_test(NAME calibration_make_synthetic_cg COMMAND make_synthetic_cg ${B}/synthetic_cg)
set_tests_properties(calibration_make_synthetic_cg PROPERTIES LABELS calibration
  FIXTURES_SETUP synthetic_cg)
granflow_add_cli_test(NAME calibration_calibrate_synthetic EXIT_CODE 0 LABEL calibration
  MATCH "mu_o +=.*I_o +=.*band heights"
  COMMAND ${G} calibrate ${D}/calibrate_synthetic.prm --set "Input/Dry runs=${B}/synthetic_cg"
          --set "Output/Directory=${B}/synthetic_calibration")
set_tests_properties(calibration_calibrate_synthetic PROPERTIES FIXTURES_REQUIRED synthetic_cg
  FIXTURES_SETUP synthetic_calibration)
granflow_add_cli_test(NAME calibration_calibrated_block_runs EXIT_CODE 0 LABEL calibration
  MATCH "^mu = 0\\.[0-9]+\nmu_I = "
  COMMAND ${G} rheology ${B}/synthetic_calibration/calibrated_rheology.prm
          --I 0.001 --p-star 0.002 --pg-star 5 --Bo 0)
set_tests_properties(calibration_calibrated_block_runs PROPERTIES
  FIXTURES_REQUIRED synthetic_calibration)
granflow_add_cli_test(NAME calibration_calibrate_no_runs EXIT_CODE 2 LABEL calibration
  MATCH "Dry runs" COMMAND ${G} calibrate ${D}/calibrate_synthetic.prm --set "Input/Dry runs=")

# End to end: granflow dem (tiny cell) -> cg -> calibrate (-> solve with the calibrated block).
add_test(NAME calibration_pipeline
  COMMAND ${CMAKE_COMMAND} -DGRANFLOW=${G} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DWORK=${B}/pipeline -DWITH_SOLVER=${GRANFLOW_WITH_SOLVER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/pipeline_test.cmake)
set_tests_properties(calibration_pipeline PROPERTIES LABELS "calibration;pipeline" TIMEOUT 600)

# Fit of the NGF amplitude A to the band widths (needs the nonlocal solver in granflow solve):
# recovers A = 0.6 from synthetic widths of an NGF solve; bad input exits 2 naming the entry.
if(TARGET granflow_nonlocal)
  add_executable(make_ngf_band_cg make_ngf_band_cg.cc)
  target_include_directories(make_ngf_band_cg PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(make_ngf_band_cg granflow_compare granflow_rheology)
  deal_ii_setup_target(make_ngf_band_cg)
  add_test(NAME calibration_nonlocal_fit
    COMMAND ${CMAKE_COMMAND} -DGRANFLOW=${G} -DGENERATOR=$<TARGET_FILE:make_ngf_band_cg>
      -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DWORK=${B}/nonlocal_fit
      -P ${CMAKE_CURRENT_SOURCE_DIR}/nonlocal_fit_test.cmake)
  set_tests_properties(calibration_nonlocal_fit PROPERTIES LABELS "calibration;nonlocal"
    TIMEOUT 300)
endif()
set(NGF_PRM ${D}/calibrate_ngf_synthetic.prm)
granflow_add_cli_test(NAME calibration_nonlocal_fit_bounds_inverted EXIT_CODE 2 LABEL calibration
  MATCH "'Nonlocal fit/A max' = 1 is out of range: it must exceed 'Nonlocal fit/A min' = 2"
  COMMAND ${G} calibrate ${NGF_PRM} --set "Nonlocal fit/A min=2" --set "Nonlocal fit/A max=1"
          --set "Nonlocal fit/Initial A=1.5"
          --set "Nonlocal fit/Continuum parameter file=${CMAKE_SOURCE_DIR}/parameter_files/split_bottom_nonlocal.prm")
granflow_add_cli_test(NAME calibration_nonlocal_fit_missing_file EXIT_CODE 2 LABEL calibration
  MATCH "'Nonlocal fit/Continuum parameter file' = '${B}/no_such.prm': no such file"
  COMMAND ${G} calibrate ${NGF_PRM} --set "Nonlocal fit/Continuum parameter file=${B}/no_such.prm")
granflow_tests_without_plots()
