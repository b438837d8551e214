#pragma once
// Parsing glTF's JSON text into the document tree, every failure one
// prism::Error naming the file and the JSON place. nlohmann's own parse()
// throws out_of_range (not parse_error) for a number beyond double's range
// ("translation": [1e309, 0, 0]) and names neither the file nor the place;
// this parser follows the path (a JSON pointer, RFC 6901) while it builds
// the tree, so the message can say "/nodes/0/translation/0".
#include <string>

#include "renderer/gltf/document.h"

namespace prism::render::gltf {

// The JSON value in text[from, to). `file`: the path for messages.
Json parse_json(const std::string& text, size_t from, size_t to, const std::string& file);

}  // namespace prism::render::gltf
