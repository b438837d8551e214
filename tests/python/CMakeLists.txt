# The Python module's tests (pytest, ctest label `python`): one ctest entry
# per file so that `ctest -j2` runs them side by side. They import the module
# of this build tree (PRISM_BUILD_DIR) and compare it with this tree's prism.
file(GLOB PRISM_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file IN LISTS PRISM_PYTHON_TESTS)
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 300
                       ENVIRONMENT "PRISM_BUILD_DIR=${CMAKE_BINARY_DIR};MPLBACKEND=Agg")
endforeach()
