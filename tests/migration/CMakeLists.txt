# Liquid migration (Ch. 6): conservation, diffusion against the spreading Gaussian (with order),
# x_c(t -> 0) (Sec. 6.4), drift only against Eq. 6.13, command line and bad input.
granflow_add_gtest(migration_test SOURCES migration_test.cc
  LIBRARIES granflow_migration GTest::gtest_main LABEL migration DISCOVERY_TIMEOUT 60
  DEFINITIONS GRANFLOW_MIGRATION_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

set(G ${CMAKE_BINARY_DIR}/granflow)
set(P ${CMAKE_SOURCE_DIR}/parameter_files)
set(O ${CMAKE_CURRENT_BINARY_DIR}/output)

# The Table 6.1 planar case, shortened to 10 s: liquid_front.csv, summary.json (and the plot).
add_test(NAME migration_cli_planar
  COMMAND ${CMAKE_COMMAND}
    -DGRANFLOW=${G} -DPRM=${P}/migrate_planar.prm -DOUT=${O}/planar
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_migrate.cmake)
set_tests_properties(migration_cli_planar PROPERTIES LABELS migration TIMEOUT 120)

# Every command-line migration run conserves the total liquid to round-off: the number granflow
# migrate prints after "max relative change of the total liquid" must be <= 1e-12 (the finite
# volume scheme is conservative; MigrationConservation asserts the same bound).
granflow_add_number_test(NAME migration_cli_ring_short LABEL migration
  CHECKS --max "out:max relative change of the total liquid ([0-9.eE+-]+)" 1e-12
  COMMAND ${G} migrate ${P}/migrate_ring.prm --set "Time/End time=2" --set "Output/Plot=false"
          --set "Mesh/Cells across=60" --set "Mesh/Cells vertical=12"
          --set "Output/Directory=${O}/ring" --set "Output/Quiet=true")
granflow_add_number_test(NAME migration_cli_ring_band_file LABEL migration
  CHECKS --max "out:max relative change of the total liquid ([0-9.eE+-]+)" 1e-12
  COMMAND ${G} migrate ${P}/migrate_ring.prm --set "Time/End time=2" --set "Output/Plot=false"
          --set "Shear band/Source=shear band file"
          --set "Shear band/Shear band file=${CMAKE_CURRENT_SOURCE_DIR}/data/ring_dry_shear_band.csv"
          --set "Mesh/Cells across=60" --set "Mesh/Cells vertical=12"
          --set "Output/Directory=${O}/ring_band_file" --set "Output/Quiet=true")
granflow_add_cli_tests(EXIT_CODE 2 LABEL migration COMMAND ${G} migrate ${P}/migrate_planar.prm
  AFTER --set "Output/Directory=${O}/bad" TESTS
  migration_bad_diffusivity "--set 'Migration/Liquid diffusivity=-1'" "'Migration/Liquid diffusivity' = -1"
  migration_bad_zero_diffusivity "--set 'Migration/Liquid diffusivity=0'" "'Migration/Liquid diffusivity' = 0"
  migration_bad_time_step "--set 'Time/Time step=0'" "'Time/Time step' = 0"
  migration_bad_negative_time_step "--set 'Time/Time step=-0.1'" "'Time/Time step' = -0.1"
  migration_bad_band_source "--set 'Shear band/Source=shear band file'" "'Shear band/Source'")
# The ring cell driven by a continuum solve first (coarse mesh of refinement_study.prm).
granflow_add_number_test(NAME migration_cli_ring_solve LABEL migration
  CHECKS --match "granflow solve: converged" --max "out:max relative change of the total liquid ([0-9.eE+-]+)" 1e-12
  COMMAND ${G} migrate ${P}/migrate_ring.prm --set "Time/End time=2" --set "Output/Plot=false"
          --set "Shear band/Source=solve"
          --set "Shear band/Flow parameter file=${P}/refinement_study.prm"
          --set "Mesh/Cells across=60" --set "Mesh/Cells vertical=12"
          --set "Output/Directory=${O}/ring_solve" --set "Output/Quiet=true")
# Drift only (Eq. 6.8) in the 1D reduction writes the comparison with Eq. 6.13.
granflow_add_number_test(NAME migration_cli_drift_1d LABEL migration
  CHECKS --max "out:max relative change of the total liquid ([0-9.eE+-]+)" 1e-12
  COMMAND ${G} migrate ${P}/migrate_planar.prm --set "Time/End time=5" --set "Output/Plot=false"
          --set "Migration/Equation=drift" --set "Migration/Reduction=1d"
          --set "Output/Directory=${O}/drift_1d" --set "Output/Quiet=true")
granflow_add_cli_test(NAME migration_bad_drift_2d EXIT_CODE 2 LABEL migration
  MATCH "'Migration/Equation' = drift needs 'Migration/Reduction' = 1d"
  COMMAND ${G} migrate ${P}/migrate_planar.prm --set "Migration/Equation=drift"
          --set "Output/Directory=${O}/bad")
