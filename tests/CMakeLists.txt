# doctest suites, one executable per area, all run by ctest.
function(prism_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE prism_uplift doctest::doctest)
  target_compile_definitions(${name} PRIVATE PRISM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

file(GLOB PRISM_UPLIFT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/uplift/*.cpp)
prism_test(test_uplift test_main.cpp ${PRISM_UPLIFT_TESTS})

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/renderer/CMakeLists.txt)
  add_subdirectory(renderer)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
