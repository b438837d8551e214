# doctest suites, one executable per area, all run by ctest.
function(prism_test_executable name)
  add_executable(${name} ${ARGN})
  # Test files keep their own file-local fixtures (kGrey, Rig, ...): never
  # merged into unity sources, even when the libraries are (tools/setup.sh).
  set_target_properties(${name} PROPERTIES UNITY_BUILD OFF)
  target_link_libraries(${name} PRIVATE prism_uplift doctest::doctest)
  target_compile_definitions(${name} PRIVATE PRISM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()
function(prism_test name)
  prism_test_executable(${name} ${ARGN})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS unit)
endfunction()

file(GLOB PRISM_UPLIFT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/uplift/*.cpp)
prism_test_executable(test_uplift test_main.cpp ${PRISM_UPLIFT_TESTS})
target_link_libraries(test_uplift PRIVATE prism_builtin_cubes)
# The adaptive-cube seeding case is a third of the suite's time (six times
# that under ASan): its own ctest entry, so `ctest -j2` runs it beside the rest.
# The round-trip case joins it: it uses the same two fitted atlas cubes (a
# process-wide fixture), which the main entry under the sanitizers would
# otherwise fit a second time for it alone (36 s of the ASan stage).
set(PRISM_UPLIFT_HEAVY "adaptive: every distinct-RGB constraint inside the cube is seeded and comes back exactly,adaptive: unconstrained colours round-trip under D65")
# Under the sanitizers, the cases that only repeat lookups the other cases
# already make (continuity over every voxel face; the same bytes from 1 and
# 2 threads, a race that ASan cannot see anyway) cost minutes and find
# nothing new: the release run keeps them.
# The learned-fill cases (issue 35) share two fitted 11^3 cubes: one entry,
# beside the others under `ctest -j2`, fits them once.
set(PRISM_UPLIFT_LEARNED "learned fill*")
set(PRISM_UPLIFT_EXCLUDE "${PRISM_UPLIFT_HEAVY},${PRISM_UPLIFT_LEARNED}")
if(PRISM_SANITIZE)
  string(APPEND PRISM_UPLIFT_EXCLUDE ",*lookups are continuous across*,*same bytes from 1 and 2 threads*")
endif()
add_test(NAME test_uplift_main COMMAND test_uplift "--test-case-exclude=${PRISM_UPLIFT_EXCLUDE}")
add_test(NAME test_uplift_adaptive_seeding COMMAND test_uplift "--test-case=${PRISM_UPLIFT_HEAVY}")
# Under the sanitizers the learned-fill fixture seeds 20 constraints
# (test_learned_fill.cpp); the held-out recovery, whose bounds are for the
# release stage's 60, runs there only.
if(PRISM_SANITIZE)
  add_test(NAME test_uplift_learned_fill COMMAND test_uplift "--test-case=${PRISM_UPLIFT_LEARNED}"
           "--test-case-exclude=*lookups are continuous across*,*held-out spectra of a 3-dimensional basis atlas*")
else()
  add_test(NAME test_uplift_learned_fill COMMAND test_uplift "--test-case=${PRISM_UPLIFT_LEARNED}")
endif()
set_tests_properties(test_uplift_main test_uplift_adaptive_seeding test_uplift_learned_fill PROPERTIES LABELS unit)

# The source tree's layering: no folder includes one that depends on it
# (renderer/README.md, "Folders").
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layering COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layering.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layering PROPERTIES LABELS unit)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/renderer/CMakeLists.txt)
  add_subdirectory(renderer)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/reference/CMakeLists.txt)
  add_subdirectory(reference)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gltf/CMakeLists.txt)
  add_subdirectory(gltf)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/html/CMakeLists.txt)
  add_subdirectory(html)
endif()
# The Python module (python/) where it is built; tests/python/README.md.
if(TARGET prism_python)
  add_subdirectory(python)
  add_subdirectory(blender)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cluster/CMakeLists.txt)
  add_subdirectory(cluster)
endif()
if(PRISM_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
