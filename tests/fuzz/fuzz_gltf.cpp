// libFuzzer target: the glTF loader through its real entry point
// (renderer/gltf/loader.h load_gltf: file sniffing, GLB chunks, prism's own
// JSON-based parsing (nlohmann::json, renderer/gltf/), the URI guard, every accessor/bufferView/node/image check, image
// decoding). Inputs starting with "glTF" are written as .glb, others as
// .gltf, into a private folder (buffers and images can only come from data
// URIs: nothing else is there). prism::Error is the expected outcome for
// bad input; anything else (a crash, a sanitizer report, another exception)
// is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "renderer/gltf/loader.h"
#include "common/error.h"

namespace {
std::filesystem::path work_dir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path base = std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    auto d = base / ("prism_fuzz_gltf_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string path = (work_dir() / (glb ? "scene.glb" : "scene.gltf")).string();
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  try {
    prism::render::Scene scene = prism::render::load_gltf(path);
    (void)scene;
  } catch (const prism::Error&) {
  }
  std::filesystem::remove(path);
  return 0;
}
