# The Blender add-on (blender/prism_render) in Debian's Blender, ctest label
# `blender`: needs `blender` (tools/setup.sh test installs it) and the Python
# module of this tree (to read the EXRs). Without Blender the test fails: a
# test that cannot run does not pass.
add_test(NAME blender.addon
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_addon.py
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(blender.addon PROPERTIES LABELS blender TIMEOUT 600
                     ENVIRONMENT "PRISM_BUILD_DIR=${CMAKE_BINARY_DIR}")
