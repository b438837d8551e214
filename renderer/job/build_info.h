#pragma once
// What `prism --version` prints (issue 29): the version, the instruction
// set the build was compiled for (PRISM_BUILD_ARCH, film/partial_exr.h
// build_arch()) and the versions of the libraries it was built against.
#include <string>

namespace prism::render {

// Several lines: "prism 0.1.0 (x86-64-v3)", then "  Embree 3.13.5", ...
std::string build_info(const std::string& version);

}  // namespace prism::render
