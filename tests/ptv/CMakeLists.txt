# granflow_ptv: unit tests (GoogleTest) and `granflow ptv` command-line tests on the synthetic
# data set shipped in data/ (regenerated and compared byte for byte, then analysed and checked).
granflow_add_gtest(ptv_test SOURCES ptv_test.cc LIBRARIES granflow_ptv GTest::gtest_main LABEL ptv
  DEFINITIONS GRANFLOW_PTV_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

add_executable(ptv_check_surface_band check_surface_band.cc)

set(G ${CMAKE_BINARY_DIR}/granflow)
set(P ${CMAKE_SOURCE_DIR}/parameter_files/ptv_synthetic.prm)
set(D ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(OUT ${CMAKE_CURRENT_BINARY_DIR})

# The shipped detections are exactly what --generate-synthetic makes from the example file.
granflow_add_cli_test(NAME ptv_cli_generate_synthetic EXIT_CODE 0 LABEL ptv
  MATCH "wrote 11488 detections of 60 frames"
  COMMAND ${G} ptv ${P} --generate-synthetic ${OUT}/regenerated_detections.csv)
set_tests_properties(ptv_cli_generate_synthetic PROPERTIES FIXTURES_SETUP ptv_regenerated)
add_test(NAME ptv_cli_shipped_data_reproducible
  COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/regenerated_detections.csv
          ${D}/synthetic_detections.csv)
set_tests_properties(ptv_cli_shipped_data_reproducible PROPERTIES
  FIXTURES_REQUIRED ptv_regenerated LABELS ptv)

# `granflow ptv` on the shipped data set (the example file reads it relative to itself), then
# surface_band.csv is checked against the truth: R_c = 65 mm, W = 12 mm, slip = 0.15,
# f_e = f / 0.95 = 0.0315789 rev/s, each within 3 standard errors.
granflow_add_cli_test(NAME ptv_cli_synthetic EXIT_CODE 0 LABEL ptv
  MATCH "Eq\\. 7\\.6 fit to [0-9]+ bins: R_c = 0\\.06[45][0-9]*.*wrote .*surface_band\\.csv"
  COMMAND ${G} ptv ${P} --set "Output/Directory=${OUT}/ptv_synthetic")
set_tests_properties(ptv_cli_synthetic PROPERTIES FIXTURES_SETUP ptv_synthetic_run)
add_test(NAME ptv_cli_surface_band_values
  COMMAND ptv_check_surface_band ${OUT}/ptv_synthetic/surface_band.csv
          0.065 0.012 0.15 0.031578947368421)
set_tests_properties(ptv_cli_surface_band_values PROPERTIES
  FIXTURES_REQUIRED ptv_synthetic_run LABELS ptv)

# Help, parameters and bad input (exit 2, naming the parameter or column).
granflow_add_cli_test(NAME ptv_cli_help EXIT_CODE 0 LABEL ptv
  MATCH "--generate-synthetic" COMMAND ${G} ptv --help)
granflow_add_cli_test(NAME ptv_cli_print_parameters EXIT_CODE 0 LABEL ptv
  MATCH "Camera frame rate \\[1/s\\][^#]*# Default: 120"
  COMMAND ${G} ptv --print-parameters)
granflow_add_cli_test(NAME ptv_cli_no_file EXIT_CODE 2 LABEL ptv
  MATCH "parameter file is required" COMMAND ${G} ptv)
granflow_add_cli_test(NAME ptv_cli_bad_frame_rate EXIT_CODE 2 LABEL ptv
  MATCH "'Input/Frame rate' = 0 is out of range: it must be > 0"
  COMMAND ${G} ptv ${P} --set "Input/Frame rate=0")
granflow_add_cli_test(NAME ptv_cli_bad_pixel_size EXIT_CODE 2 LABEL ptv
  MATCH "Invalid value '-2e-4' for parameter 'Input/Pixel size'"
  COMMAND ${G} ptv ${P} --set "Input/Pixel size=-2e-4")
granflow_add_cli_test(NAME ptv_cli_missing_column EXIT_CODE 2 LABEL ptv
  MATCH "missing_y_detections\\.csv' has no column 'y'"
  COMMAND ${G} ptv ${P} --set "Input/Detections file=${D}/missing_y_detections.csv"
          --set "Output/Directory=${OUT}/ptv_bad")
granflow_add_cli_test(NAME ptv_cli_missing_file EXIT_CODE 2 LABEL ptv
  MATCH "Cannot open detections file.*Input/Detections file"
  COMMAND ${G} ptv ${P} --set "Input/Detections file=no_such.csv")

# The template for measured data stays a valid parameter file.
granflow_add_cli_test(NAME ptv_cli_dry_template EXIT_CODE 0 LABEL ptv
  MATCH "set Model *= erf\n"
  COMMAND ${G} ptv ${CMAKE_SOURCE_DIR}/parameter_files/ptv_dry_experiment.prm --print-parameters)
# ... and runs on the shipped synthetic data (its slip makes Eq. 7.3 misfit: only the exit code
# and the output are checked here).
granflow_add_cli_test(NAME ptv_cli_dry_template_runs EXIT_CODE 0 LABEL ptv
  MATCH "Eq\\. 7\\.3 fit to [0-9]+ bins"
  COMMAND ${G} ptv ${CMAKE_SOURCE_DIR}/parameter_files/ptv_dry_experiment.prm
          --set "Input/Detections file=${D}/synthetic_detections.csv"
          --set "Output/Directory=${OUT}/ptv_dry_template")
granflow_tests_without_plots()
