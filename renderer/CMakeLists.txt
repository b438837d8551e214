# renderer: glTF scene, Embree BVH, materials, lights, integrator, film, output.
# The loader's units (renderer/gltf/) and the BSDF lobes (renderer/bsdf/), one per file.
file(GLOB PRISM_RENDERER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/gltf/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/gltf/material_extensions/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/bsdf/*.cpp)
if(NOT PRISM_RENDERER_SOURCES)
  add_library(prism_renderer INTERFACE)
  target_link_libraries(prism_renderer INTERFACE prism_uplift)
  return()
endif()
add_library(prism_renderer STATIC ${PRISM_RENDERER_SOURCES})
target_include_directories(prism_renderer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(prism_renderer PUBLIC prism_uplift
  PRIVATE embree nlohmann_json::nlohmann_json PkgConfig::STB PkgConfig::WEBP PkgConfig::XXHASH draco::draco meshoptimizer::meshoptimizer
          OpenEXR::OpenEXR Imath::Imath TBB::tbb ZLIB::ZLIB)
# Recorded in partial renders (partial_exr.h, build_arch()).
target_compile_definitions(prism_renderer PRIVATE PRISM_BUILD_ARCH="${PRISM_MARCH}")

if(PRISM_BUILD_BENCHMARKS)
  # Not a test: prints rays/s of prism vs plain Embree on DamagedHelmet.
  add_executable(bench_render ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_render.cpp)
  # The built-in cubes live in tools/ (an object library defined after us).
  target_link_libraries(bench_render PRIVATE $<TARGET_NAME_IF_EXISTS:prism_builtin_cubes> prism_renderer
                        prism_uplift embree TBB::tbb)
  # Not a test: rays/s, noise and the dispersion cost on a glass-heavy scene (issue 13).
  add_executable(bench_glass ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_glass.cpp)
  target_link_libraries(bench_glass PRIVATE $<TARGET_NAME_IF_EXISTS:prism_builtin_cubes> prism_renderer prism_uplift TBB::tbb)
  # Mean CIEDE2000 of two EXRs over 4x4 blocks (the Cycles env-map peer).
  add_executable(bench_compare_exr ${CMAKE_CURRENT_SOURCE_DIR}/bench/compare_exr.cpp)
  target_link_libraries(bench_compare_exr PRIVATE prism_renderer prism_uplift)
  target_compile_definitions(bench_render PRIVATE
    PRISM_DEFAULT_BENCH_SCENE="${PROJECT_SOURCE_DIR}/tests/data/models/DamagedHelmet/DamagedHelmet.gltf")
endif()
