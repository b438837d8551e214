# The one executable users meet: build/bin/prism with subcommands.
file(GLOB PRISM_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(prism prism.cpp cli_common.cpp ${PRISM_TOOL_SOURCES})
target_link_libraries(prism PRIVATE prism_uplift prism_renderer CLI11::CLI11)

if(PRISM_BUILD_BENCHMARKS)
  add_executable(bench_moments bench_moments.cpp)
  target_link_libraries(bench_moments PRIVATE prism_uplift)
endif()
