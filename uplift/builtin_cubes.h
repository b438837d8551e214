#pragma once
// Registry of the cubes compiled into the binary. The build fits them with
// the project's own fitter (tools/make_builtin_cubes.cpp) and embeds the
// files; the embedding object registers them here at start-up.
#include <string>
#include <string_view>

namespace prism {

void register_builtin_cube(const char* name, const char* data, size_t size);
// nullptr when no cube of that name was built in.
const std::string_view* builtin_cube(const std::string& name);

}  // namespace prism
