# Low-spp reference tests (ctest label `reference`): every case of
# cases.txt is rendered through the real `prism render` as 8 seeds x 2 spp
# and compared with its committed high-spp reference (refs/*.exr) by a
# chi-square criterion on the per-pixel sample covariance (prism_reftest.cpp).
# Each case also checks that a 2% radiance scale error (x1.02, x0.98) fails;
# further tests inject a missing cosine and a swapped wavelength.
# References: tests/reference/make_references.sh (see tests/README.md).
add_executable(prism_reftest prism_reftest.cpp)
target_link_libraries(prism_reftest PRIVATE OpenEXR::OpenEXR Imath::Imath)

set(REF_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(REF_CMD $<TARGET_FILE:prism_reftest> check --prism $<TARGET_FILE:prism> --dir ${REF_DIR}
            --data ${PROJECT_SOURCE_DIR}/uplift/data/illuminants)

file(STRINGS ${REF_DIR}/cases.txt REF_LINES REGEX "^[a-z]")
foreach(line IN LISTS REF_LINES)
  string(REGEX MATCH "^[^ ]+" case "${line}")
  set(extra)
  if(case STREQUAL "plane_point")
    # the point light of make_scenes.py at (0.3, 0.6, -0.2), xmag 1
    set(extra --bite nocos:0.3,0.6,-0.2,1)
  endif()
  add_test(NAME reference.${case} COMMAND ${REF_CMD} ${case} --bite scale:1.02 --bite scale:0.98 ${extra})
endforeach()

# A swapped wavelength: the illuminant's 5 nm samples at 450 and 610 nm
# exchanged (a CSV copy passed as -i); must fail. The unchanged CSV copy is
# the control and must pass (the CSV path changes nothing else).
foreach(case spheres_moment_d65 textured_sigmoid_a)
  add_test(NAME reference.bite.swap_wavelength.${case}
           COMMAND ${REF_CMD} ${case} --render-fault swap:450,610 --expect-fail)
endforeach()
add_test(NAME reference.control.illuminant_csv COMMAND ${REF_CMD} spheres_moment_d65 --render-fault csv)

# plane_point against its closed form (tests/README.md, Reference tests):
# per-pixel luminance and per-channel means within 0.5%; a 1% scale error,
# a missing cosine and the closed form of a light moved by 1 cm sideways or
# 3 mm up must each fail it.
add_test(NAME reference.plane_point_closed_form
         COMMAND $<TARGET_FILE:prism_reftest> analytic --prism $<TARGET_FILE:prism> --dir ${REF_DIR}
                 --bite scale:1.01 --bite scale:0.99 --bite nocos:0.3,0.6,-0.2,1
                 --light 0.31,0.6,-0.2 --light 0.3,0.603,-0.2)

get_property(REF_TESTS DIRECTORY PROPERTY TESTS)
set_tests_properties(${REF_TESTS} PROPERTIES LABELS reference TIMEOUT 300)
