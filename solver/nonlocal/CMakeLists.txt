# granflow_nonlocal: the nonlocal granular fluidity model ('Flow model = nonlocal'). Its sources
# are part of granflow_solver (the run driver and the flow-model registry need them); this
# target names them for the code that links the nonlocal solver explicitly.
add_library(granflow_nonlocal INTERFACE)
target_link_libraries(granflow_nonlocal INTERFACE granflow_solver)
