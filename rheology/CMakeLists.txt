# granflow_rheology: constitutive laws as plain C++ (no deal.II except the parameter binding).
add_library(granflow_rheology STATIC
  material.cc
  friction_law.cc
  friction_law_registry.cc
  friction_laws/constant.cc
  friction_laws/mu_i.cc
  friction_laws/generalized.cc
  creep_rate_law.cc
  volume_fraction.cc
  shear_viscosity.cc
  rheology_parameters.cc)
target_include_directories(granflow_rheology PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granflow_rheology granflow_core)
deal_ii_setup_target(granflow_rheology)
