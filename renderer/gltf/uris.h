#pragma once
// URIs of buffers and images: which files they may reach, how they appear
// in error lines, and data URIs (RFC 2397: base64, or percent-encoded bytes).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace prism::render::gltf {

// The scene's folder and whether URIs may leave it.
struct FsGuard {
  std::filesystem::path base;  // canonical folder of the glTF file
  bool allow_outside = false;
  bool inside(const std::filesystem::path& p) const;
};

// Printable, one line, at most `max` characters (control characters '?').
std::string printable(const std::string& s, size_t max = 160);
// A URI as error lines show it: a data URI by its header and length (its
// payload can be megabytes), anything else quoted and cut to one line.
std::string describe_uri(const std::string& uri);

bool is_data_uri(const std::string& uri);

// A data URI split into media type and decoded bytes. Throws prism::Error
// "<what>: ..." when its payload is neither valid base64 (";base64") nor
// valid percent-encoding (no ";base64", RFC 2397's default). The media type
// is checked by read_uri (document.h) against those glTF uses
// (application/octet-stream, application/gltf-buffer, image/png, ...).
// what: "<file>: buffer 3".
struct DataUri {
  std::string media_type;
  std::vector<uint8_t> bytes;
};
// Size the payload decodes to, without decoding it (for checks before
// allocation); the same contract as decode_data_uri.
size_t data_uri_size(const std::string& uri, const std::string& what);
DataUri decode_data_uri(const std::string& uri, const std::string& what);

// The local file a (non-data) URI names after percent-decoding, refusing
// remote URIs, and absolute or escaping ones unless the guard allows them.
// what: "<file>: buffer 3".
std::filesystem::path resolve_uri(const FsGuard& guard, const std::string& uri, const std::string& what);

}  // namespace prism::render::gltf
