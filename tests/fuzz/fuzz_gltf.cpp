// libFuzzer target: the glTF loader through its real entry point
// (renderer/gltf/loader.h load_gltf: file sniffing, GLB chunks, JSON
// parsing (renderer/gltf/json_parse.h), the URI guard, every accessor/bufferView/node/image check, image
// decoding). Inputs starting with "glTF" are written as .glb, others as
// .gltf, into a private folder (buffers and images can only come from data
// URIs: nothing else is there). prism::Error is the expected outcome for
// bad input; anything else (a crash, a sanitizer report, another exception)
// is a finding.
#include <cstdint>
#include <cstring>

#include "common/error.h"
#include "fuzz_input_file.h"
#include "renderer/gltf/loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const prism_fuzz::InputFile file("fuzz_gltf", glb ? "scene.glb" : "scene.gltf", data, size);
  try {
    prism::render::Scene scene = prism::render::load_gltf(file.path());
    (void)scene;
  } catch (const prism::Error&) {
  }
  return 0;
}
