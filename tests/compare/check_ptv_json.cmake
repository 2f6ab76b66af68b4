# comparison.json of a continuum run vs the synthetic PTV band: the recovered surface centre
# (65.05 mm, truth 65 mm) sits 7.9-8.0 mm inside the test continuum surface centre (73 mm).
file(READ ${JSON} text)
string(JSON label GET "${text}" experiment 0 label)
string(JSON dR GET "${text}" experiment 0 dR_c_continuum)
if(NOT label STREQUAL "synthetic")
  message(FATAL_ERROR "experiment label '${label}', expected 'synthetic'")
endif()
# dR in metres; check 0.0078 < dR < 0.0081 via string compare of the leading digits
if(NOT dR MATCHES "^0\\.00(79|80)")
  message(FATAL_ERROR "dR_c_continuum = ${dR}, expected about 0.0080 m")
endif()
message(STATUS "ok: dR_c_continuum = ${dR}")
