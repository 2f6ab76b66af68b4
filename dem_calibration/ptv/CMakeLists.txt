# granflow_ptv: particle-tracking velocimetry of the free surface (thesis Ch. 7): detections ->
# tracks -> velocities -> centre of rotation (Eq. 7.2) -> coarse-grained field -> omega(r) ->
# surface shear band (Eq. 7.3 / 7.6). Plain C++17; deal.II only for the parameter binding.
granflow_add_component(NAME PTV LIBRARY granflow_ptv
  SOURCES analysis.cc centre_fit.cc detections.cc parameters.cc reference_data.cc
          surface_band.cc synthetic.cc tracking.cc
  LINK granflow_core GSL::gsl nlohmann_json::nlohmann_json
  COMMAND_SOURCES ${CMAKE_SOURCE_DIR}/app/ptv_commands.cc)
