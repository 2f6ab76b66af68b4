# Mesh files (Mesh/File, meshes/) and METIS partitioning (Mesh/Partitioner), label `meshes`.
# Every solve is the coarse dry cell (24 x 10 coarse cells, one global and one split refinement:
# about 1 s; the disk cell keeps its file's 48 x 20 cells, about 3 s), so the suite stays short.
set(G ${CMAKE_BINARY_DIR}/granflow)
set(P ${CMAKE_SOURCE_DIR}/parameter_files)
set(M ${CMAKE_SOURCE_DIR}/meshes)
set(D ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(O ${CMAKE_CURRENT_BINARY_DIR}/output)
set(COARSE --set "Mesh/Radial cells=24" --set "Mesh/Vertical cells=10"
           --set "Mesh/Split refinements=1" --set "Output/Write fields=false")

# The generated coarse mesh (the reference of the file and METIS tests below).
granflow_add_number_test(NAME meshes_generated_coarse LABEL meshes
  CHECKS --match "converged"
  COMMAND ${G} solve ${P}/split_bottom_dry.prm ${COARSE} --set "Output/Directory=${O}/generated")
set_tests_properties(meshes_generated_coarse PROPERTIES FIXTURES_SETUP meshes_generated)

# The thesis cell from meshes/thesis_cell_coarse.msh (thesis_cell.geo with Nr = 24, Nz = 10) is
# the generated mesh of the same resolution: at each of the 40 band heights R_c and W agree within
# 0.1 mm (seen: identical to ~1e-12 m, the meshes differ only in the round-off of the Gmsh
# vertex coordinates and in the cell numbering), the torque within 1e-6 relative.
set(_gen ${O}/generated)
set(_file ${O}/thesis_file)
set(_band_checks)
foreach(row RANGE 0 39)
  list(APPEND _band_checks --same csv:${_file}/shear_band.csv:R_c:${row}
                                  csv:${_gen}/shear_band.csv:R_c:${row} 1e-4
                           --same csv:${_file}/shear_band.csv:W:${row}
                                  csv:${_gen}/shear_band.csv:W:${row} 1e-4)
endforeach()
granflow_add_number_test(NAME meshes_thesis_file_equals_generated LABEL meshes
  CHECKS --match "converged"
    --same json:${_file}/summary.json:torque_rotating_Nm json:${_gen}/summary.json:torque_rotating_Nm 1e-4%
    --same json:${_file}/summary.json:n_cells json:${_gen}/summary.json:n_cells 0
    ${_band_checks}
  COMMAND ${G} solve ${P}/split_bottom_dry.prm ${COARSE} --set "Mesh/File=${M}/thesis_cell_coarse.msh"
          --set "Output/Directory=${_file}")
set_tests_properties(meshes_thesis_file_equals_generated PROPERTIES
  FIXTURES_REQUIRED meshes_generated FIXTURES_SETUP meshes_thesis_file)

# MSH 4.1 (the same mesh written by gmsh -format msh41) reads to the same mesh as MSH 2.2: the
# same solve to 1e-12 relative.
set(_v41 ${O}/thesis_file_v41)
granflow_add_number_test(NAME meshes_msh41_equals_msh22 LABEL meshes
  CHECKS
    --same json:${_v41}/summary.json:torque_rotating_Nm json:${_file}/summary.json:torque_rotating_Nm 1e-10%
    --same json:${_v41}/summary.json:R_c_surface_m json:${_file}/summary.json:R_c_surface_m 1e-10%
  COMMAND ${G} solve ${P}/split_bottom_dry.prm ${COARSE} --set "Mesh/File=${D}/thesis_cell_coarse_v41.msh"
          --set "Output/Directory=${_v41}")
set_tests_properties(meshes_msh41_equals_msh22 PROPERTIES FIXTURES_REQUIRED meshes_thesis_file)

# A relative Mesh/File in a parameter file is relative to that file's folder (the disk .prm names
# ../meshes/disk_cell.msh), and Fenistein & van Hecke's disk cell (R_i = 0, axis id 5) converges
# with balanced torques. Its surface band centre follows their 5/2 law
# 1 - R_c/R_s = (H/R_s)^(5/2): R_s = 0.085 m, H = 0.034 m give R_c = 0.0763986 m; asserted within
# 1.5 mm, 17 % of the displacement R_s - R_c = 8.6 mm and 1/7 of the band width W(H) = 10 mm (the
# law is an empirical fit to experiments, the local rheology is not expected to match it better
# than that). Seen: 0.076950 m here (one split refinement), 0.076918 m with the file's 3.
set(_disk ${O}/disk_coarse)
granflow_add_number_test(NAME meshes_disk_converges LABEL meshes
  CHECKS --match "converged"
    --near json:${_disk}/summary.json:inner_radius_m 0 0
    --max json:${_disk}/summary.json:torque_relative_imbalance 1e-6
    --near json:${_disk}/summary.json:R_c_surface_m 0.0763986 0.0015
  COMMAND ${G} solve ${P}/split_bottom_disk.prm ${COARSE} --set "Output/Directory=${_disk}"
          --set "Output/Write fields=true")

# Bad mesh files: exit 2, the message names Mesh/File and says what is wrong.
# A mesh file of tests/meshes/data the thesis cell must refuse with exit 2 and MATCH.
function(meshes_bad_file NAME FILE MATCH)
  granflow_add_cli_test(NAME ${NAME} EXIT_CODE 2 LABEL meshes MATCH "${MATCH}"
    COMMAND ${G} solve ${P}/split_bottom_dry.prm ${COARSE} --set "Mesh/File=${D}/${FILE}"
            --set "Output/Directory=${O}/bad")
endfunction()
meshes_bad_file(meshes_bad_missing_file no_such.msh "Mesh/File' = '[^']*no_such.msh': no such file")
meshes_bad_file(meshes_bad_missing_ids mesh_missing_ids.msh
  "boundary ids missing: 3 \\(outer bottom z = 0, r > R_s\\), 4 \\(free surface z = H\\)")
meshes_bad_file(meshes_bad_3d mesh_3d.msh "Mesh/File.*a 3-D mesh")
meshes_bad_file(meshes_bad_inverted mesh_inverted.msh "Mesh/File.*inverted")
granflow_add_cli_test(NAME meshes_bad_span EXIT_CODE 2 LABEL meshes
  MATCH "largest r is 0.11 m, but 'Geometry/Outer radius' = 0.12 m"
  COMMAND ${G} solve ${P}/split_bottom_dry.prm ${COARSE} --set "Mesh/File=${M}/thesis_cell_coarse.msh"
          --set "Geometry/Outer radius=0.12" --set "Output/Directory=${O}/bad")
granflow_add_cli_test(NAME meshes_bad_axis_without_file EXIT_CODE 2 LABEL meshes
  MATCH "Geometry/Inner radius' = 0 is out of range: the generated mesh needs > 0"
  COMMAND ${G} solve ${P}/split_bottom_dry.prm ${COARSE} --set "Geometry/Inner radius=0"
          --set "Output/Directory=${O}/bad")
granflow_add_cli_test(NAME meshes_bad_negative_inner_radius EXIT_CODE 2 LABEL meshes
  MATCH "Geometry/Inner radius' = -0.01 is out of range: it must be >= 0"
  COMMAND ${G} solve ${P}/split_bottom_disk.prm ${COARSE} --set "Geometry/Inner radius=-0.01"
          --set "Output/Directory=${O}/bad")
granflow_add_cli_test(NAME meshes_bad_disk_mesh_in_ring EXIT_CODE 2 LABEL meshes
  MATCH "smallest r is 0 m, but 'Geometry/Inner radius' = 0.0147 m"
  COMMAND ${G} solve ${P}/split_bottom_disk.prm ${COARSE} --set "Geometry/Inner radius=0.0147"
          --set "Output/Directory=${O}/bad")

# METIS partitioning equals p4est: the same solve with Mesh/Partitioner = metis on 1 and 2 ranks
# gives the torques and the band centres at H/2 and H of the p4est solve (the fixture above,
# 1 rank) to 1e-10 relative, as does p4est on 2 ranks (seen: metis 1 rank bit-identical; 2 ranks
# torque 3.5e-14, R_c 1.4e-10 at worst over the 40 heights, the erf fit's round-off). The Newton tolerance is tightened to 1e-12 with the direct
# linear solver, so that the comparison sees the partition and not where the iteration stopped
# (the default 1e-9 leaves differences of ~1e-9 between different DoF orderings).
set(TIGHT --set "Nonlinear solver/Tolerance=1e-12" --set "Linear solver/Type=direct")
set(_p1 ${O}/p4est_1)
granflow_add_number_test(NAME meshes_p4est_tight_1_rank LABEL meshes
  CHECKS --match "converged"
  COMMAND ${G} solve ${P}/split_bottom_dry.prm ${COARSE} ${TIGHT} --set "Output/Directory=${_p1}")
set_tests_properties(meshes_p4est_tight_1_rank PROPERTIES FIXTURES_SETUP meshes_p4est)
set(_metis_runs metis_1)
find_program(GRANFLOW_MESHES_MPIEXEC NAMES mpirun mpiexec)
foreach(run ${_metis_runs} metis_2 p4est_2)
  set(_checks)
  foreach(key torque_rotating_Nm torque_static_Nm R_c_mid_height_m R_c_surface_m)
    list(APPEND _checks --same json:${O}/${run}/summary.json:${key} json:${_p1}/summary.json:${key} 1e-8%)
  endforeach()
  # The widths to 1e-8: the erf fit (fit tolerance) amplifies the round-off of the sampled omega
  # that a different partition gives; p4est's own 2-rank run differs from 1 rank by 4e-9.
  foreach(key W_mid_height_m W_surface_m)
    list(APPEND _checks --same json:${O}/${run}/summary.json:${key} json:${_p1}/summary.json:${key} 1e-6%)
  endforeach()
  set(_partitioner metis)
  if(run STREQUAL p4est_2)
    set(_partitioner p4est)
  endif()
  if(run STREQUAL metis_1)
    set(_launch)
    list(APPEND _checks --same json:${O}/${run}/summary.json:cells_per_rank.0
                               json:${_p1}/summary.json:n_cells 0)
  elseif(GRANFLOW_MESHES_MPIEXEC)
    set(_launch ${GRANFLOW_MESHES_MPIEXEC} --allow-run-as-root --oversubscribe -np 2)
    # METIS balances the cells: each rank owns half of them within 5 %.
    list(APPEND _checks --near json:${O}/${run}/summary.json:mpi_ranks 2 0
                        --same json:${O}/${run}/summary.json:cells_per_rank.0
                               json:${O}/${run}/summary.json:cells_per_rank.1 5%)
  else()
    continue()
  endif()
  granflow_add_number_test(NAME meshes_${run}_equals_p4est LABEL meshes
    CHECKS --match "partitioner ${_partitioner}" ${_checks}
    COMMAND ${_launch} ${G} solve ${P}/split_bottom_dry.prm ${COARSE} ${TIGHT}
            --set "Mesh/Partitioner=${_partitioner}" --set "Output/Directory=${O}/${run}")
  set_tests_properties(meshes_${run}_equals_p4est PROPERTIES FIXTURES_REQUIRED meshes_p4est
    PROCESSORS 2 TIMEOUT 120)
endforeach()

granflow_tests_without_plots()
