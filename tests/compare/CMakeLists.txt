granflow_add_gtest(compare_test SOURCES compare_test.cc
  LIBRARIES granflow_compare GTest::gtest_main LABEL compare
  DEFINITIONS GRANFLOW_COMPARE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
              GRANFLOW_COMPARE_TEST_WORK="${CMAKE_CURRENT_BINARY_DIR}")

# The command: CSV/JSON written, statistics printed, plot made (matplotlib is a dependency).
set(D ${CMAKE_CURRENT_SOURCE_DIR}/data)
granflow_add_cli_test(NAME compare_cli_dem EXIT_CODE 0 LABEL compare
  MATCH "compare: 7 heights, max \\|dR_c\\| = 1 mm, rms \\|dR_c\\| = 1 mm, mean relative width error = 0\\.0909"
  COMMAND ${CMAKE_BINARY_DIR}/granflow compare --continuum ${D}/continuum --dem ${D}/dem
          --experiment ${D}/surface_band.csv --out ${CMAKE_CURRENT_BINARY_DIR}/out_dem)
# The files of that run, against the hand-computed comparison of the two synthetic tables
# (continuum R_c = 85 mm - 0.3 z, W = 2 mm + 0.15 z; DEM R_c = 86 mm - 0.3 z, W = 2.2 mm +
# 0.165 z): 7 common heights (z = 5 ... 35 mm), dR_c = -1 mm and |dW|/W_dem = 1/11 at each.
set(_cmp ${CMAKE_CURRENT_BINARY_DIR}/out_dem)
granflow_add_number_test(NAME compare_cli_outputs LABEL compare
  CHECKS --near json:${_cmp}/comparison.json:n_common_heights 7 0
    --near json:${_cmp}/comparison.json:max_abs_dR_c_m 0.001 1e-12
    --near json:${_cmp}/comparison.json:rms_dR_c_m 0.001 1e-12
    --near json:${_cmp}/comparison.json:mean_relative_width_error 0.0909090909091 1e-12
    --near csv:${_cmp}/comparison.csv:z:0 0.005 1e-9
    --near csv:${_cmp}/comparison.csv:R_c_dem:0 0.0845 1e-9
    --near csv:${_cmp}/comparison.csv:W_dem:0 0.003025 1e-9
    --near csv:${_cmp}/comparison.csv:dR_c:6 -0.001 1e-9
    --near csv:${_cmp}/comparison.csv:W_relative_error:6 0.0909090909091 1e-9
    --file ${_cmp}/comparison.png)
set_tests_properties(compare_cli_dem PROPERTIES FIXTURES_SETUP compare_dem)
set_tests_properties(compare_cli_outputs PROPERTIES FIXTURES_REQUIRED compare_dem)
granflow_add_cli_test(NAME compare_cli_needs_reference EXIT_CODE 2 LABEL compare
  MATCH "give --dem DIR and/or --experiment FILE"
  COMMAND ${CMAKE_BINARY_DIR}/granflow compare --continuum ${D}/continuum --out ${CMAKE_CURRENT_BINARY_DIR}/out_x)
granflow_add_cli_test(NAME compare_cli_missing_band EXIT_CODE 2 LABEL compare
  MATCH "--dem '.*': no dem_shear_band.csv"
  COMMAND ${CMAKE_BINARY_DIR}/granflow compare --continuum ${D}/continuum --dem ${D} --out ${CMAKE_CURRENT_BINARY_DIR}/out_y)

# A PTV surface band (granflow ptv on the shipped synthetic detections) next to a continuum run.
if(GRANFLOW_WITH_PTV)
  add_test(NAME compare_ptv_surface_band
    COMMAND ${CMAKE_BINARY_DIR}/granflow ptv ${CMAKE_SOURCE_DIR}/parameter_files/ptv_synthetic.prm
            --set "Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/ptv")
  # synthetic truth R_c = 65 mm; continuum test band surface R_c = 73 mm: dR_c = +8 mm
  granflow_add_cli_test(NAME compare_cli_ptv_experiment EXIT_CODE 0 LABEL compare
    MATCH "compare: 9 heights"
    COMMAND ${CMAKE_BINARY_DIR}/granflow compare --continuum ${D}/continuum
            --experiment ${CMAKE_CURRENT_BINARY_DIR}/ptv/surface_band.csv
            --out ${CMAKE_CURRENT_BINARY_DIR}/out_ptv)
  add_test(NAME compare_ptv_json
    COMMAND ${CMAKE_COMMAND} -DJSON=${CMAKE_CURRENT_BINARY_DIR}/out_ptv/comparison.json
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_ptv_json.cmake)
  set_tests_properties(compare_ptv_surface_band compare_ptv_json PROPERTIES LABELS compare)
  set_tests_properties(compare_cli_ptv_experiment PROPERTIES DEPENDS compare_ptv_surface_band)
  set_tests_properties(compare_ptv_json PROPERTIES DEPENDS compare_cli_ptv_experiment)
endif()
