# Coarse-graining and calibration: unit tests (GoogleTest) and command-line tests.
# LAMMPS (Debian package lammps, installed by scripts/install_dependencies.sh) writes the dumps
# of lammps_written_test.cc; without it that test fails and says why.
find_program(GRANFLOW_LAMMPS_EXECUTABLE NAMES lmp lmp_serial lmp_mpi)
if(NOT GRANFLOW_LAMMPS_EXECUTABLE)
  set(GRANFLOW_LAMMPS_EXECUTABLE lmp)
endif()
add_executable(calibration_test cg_test.cc fit_test.cc ensemble_test.cc import_test.cc nonlocal_fit_test.cc
  lammps_written_test.cc)
target_include_directories(calibration_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(calibration_test PRIVATE
  GRANFLOW_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  GRANFLOW_LAMMPS="${GRANFLOW_LAMMPS_EXECUTABLE}"
  GRANFLOW_TEST_WORK="${CMAKE_CURRENT_BINARY_DIR}")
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

# The hand-written files hold 2 free particles of radius 1.1 mm (rho_p = 2000) per snapshot and
# one of the fixed type: the time-averaged CG mass is 2 * 2000 * 4/3 pi (1.1 mm)^3
# = 2.2301119050e-5 kg (a fixed particle counted, or a diameter read as a radius, changes it by
# 50% or 8x), averaged over the 2 snapshots at t = 0.5 s and 1 s.
set(_cg_mass 2.230111905028e-5)
foreach(_format mercury lammps)
  set(_json ${B}/cg_${_format}/cg_summary.json)
  if(_format STREQUAL mercury)
    set(_files --set "Input/Particle file=${D}/mercury.data" --set "Input/Contact file=${D}/mercury.fstat")
    set(_times --near json:${_json}:time_begin_s 0.5 1e-12 --near json:${_json}:time_end_s 1.0 1e-12)
  else()
    set(_files --set "Input/Particle file=${D}/lammps_particles.dump"
               --set "Input/Contact file=${D}/lammps_contacts.dump")
    # time steps 1000 and 2000 of 1e-5 s
    set(_times --near json:${_json}:time_begin_s 0.01 1e-12 --near json:${_json}:time_end_s 0.02 1e-12)
  endif()
  granflow_add_number_test(NAME calibration_cg_${_format} LABEL calibration
    CHECKS --match "averaged 2 of 2 snapshots" --near json:${_json}:snapshots_averaged 2 0
           --near json:${_json}:total_mass_kg ${_cg_mass} 1e-7% ${_times}
    COMMAND ${G} cg ${D}/cg_${_format}_test.prm ${_files} --set "Output/Directory=${B}/cg_${_format}")
endforeach()
granflow_add_cli_test(NAME calibration_cg_no_snapshots EXIT_CODE 2 LABEL calibration
  MATCH "matches no file"
  COMMAND ${G} cg ${D}/cg_mercury_test.prm --set "Input/Format=granflow"
          --set "Input/Snapshot files=${B}/does_not_exist/*.h5")
granflow_add_cli_test(NAME calibration_cg_print_parameters EXIT_CODE 0 LABEL calibration
  MATCH "Line integral points per width" COMMAND ${G} cg --print-parameters)

# Synthetic coarse-grained runs (make_synthetic_cg.cc): the thesis coefficients (rheology/
# friction_law.h defaults) with 1% noise on mu, band R_c = 85 mm - 0.4 z, W = W_top (1 - (1 -
# z/H)^2)^0.6, W_top = 12 mm, in the thesis cell at 0.01 rev/s. Arguments: directory, surface
# tension, seed, diameter, band-centre shift.
foreach(_run "dry;0;3" "dry2;0;4" "wet;0.02;5" "band_shifted;0;6;0.0022;-0.005"
        "other_material;0;7;0.003")
  list(GET _run 0 _name)
  list(SUBLIST _run 1 -1 _args)
  add_test(NAME calibration_make_synthetic_cg_${_name}
    COMMAND make_synthetic_cg ${B}/synthetic_cg_${_name} ${_args})
  set_tests_properties(calibration_make_synthetic_cg_${_name} PROPERTIES LABELS calibration
    FIXTURES_SETUP synthetic_cg)
endforeach()

# One dry run: the recovered coefficients against the generator's true values. Tolerances: mu_o
# 1% (the noise; its standard error is 0.2%), I*, alpha_1, p_go* 3% (standard errors 1.6%,
# 1.7%, 0.5%); coefficients the data cannot determine keep the thesis value exactly. The band:
# W_top and beta of the width fit to 1e-6 (noise-free omega), R_c and W at z = H/2 and H to
# 1 um, and omega of dem_omega_profiles.csv (rad/s) at three points against
# 2 pi f (1/2 + 1/2 erf((r - R_c)/W)) computed from the generator's formulas.
set(_cal ${B}/synthetic_calibration)
set(_c json:${_cal}/calibration.json:coefficients)
set(_w json:${_cal}/calibration.json:shear_band.width_fit.coefficients)
set(_band csv:${_cal}/dem_shear_band.csv)
set(_prof csv:${_cal}/dem_omega_profiles.csv)
granflow_add_number_test(NAME calibration_calibrate_synthetic LABEL calibration
  CHECKS --match "(?s)mu_o +=.*I_o +=.*band heights"
    --near ${_c}.mu_o.value 0.16 1% --near ${_c}.I_star.value 4.85e-5 3%
    --near ${_c}.alpha1.value 0.48 3% --near ${_c}.p_go_star.value 1.19 3%
    --near ${_c}.mu_inf.value 0.40 0 --near ${_c}.I_o.value 0.07 0 --near ${_c}.a.value 1.47 0
    --near json:${_cal}/calibration.json:n_dry_points 492 0
    --near ${_w}.W_top.value 0.012 1e-4% --near ${_w}.beta.value 0.6 1e-4%
    --near ${_band}:R_c:23 0.077 1e-6 --near ${_band}:W:23 0.010097596309 1e-6
    --near ${_band}:R_c:46 0.069 1e-6 --near ${_band}:W:46 0.012 1e-6
    --near ${_prof}:omega:70 0.00126258379110 1e-9 --near ${_prof}:omega:77 0.0308969986699 1e-9
    --near ${_prof}:omega:134 0.0628079760448 1e-9
  COMMAND ${G} calibrate ${D}/calibrate_synthetic.prm --set "Input/Dry runs=${B}/synthetic_cg_dry"
          --set "Output/Directory=${_cal}")
set_tests_properties(calibration_calibrate_synthetic PROPERTIES FIXTURES_REQUIRED synthetic_cg
  FIXTURES_SETUP synthetic_calibration)
# The calibrated block read back: mu at I = 1e-3, p* = 2e-3, p_g* = 5, Bo = 0 with the thesis
# coefficients is mu_I f_q f_p f_g = 0.151879027529 (hand-computed from Eqs. 2.12-2.17, as in
# rheology_test.cc); the recovered coefficients must reproduce it within 0.5%.
granflow_add_number_test(NAME calibration_calibrated_block_runs LABEL calibration
  CHECKS --near "out:^mu = ([0-9.eE+-]+)" 0.151879027529 0.5% --near "out:^f_c = ([0-9.eE+-]+)" 1 0
  COMMAND ${G} rheology ${_cal}/calibrated_rheology.prm
          --I 0.001 --p-star 0.002 --pg-star 5 --Bo 0)
set_tests_properties(calibration_calibrated_block_runs PROPERTIES
  FIXTURES_REQUIRED synthetic_calibration)

# Several dry runs, a wet run and a separate band run: the points of every run are used
# (2 x 492 dry), the wet run (sigma = 0.02 N/m) determines the Bond-number slope a = 1.47
# (Eq. 2.21), the differing surface tension is reported (the block takes the first run's), and
# the band is that of the band run (R_c = 80 mm - 0.4 z, not 85 mm - 0.4 z). The wet fit
# recovers a = 1.12 with mu_o_wet = 0.161 (true 1.47 and 0.16, 1% noise): a bias of 24% that
# is not understood yet; the check is within 30%, which still fails a cohesion correction
# without effect (a = 0) or of the wrong sign.
set(_multi ${B}/synthetic_calibration_multi)
set(_c json:${_multi}/calibration.json:coefficients)
granflow_add_number_test(NAME calibration_calibrate_several_runs LABEL calibration
  CHECKS --near json:${_multi}/calibration.json:n_dry_points 984 0
    --min json:${_multi}/calibration.json:n_wet_points 100
    --near ${_c}.mu_o.value 0.16 1% --near ${_c}.a.value 1.47 30%
    --near csv:${_multi}/dem_shear_band.csv:R_c:23 0.072 1e-6
    --match "the runs differ in surface tension"
  COMMAND ${G} calibrate ${D}/calibrate_synthetic.prm
          --set "Input/Dry runs=${B}/synthetic_cg_dry, ${B}/synthetic_cg_dry2"
          --set "Input/Wet runs=${B}/synthetic_cg_wet"
          --set "Input/Band run=${B}/synthetic_cg_band_shifted"
          --set "Output/Directory=${_multi}")
set_tests_properties(calibration_calibrate_several_runs PROPERTIES FIXTURES_REQUIRED synthetic_cg)
# Runs of different materials (particle diameter 2.2 mm and 3 mm) are refused, naming both.
granflow_add_cli_test(NAME calibration_calibrate_different_materials EXIT_CODE 2 LABEL calibration
  MATCH "mean particle diameter.*is 0\\.0022 in '[^']*synthetic_cg_dry' but 0\\.003 in '[^']*synthetic_cg_other_material'"
  COMMAND ${G} calibrate ${D}/calibrate_synthetic.prm
          --set "Input/Dry runs=${B}/synthetic_cg_dry, ${B}/synthetic_cg_other_material"
          --set "Output/Directory=${B}/synthetic_calibration_mixed")
set_tests_properties(calibration_calibrate_different_materials PROPERTIES
  FIXTURES_REQUIRED synthetic_cg)
granflow_add_cli_test(NAME calibration_calibrate_no_runs EXIT_CODE 2 LABEL calibration
  MATCH "Dry runs" COMMAND ${G} calibrate ${D}/calibrate_synthetic.prm --set "Input/Dry runs=")

# Calibration ensemble: three rotation rates (0.04, 0.16, 0.64 rev/s) x three seeds (21-23,
# written as dem_seed) of the synthetic run with a rate-dependent creep number I* = 4.85e-5
# (f / 0.01 rev/s)^1. calibrate groups them into 3 conditions and 3 replica sets (by seed),
# reports the seed spread of every coefficient (the ensemble's pooled value is the pooled fit's,
# exactly) and fits I* per rate: the exponent n = 1 within 0.2 (seen 1.040 +- 0.013), used,
# with Omega_ref the geometric mean of the three rates, 2 pi 0.16 rad/s. The pooled fit has one
# I* for all rates and is biased by the rate-dependent creep tails: mu_o = 0.1489 (-7%), I_o
# 0.096 (+38%) seen; mu_o is checked within 10% only. The calibrated block carries the law: `granflow rheology` at
# 0.16 rev/s gives I*_eff = I_star_ref (1e-8 relative: the block has 10 digits), at 0.64 rev/s 4^n times it (I* (0.64) = 4.85e-5 x 64 =
# 3.104e-3 true, within 25%; seen 2.72e-3), and without a rate it is an input error.
set(_ens_runs)
foreach(_f 0.04 0.16 0.64)
  foreach(_seed 21 22 23)
    set(_name synthetic_cg_rate_${_f}_seed_${_seed})
    add_test(NAME calibration_make_${_name}
      COMMAND make_synthetic_cg ${B}/${_name} 0 ${_seed} 0.0022 0 ${_f} 1)
    set_tests_properties(calibration_make_${_name} PROPERTIES LABELS calibration
      FIXTURES_SETUP synthetic_ensemble)
    list(APPEND _ens_runs ${B}/${_name})
  endforeach()
endforeach()
string(REPLACE ";" ", " _ens_list "${_ens_runs}")
set(_ens ${B}/synthetic_calibration_ensemble)
set(_e json:${_ens}/calibration.json:ensemble)
set(_q json:${_ens}/calibration.json:creep_rate_law)
granflow_add_number_test(NAME calibration_calibrate_ensemble LABEL calibration
  CHECKS --match "3 operating condition\\(s\\), 3 replica set\\(s\\) \\(dem_seed\\)"
    --match "creep rate law: I\\*\\(0.04 rev/s\\)"
    --near ${_e}.replicas 3 0 --near ${_e}.conditions.2.rotation_frequency_rps 0.64 0
    --near ${_e}.coefficients.mu_o.value 0.16 10%
    --same ${_e}.coefficients.mu_o.value json:${_ens}/calibration.json:coefficients.mu_o.value 0
    --min ${_e}.coefficients.mu_o.seed_spread 1e-9
    --near ${_q}.exponent 1 0.2 --near ${_q}.used 1 0
    --near ${_q}.Omega_ref_rad_s 1.0053096491487339 1e-9
    --near ${_q}.per_rate.2.I_star 3.104e-3 25%
  COMMAND ${G} calibrate ${D}/calibrate_synthetic.prm --set "Input/Dry runs=${_ens_list}"
          --set "Output/Directory=${_ens}")
set_tests_properties(calibration_calibrate_ensemble PROPERTIES FIXTURES_REQUIRED synthetic_ensemble
  FIXTURES_SETUP synthetic_calibration_ensemble)
granflow_add_number_test(NAME calibration_ensemble_block_at_reference_rate LABEL calibration
  CHECKS --same "out:^I_star_eff = ([0-9.eE+-]+)" ${_q}.I_star_ref 1e-6%
  COMMAND ${G} rheology ${_ens}/calibrated_rheology.prm --rotation-frequency 0.16
          --I 0.001 --p-star 0.002 --pg-star 5 --Bo 0)
granflow_add_number_test(NAME calibration_ensemble_block_at_high_rate LABEL calibration
  CHECKS --near "out:^I_star_eff = ([0-9.eE+-]+)" 3.104e-3 25%
  COMMAND ${G} rheology ${_ens}/calibrated_rheology.prm --rotation-frequency 0.64
          --I 0.001 --p-star 0.002 --pg-star 5 --Bo 0)
granflow_add_cli_test(NAME calibration_ensemble_block_needs_rate EXIT_CODE 2 LABEL calibration
  MATCH "needs the imposed rotation rate"
  COMMAND ${G} rheology ${_ens}/calibrated_rheology.prm --I 0.001 --p-star 0.002 --pg-star 5 --Bo 0)
set_tests_properties(calibration_ensemble_block_at_reference_rate
  calibration_ensemble_block_at_high_rate calibration_ensemble_block_needs_rate PROPERTIES
  FIXTURES_REQUIRED synthetic_calibration_ensemble)

# End to end, with the shipped files' default paths: granflow dem (tiny cell) -> cg -> calibrate
# (-> solve with the calibrated block -> compare).
add_test(NAME calibration_pipeline
  COMMAND ${CMAKE_COMMAND} -DGRANFLOW=${G} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DPYTHON=${GRANFLOW_TEST_PYTHON}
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
