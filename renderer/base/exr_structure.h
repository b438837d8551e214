#pragma once
// A structural check of an OpenEXR file before OpenEXR reads it. OpenEXR
// (3.1) allocates what a header attribute or a scanline chunk says it
// holds before it finds the file shorter: a 700-byte file can ask for
// 1.6 GB (found by the fuzz targets of tests/fuzz, issue 28). Every reader
// of untrusted EXRs (partial renders, spectral images, environment maps)
// calls this first. Checked, for each header: every attribute's size lies
// inside the file; for a single-part scanline file also the line offset
// table and each chunk's declared data size.
#include <string>

namespace prism::render {

// Throws prism::Error "<path>: not a readable OpenEXR file (<what>)". Files
// that are not OpenEXR at all (wrong magic) pass: the reader's own message
// names them.
void check_exr_structure(const std::string& path);

}  // namespace prism::render
