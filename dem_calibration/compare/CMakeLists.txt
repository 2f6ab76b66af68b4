# granflow_compare: continuum vs DEM vs experiment band comparison; reads only files.
add_library(granflow_compare STATIC band_table.cc band_comparison.cc)
target_include_directories(granflow_compare PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(granflow_compare granflow_core)
deal_ii_setup_target(granflow_compare)
