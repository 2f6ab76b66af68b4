# granflow_ptv: particle-tracking velocimetry of the free surface (thesis Ch. 7): detections ->
# tracks -> velocities -> centre of rotation (Eq. 7.2) -> coarse-grained field -> omega(r) ->
# surface shear band (Eq. 7.3 / 7.6). Plain C++17; deal.II only for the parameter binding.
add_library(granflow_ptv STATIC
  analysis.cc
  centre_fit.cc
  detections.cc
  parameters.cc
  reference_data.cc
  surface_band.cc
  synthetic.cc
  tracking.cc)
target_include_directories(granflow_ptv PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granflow_ptv granflow_core GSL::gsl nlohmann_json::nlohmann_json)
deal_ii_setup_target(granflow_ptv)

set(GRANFLOW_PTV_COMMAND_SOURCES ${CMAKE_SOURCE_DIR}/app/ptv_commands.cc PARENT_SCOPE)
set(GRANFLOW_PTV_LIBRARIES granflow_ptv PARENT_SCOPE)
