# renderer: one folder per pipeline stage (renderer/README.md, "Folders").
# Lower folders never include higher ones: base <- {scene, bsdf, film};
# scene <- gltf; {scene, bsdf} <- shading <- lights <- integrator (+ film)
# <- job (checked by tests/layout/check_layering.py).
set(PRISM_RENDERER_FOLDERS base scene gltf gltf/material_extensions shading bsdf lights integrator film job)
set(PRISM_RENDERER_SOURCES)
foreach(folder IN LISTS PRISM_RENDERER_FOLDERS)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  list(APPEND PRISM_RENDERER_SOURCES ${sources})
endforeach()
add_library(prism_renderer STATIC ${PRISM_RENDERER_SOURCES})
target_include_directories(prism_renderer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(prism_renderer PUBLIC prism_uplift prism_common
  PRIVATE embree nlohmann_json::nlohmann_json PkgConfig::STB PkgConfig::WEBP PkgConfig::WEBPMUX PkgConfig::OCIO PkgConfig::XXHASH draco::draco meshoptimizer::meshoptimizer
          OpenEXR::OpenEXR Imath::Imath TBB::tbb ZLIB::ZLIB)
# Recorded in partial renders (film/partial_exr.h, build_arch()).
target_compile_definitions(prism_renderer PRIVATE PRISM_BUILD_ARCH="${PRISM_MARCH}")
