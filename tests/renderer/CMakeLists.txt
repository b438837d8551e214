# Renderer tests: loading and validation, BSDF sampling, light transport
# (furnace, analytic plane), determinism. Each case is small and fast.
file(GLOB PRISM_RENDERER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
prism_test_executable(test_renderer ${PROJECT_SOURCE_DIR}/tests/test_main.cpp ${PRISM_RENDERER_TESTS})
# Under the sanitizers, the statistical cases that take seconds there and
# only repeat arithmetic that other cases run through the same code (the
# lobes' chi-square and albedo sweeps, the ColorChecker booth render, the
# multi-channel noise comparisons, the BSDF albedo quadrature, the light
# BVH's irradiance against quadrature, the rough dielectric lobe against its
# closed form and the 4.2M-sample spectral furnace) stay in the release run: test_renderer
# after test_uplift_adaptive_seeding was the ASan stage's longest chain.
# bdpt:* cases run as their own entry (test_bdpt, label physics).
set(PRISM_RENDERER_EXCLUDE "bdpt:*")
if(PRISM_SANITIZE)
  set(PRISM_RENDERER_EXCLUDE "bdpt:*,*ColorChecker booth under FL11*,every new lobe's sampling matches its pdf*,new lobes: MC albedo*,correlated channels:*,a channel of a multi-channel pass*,*MC albedo equals its quadrature*,light BVH: the irradiance estimate matches quadrature*,rough dielectric: the lobe's albedo*,white furnace: each bin of the spectral EXR*")
endif()
add_test(NAME test_renderer COMMAND test_renderer "--test-case-exclude=${PRISM_RENDERER_EXCLUDE}")
set_tests_properties(test_renderer PROPERTIES LABELS unit)
add_test(NAME test_bdpt COMMAND test_renderer "--test-case=bdpt:*")
set_tests_properties(test_bdpt PROPERTIES LABELS reference)
target_link_libraries(test_renderer PRIVATE prism_renderer)
target_link_libraries(test_renderer PRIVATE prism_builtin_cubes)
target_link_libraries(test_renderer PRIVATE OpenEXR::OpenEXR Imath::Imath PkgConfig::STB)
