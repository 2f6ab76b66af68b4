# Continuum solver: verification (Couette, manufactured solution, Jacobian), regression against a
# fine-mesh reference, physics sanity, MPI, bad input.
# In a PETSc build (-DGRANFLOW_USE_PETSC=ON) the unit tests carry the label petsc instead: CI
# runs them there (scripts/run_petsc_tests.sh, `ctest -L petsc`). (One label: the discovered
# tests' properties do not take a list.)
set(_label solver)
if(GRANFLOW_USE_PETSC)
  set(_label petsc)
endif()
granflow_add_gtest(solver_test SOURCES solver_test.cc
  LIBRARIES granflow_solver GTest::gtest LABEL ${_label} DISCOVERY_TIMEOUT 60
  DEFINITIONS GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
              GRANFLOW_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")

find_program(GRANFLOW_MPIEXEC NAMES mpirun mpiexec)
if(GRANFLOW_MPIEXEC)
  add_test(NAME solver_mpi_two_ranks
    COMMAND ${GRANFLOW_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
            $<TARGET_FILE:solver_test> --gtest_filter=Mpi.*)
  set_tests_properties(solver_mpi_two_ranks PROPERTIES LABELS solver TIMEOUT 120)
  # The CLI solve under MPI: 2 ranks give the torque and band of the 1-rank run of the same
  # file (level 0 of solver_cli_refine) to 1e-6 relative.
  set(_one ${CMAKE_CURRENT_BINARY_DIR}/output/cli_refine/level_0/summary.json)
  granflow_two_rank_checks(_checks ${_one}
                           ${CMAKE_CURRENT_BINARY_DIR}/output/cli_two_ranks/summary.json)
  granflow_add_number_test(NAME solver_cli_solve_two_ranks LABEL solver CHECKS ${_checks}
    COMMAND ${GRANFLOW_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
            ${CMAKE_BINARY_DIR}/granflow solve ${CMAKE_SOURCE_DIR}/parameter_files/refinement_study.prm
            --set "Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/output/cli_two_ranks"
            --set "Output/Quiet=true" --set "Output/Write fields=false")
  set_tests_properties(solver_cli_solve_two_ranks PROPERTIES TIMEOUT 120 PROCESSORS 2
    FIXTURES_REQUIRED solver_cli_refine)
  # Full mode (u_r, u_theta, u_z, p) through the command line on 2 ranks: at 0.01 rev/s the
  # secondary flow is negligible, so torque and band are those of the swirl solve (level 0
  # above) within 1% (as SplitBottom.SwirlAndFullModesAgree on one rank), and the wall torques
  # balance (the convective flux of angular momentum through the walls is zero).
  set(_full ${CMAKE_CURRENT_BINARY_DIR}/output/cli_full_two_ranks/summary.json)
  granflow_add_number_test(NAME solver_cli_full_mode_two_ranks LABEL solver
    CHECKS --near json:${_full}:mpi_ranks 2 0 --match "full mode"
      --max json:${_full}:torque_relative_imbalance 1e-3
      --same json:${_full}:torque_rotating_Nm json:${_one}:torque_rotating_Nm 1%
      --same json:${_full}:R_c_mid_height_m json:${_one}:R_c_mid_height_m 1%
      --same json:${_full}:W_mid_height_m json:${_one}:W_mid_height_m 1%
    COMMAND ${GRANFLOW_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
            ${CMAKE_BINARY_DIR}/granflow solve ${CMAKE_SOURCE_DIR}/parameter_files/refinement_study.prm
            --set "Mode=full" --set "Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/output/cli_full_two_ranks"
            --set "Output/Write fields=false")
  set_tests_properties(solver_cli_full_mode_two_ranks PROPERTIES TIMEOUT 300 PROCESSORS 2
    FIXTURES_REQUIRED solver_cli_refine)
endif()

# Command line: the main job runs; bad input exits 2 naming the parameter; no convergence exits 3.
set(G ${CMAKE_BINARY_DIR}/granflow)
set(P ${CMAKE_SOURCE_DIR}/parameter_files)
set(O ${CMAKE_CURRENT_BINARY_DIR}/output)
# The main job and the refinement study against stored references. The numbers are those of
#   granflow solve parameter_files/split_bottom_dry.prm            (= level 1 of the study)
#   granflow refine parameter_files/refinement_study.prm --levels 2
# (docs/validation.md lists the same run). Tolerances: torque 1e-5 relative, band centre and
# width 1 um; the runs are deterministic and converge to residual 1e-11, so only a changed
# discretization or rheology moves them (a factor 2 in gdot halves the torque, one more mesh
# level moves the torque by 3.5e-4 relative).
set(_dry ${O}/cli_dry/summary.json)
granflow_add_number_test(NAME solver_cli_solve_dry LABEL solver
  CHECKS --match "converged in [0-9]+ Newton steps"
    --near json:${_dry}:torque_rotating_Nm 0.060824865872751 1e-3%
    --max json:${_dry}:torque_relative_imbalance 1e-10
    --near json:${_dry}:R_c_mid_height_m 0.075683811244871 1e-6
    --near json:${_dry}:W_mid_height_m 0.011907565965098 1e-6
    --near json:${_dry}:R_c_surface_m 0.073030533758036 1e-6
    --near json:${_dry}:W_surface_m 0.013927433130483 1e-6
  COMMAND ${G} solve ${P}/split_bottom_dry.prm --set "Output/Directory=${O}/cli_dry")
# The creep rate law in a solve: exponent n = 2 with Omega_ref = Omega / 2 (Omega = 2 pi 0.01
# rad/s, half of it exactly representable) is the constant-I* solve with I_star = 4.85e-5 x 2^2
# = 1.94e-4: the same numbers (tolerance 0; the effective I* is bit-equal), and a different
# solve than the default I* = 4.85e-5 (level 0 of solver_cli_refine, torque 0.0608037 N m; seen
# 0.0529357 N m, asserted below 0.057):
# the creep factor is applied. A planar cell has no rotation rate: the law is refused there.
set(_law ${O}/cli_creep_law/summary.json)
set(_const ${O}/cli_creep_constant/summary.json)
granflow_add_number_test(NAME solver_cli_creep_constant LABEL solver
  CHECKS --match "converged"
  COMMAND ${G} solve ${P}/refinement_study.prm --set "Rheology/Friction/I_star=1.94e-4"
          --set "Output/Directory=${O}/cli_creep_constant" --set "Output/Write fields=false")
set_tests_properties(solver_cli_creep_constant PROPERTIES FIXTURES_SETUP solver_creep_constant)
set(_law_checks)
foreach(key torque_rotating_Nm torque_static_Nm newton_iterations final_residual R_c_mid_height_m
        W_mid_height_m R_c_surface_m W_surface_m)
  list(APPEND _law_checks --same json:${_law}:${key} json:${_const}:${key} 0)
endforeach()
granflow_add_number_test(NAME solver_cli_creep_rate_law LABEL solver
  CHECKS ${_law_checks} --max json:${_law}:torque_rotating_Nm 0.057
  COMMAND ${G} solve ${P}/refinement_study.prm --set "Rheology/Friction/Creep rate exponent=2"
          --set "Rheology/Friction/Creep reference rate=0.031415926535897934"
          --set "Output/Directory=${O}/cli_creep_law" --set "Output/Write fields=false")
set_tests_properties(solver_cli_creep_rate_law PROPERTIES FIXTURES_REQUIRED solver_creep_constant)
granflow_add_cli_tests(EXIT_CODE 2 LABEL solver COMMAND ${G} solve TESTS
  solver_cli_creep_rate_law_planar "'${P}/split_bottom_planar.prm' --set 'Rheology/Friction/Creep rate exponent=1' --set 'Output/Directory=${O}/cli_creep_planar'"
  "needs the imposed rotation rate")
set(_ref ${O}/cli_refine/refinement.csv)
granflow_add_number_test(NAME solver_cli_refine LABEL solver
  CHECKS --match "converged"
    --near csv:${_ref}:torque:0 0.06080372413 1e-3% --near csv:${_ref}:torque:1 0.06082486587 1e-3%
    --near csv:${_ref}:R_c_half:0 0.07569461911 1e-6 --near csv:${_ref}:R_c_half:1 0.07568381124 1e-6
    --near csv:${_ref}:W_surface:0 0.0139311788 1e-6 --near csv:${_ref}:W_surface:1 0.01392743313 1e-6
    --same csv:${_ref}:torque:0 csv:${_ref}:torque:1 0.1%
  COMMAND ${G} refine ${P}/refinement_study.prm --levels 2 --set "Output/Directory=${O}/cli_refine"
          --set "Output/Write fields=false")
set_tests_properties(solver_cli_refine PROPERTIES FIXTURES_SETUP solver_cli_refine)
granflow_add_cli_tests(EXIT_CODE 2 LABEL solver COMMAND ${G} solve ${P}/split_bottom_dry.prm
  AFTER --set "Output/Directory=${O}/bad" TESTS
  solver_cli_split_outside "--set 'Geometry/Split radius=0.12'" "Geometry/Split radius"
  solver_cli_split_inside "--set 'Geometry/Split radius=0.01'" "Geometry/Split radius"
  solver_cli_height_zero "--set 'Geometry/Filling height=0'" "Geometry/Filling height"
  solver_cli_negative_stiffness "--set 'Rheology/Material/Contact stiffness=-120'" "Contact stiffness"
  solver_cli_zero_regularization "--set 'Rheology/Regularization/Strain rate floor=0'" "Strain rate floor")
granflow_add_cli_tests(EXIT_CODE 3 LABEL solver COMMAND ${G} solve TESTS
  solver_cli_not_converged "'${P}/refinement_study.prm' --set 'Nonlinear solver/Maximum iterations=1' --set 'Output/Directory=${O}/not_converged_cli'"
  "did not converge.*Try")
# Adaptive refinement (Mesh/Adaptive refinement), parameter_files/refinement_adaptive.prm
# with 2 cycles (246 cells, 1063 DoFs at cycle 0; about 5 s per run). Strategy 'fixed number',
# Refine fraction 0.3: each cycle refines round(0.3 N) cells, N -> N + 3 round(0.3 N) plus the
# few cells of the 2:1 balance (seen +0 and +6), so cells and Q2 DoFs grow by a factor 1.8-2.0
# per cycle (seen 1.90, 1.91). The band indicator puts the new cells into the band: cells per
# area inside |r - R_c(z)| < W(z) over those outside grow from 1.75 (cycle 0, graded mesh) to
# 10.0 (cycle 2), 669 of the 894 cells (75 %) lie in it. The band centre at H/2 moves from
# 75.845 mm (cycle 0, 0.170 mm off level 3 of the graded study, 75.675 mm,
# tests/solver/data/split_bottom_dry_reference.csv) by 0.129 mm towards it (asserted: by less
# than 0.2 mm, and to within 0.06 mm of the reference). The warm start (Newton from the
# transferred solution, final stage only) takes 6 Newton steps instead of the 15 of cycle 0.
set(_ad ${O}/cli_adaptive/refinement.csv)
granflow_add_number_test(NAME solver_cli_adaptive LABEL solver
  CHECKS --match "adaptive cycle 2 / 2"
    --near csv:${_ad}:n_cells:0 246 0 --near csv:${_ad}:n_dofs:0 1063 0
    --min csv:${_ad}:n_cells:1 468 --max csv:${_ad}:n_cells:1 492
    --min csv:${_ad}:n_cells:2 888 --max csv:${_ad}:n_cells:2 933
    --min csv:${_ad}:n_dofs:1 1913 --max csv:${_ad}:n_dofs:1 2126
    --min csv:${_ad}:n_dofs:2 3638 --max csv:${_ad}:n_dofs:2 4042
    --max csv:${_ad}:band_cell_density_ratio:0 3 --min csv:${_ad}:band_cell_density_ratio:2 5
    --min csv:${_ad}:cells_in_band:2 447
    --near csv:${_ad}:R_c_half:0 0.07567537296 0.0002
    --near csv:${_ad}:R_c_half:2 0.07567537296 0.00006
    --same csv:${_ad}:R_c_half:2 csv:${_ad}:R_c_half:0 0.0002
    --near csv:${_ad}:R_c_surface:2 0.07302209124 0.00006
    --near csv:${_ad}:W_quarter:2 0.008091531781 0.00006
    --max csv:${_ad}:newton_iterations:1 8 --max csv:${_ad}:newton_iterations:2 8
    --file ${O}/cli_adaptive/solution_cycles.pvd --file ${O}/cli_adaptive/solution_cycle_2.pvtu
    --file ${O}/cli_adaptive/summary.json
  COMMAND ${G} solve ${P}/refinement_adaptive.prm --set "Mesh/Adaptive refinement/Cycles=2"
          --set "Output/Directory=${O}/cli_adaptive")
set_tests_properties(solver_cli_adaptive PROPERTIES FIXTURES_SETUP solver_cli_adaptive)
if(GRANFLOW_MPIEXEC)
  # The same on 2 ranks: the same cells and DoFs in every cycle, torque and band to 1e-6
  # relative (seen 1e-10: the marking thresholds are global, only round-off differs).
  set(_ad2 ${O}/cli_adaptive_two_ranks/refinement.csv)
  set(_ad_checks)
  foreach(row 0 1 2)
    list(APPEND _ad_checks --same csv:${_ad2}:n_cells:${row} csv:${_ad}:n_cells:${row} 0
                           --same csv:${_ad2}:n_dofs:${row} csv:${_ad}:n_dofs:${row} 0)
    foreach(column torque R_c_quarter W_quarter R_c_half W_half R_c_surface W_surface)
      list(APPEND _ad_checks --same csv:${_ad2}:${column}:${row} csv:${_ad}:${column}:${row} 1e-4%)
    endforeach()
  endforeach()
  granflow_add_number_test(NAME solver_cli_adaptive_two_ranks LABEL solver
    CHECKS ${_ad_checks}
    COMMAND ${GRANFLOW_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
            ${G} solve ${P}/refinement_adaptive.prm --set "Mesh/Adaptive refinement/Cycles=2"
            --set "Output/Directory=${O}/cli_adaptive_two_ranks" --set "Output/Quiet=true"
            --set "Output/Write fields=false")
  set_tests_properties(solver_cli_adaptive_two_ranks PROPERTIES TIMEOUT 120 PROCESSORS 2
    FIXTURES_REQUIRED solver_cli_adaptive)
endif()
# Cycle 0 converges within 5 Newton steps per stage, the warm start of cycle 1 needs 6: the
# run stops there, says which cycle failed and exits 3.
granflow_add_cli_test(NAME solver_cli_adaptive_not_converged EXIT_CODE 3 LABEL solver
  MATCH "adaptive refinement cycle 1 of 2.*did not converge.*Try"
  COMMAND ${G} solve ${P}/refinement_adaptive.prm --set "Mesh/Adaptive refinement/Cycles=2"
          --set "Nonlinear solver/Maximum iterations=5" --set "Output/Write fields=false"
          --set "Output/Directory=${O}/adaptive_not_converged")
granflow_add_cli_tests(EXIT_CODE 2 LABEL solver COMMAND ${G} solve ${P}/refinement_adaptive.prm
  AFTER --set "Output/Directory=${O}/bad" TESTS
  solver_cli_adaptive_full_model "--set 'Mesh/Adaptive refinement/Cycles=2' --set 'Flow model=full'"
  "Mesh/Adaptive refinement/Cycles' = 2 is not available with 'Flow model' = full"
  solver_cli_adaptive_metis "--set 'Mesh/Adaptive refinement/Cycles=2' --set Mesh/Partitioner=metis"
  "Cycles' = 2 needs 'Mesh/Partitioner' = p4est"
  solver_cli_adaptive_fractions "--set 'Mesh/Adaptive refinement/Coarsen fraction=0.8'"
  "Mesh/Adaptive refinement/Coarsen fraction.*1 - 'Refine fraction'")
granflow_tests_without_plots()
