# The Python module `prism` (docs/python.md): build/python/prism.*.so plus
# its type stub prism.pyi. It links the libraries the `prism` executable
# links (and prism_cli, the executable's option parsing), so Python runs
# the same code.
#
# Debian's interpreter: its numpy and pybind11 packages are the ones the
# module is built against (a pyenv or venv python on PATH has neither).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 REQUIRED CONFIG)

# NO_EXTRAS: no LTO and no stripping, so linking the static libraries stays
# as fast as linking the executable.
pybind11_add_module(prism_python MODULE NO_EXTRAS
  module.cpp cubes.cpp colorimetry.cpp fitting.cpp render.cpp images.cpp background.cpp)
target_link_libraries(prism_python PRIVATE prism_cli prism_builtin_cubes prism_uplift prism_renderer
                      OpenEXR::OpenEXR TBB::tbb)
set_target_properties(prism_python PROPERTIES
  OUTPUT_NAME prism
  CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_include_directories(prism_python PRIVATE ${PROJECT_SOURCE_DIR})
# The static libraries' symbols stay inside the module (--exclude-libs) and
# its calls bind directly (-Bsymbolic), not through the PLT as a shared
# object's exported functions otherwise are: the lookups and the path loop
# then run as in the executable (docs/measurements/python-blender.md).
target_link_options(prism_python PRIVATE -Wl,--exclude-libs,ALL -Wl,-Bsymbolic)
# One unity unit: pybind11's and CLI11's headers are compiled once, not per
# file (the files' file-local names are distinct).
set_target_properties(prism_python PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
# The stub beside the module, for editors and type checkers.
add_custom_command(TARGET prism_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/prism.pyi ${CMAKE_BINARY_DIR}/python/prism.pyi)
