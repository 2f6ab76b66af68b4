# The granflow command line: help, --set, --print-parameters and one case per kind of bad input.
set(G ${CMAKE_BINARY_DIR}/granflow)
set(P ${CMAKE_SOURCE_DIR}/parameter_files)

granflow_add_cli_tests(EXIT_CODE 0 LABEL cli COMMAND ${G} TESTS
  cli_help "--help" "rheology"
  cli_rheology_help "rheology --help" "--p-star.*--pg-star.*--Bo.*--gdot.*--pressure")
granflow_add_cli_test(NAME cli_no_command EXIT_CODE 2 LABEL cli
  MATCH "subcommand" COMMAND ${G})
granflow_add_cli_test(NAME cli_unknown_command EXIT_CODE 2 LABEL cli
  MATCH "error" COMMAND ${G} frobnicate)

granflow_add_cli_tests(EXIT_CODE 0 LABEL cli COMMAND ${G} rheology TESTS
  # The README example: the seven values with >= 10 significant digits (thesis defaults, dry
  # mu_o = 0.16; expected values hand-computed from Eqs. 2.12-2.22 and 3.4).
  cli_rheology_readme_example "--I 0.001 --p-star 0.002 --pg-star 5 --Bo 0.3"
  "mu = 0\\.21885767867[0-9]*\nmu_I = 0\\.16338028169[0-9]*\nf_q = 0\\.98607532701[0-9]*\nf_p = 0\\.95285954792[0-9]*\nf_g = 0\\.98937101931[0-9]*\nf_c = 1\\.441\nphi = 0\\.64665891388[0-9]*\n"
  # Dimensional input with the wet material file: I, p*, p_g*, Bo of the thesis material.
  cli_rheology_dimensional "'${P}/rheology_example.prm' --gdot 0.5 --pressure 400"
  "I = 0\\.00245967477525[0-9]*\np_star = 0\\.00733333333333[0-9]*\npg_star = 9\\.266981744[0-9]*\nBo = 0\\.067093896229[0-9]*\neta_s = "
  # --set overrides the file (and the defaults): mu_o = 0.2 with every correction off.
  cli_set_override "--set Rheology/Model=constant --set Rheology/Friction/mu_o=0.2 --I 0.01 --p-star 0.001 --pg-star 3 --Bo 0"
  "^mu = 0\\.2\n"
  cli_set_after_file "'${P}/rheology_example.prm' --set 'Rheology/Friction/Cohesion correction=false' --I 0.01 --p-star 0.001 --pg-star 3 --Bo 2"
  "f_c = 1\n"
  # --print-parameters: every entry with default, allowed range and help (units).
  cli_print_parameters "--print-parameters"
  "Creep inertial number I\\* \\[-\\][^#]*# Default: 4\\.85e-05\n *# Allowed: \\[Double 0\\.\\.\\.MAX_DOUBLE \\(inclusive\\)\\]\n *set I_star = 4\\.85e-05"
  cli_print_parameters_with_file "'${P}/rheology_example.prm' --print-parameters" "set mu_o = 0\\.15")

# Bad input, one case per kind: each exits 2 and names the entry, the value and the range.
granflow_add_cli_tests(EXIT_CODE 2 LABEL cli COMMAND ${G} rheology
  AFTER --I 0.01 --p-star 0 --pg-star 1 --Bo 0
  TESTS
  cli_bad_unknown_parameter "--set Rheology/Friction/mu_zero=0.1" "unknown parameter 'Rheology/Friction/mu_zero'"
  cli_bad_unknown_subsection "--set Rheology/Frction/mu_o=0.1" "unknown subsection 'Frction'"
  cli_bad_value_type "--set Rheology/Friction/mu_o=abc" "Invalid value 'abc' for parameter 'Rheology/Friction/mu_o'.*Double 0"
  cli_bad_value_range "--set 'Rheology/Material/Contact angle=120'" "Invalid value '120' for parameter 'Rheology/Material/Contact angle'.*0\\.\\.\\.90"
  cli_bad_selection "--set Rheology/Model=Bingham" "Invalid value 'Bingham' for parameter 'Rheology/Model'.*constant\\|mu\\(I\\)\\|generalized"
  cli_bad_strictly_positive "--set 'Rheology/Material/Contact stiffness=0'" "'Rheology/Material/Contact stiffness' = 0 is out of range: it must be > 0"
  cli_bad_viscosity_bounds "--set 'Rheology/Regularization/Maximum viscosity=1e-4'" "Maximum viscosity.*must exceed"
  cli_bad_missing_file "no_such_file.prm" "Cannot open parameter file 'no_such_file.prm'"
  cli_bad_file_entry "'${CMAKE_CURRENT_SOURCE_DIR}/bad_entry.prm'" "bad_entry.prm.*Viscosity model"
  cli_bad_file_value "'${CMAKE_CURRENT_SOURCE_DIR}/bad_value.prm'" "bad_value.prm.*-0\\.3")
granflow_add_cli_tests(EXIT_CODE 2 LABEL cli COMMAND ${G} rheology TESTS
  cli_bad_negative_pressure "--gdot 1 --pressure -5" "--pressure = -5 is invalid"
  cli_bad_negative_gdot "--gdot -1 --pressure 5" "--gdot = -1 is invalid"
  cli_bad_nan "--I nan --p-star 0 --pg-star 1 --Bo 0" "--I = nan is invalid"
  cli_bad_mixed_state "--I 0.01 --gdot 1" "either the dimensionless state"
  cli_bad_incomplete_state "--I 0.01 --p-star 0.001" "needs all four")

# Model = nonlocal: the local part of the fluidity model, here glass-bead mu(I) at I = I_0:
# mu = mu_s + (mu_2 - mu_s) / 2 = 0.5127
granflow_add_cli_test(NAME cli_rheology_nonlocal_local_part EXIT_CODE 0 LABEL cli
  MATCH "^mu = 0\\.5127\n"
  COMMAND ${G} rheology --set "Rheology/Model=nonlocal" --I 0.278 --p-star 0.001 --pg-star 3 --Bo 0)
granflow_add_cli_test(NAME cli_bad_nonlocal_friction EXIT_CODE 2 LABEL cli
  MATCH "'Rheology/Nonlocal/mu_2' = 0\\.3 is out of range: it must exceed 'mu_s' = 0\\.3819"
  COMMAND ${G} rheology --set "Rheology/Nonlocal/mu_2=0.3" --I 0.01 --p-star 0 --pg-star 1 --Bo 0)
granflow_tests_without_plots()
