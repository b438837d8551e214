// The container and the bytes: file sniffing, GLB chunks, JSON, buffers,
// bufferViews. Nothing here knows meshes or materials.
#include "renderer/gltf/document.h"

#include <cstring>
#include <fstream>

#include "renderer/gltf/json_access.h"
#include "renderer/gltf/json_parse.h"
#include "renderer/gltf/meshopt.h"
#include "common/error.h"
#include "uplift/spectra_csv.h"

namespace fs = std::filesystem;

namespace prism::render::gltf {
namespace {

constexpr uint64_t kMaxFileBytes = uint64_t(2) << 30;  // any single file

uint32_t read_u32(const std::string& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;  // GLB is little-endian, as is every platform we build on
}

bool looks_like_html(const std::string& bytes) {
  size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  return i < bytes.size() && bytes[i] == '<';
}

std::vector<uint8_t> read_file(const fs::path& path, uint64_t max_bytes, const std::string& what,
                               const std::string& shown) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw Error(what + ": " + shown + " cannot be read (no such file)");
  const uint64_t size = fs::file_size(path, ec);
  if (ec) throw Error(what + ": " + shown + " cannot be read (" + ec.message() + ")");
  if (size > max_bytes)
    throw Error(what + ": " + shown + " has " + std::to_string(size) + " bytes, more than the limit of " +
                std::to_string(max_bytes));
  std::vector<uint8_t> out;
  out.resize(size_t(size));
  std::ifstream in(path, std::ios::binary);
  if (size && !in.read(reinterpret_cast<char*>(out.data()), std::streamsize(size)))
    throw Error(what + ": " + shown + " cannot be read (read error)");
  return out;
}

std::vector<std::string> string_list(const Document& d, const char* key) {
  std::vector<std::string> out;
  const Json* a = array_member(d, d.json, key, "the root");
  if (!a) return out;
  for (const Json& e : *a) {
    if (!e.is_string()) d.fail(std::string(key) + " must hold strings");
    out.push_back(e.get<std::string>());
  }
  return out;
}

void read_buffers(Document& d, const std::string& bin, bool has_bin) {
  const Json& list = d.array("buffers");
  d.buffers.resize(list.size());
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string what = "buffer " + std::to_string(i);
    const Json& o = d.element("buffers", int64_t(i), what);
    Buffer& b = d.buffers[i];
    b.byte_length = uint64_t(integer(d, o, "byteLength", 0, what));
    if (!member(o, "byteLength")) d.fail(what + ": has no byteLength");
    const Json* ext = object_member(d, o, "extensions", what);
    const Json* meshopt = ext ? member(*ext, "EXT_meshopt_compression") : nullptr;
    if (meshopt && boolean(d, *meshopt, "fallback", false, what + " EXT_meshopt_compression")) {
      b.missing_why = "it is an EXT_meshopt_compression fallback buffer (only compressed bufferViews use it)";
      continue;  // never read: every view on it is decoded from its compressed source
    }
    const Json* uri = member(o, "uri");
    if (!uri) {
      if (i == 0 && d.glb && has_bin) {
        if (bin.size() < b.byte_length)
          d.fail(what + ": byteLength " + std::to_string(b.byte_length) + " exceeds the GLB BIN chunk of " +
                 std::to_string(bin.size()) + " bytes");
        b.data.assign(bin.begin(), bin.begin() + std::ptrdiff_t(b.byte_length));
        b.present = true;
      } else {
        b.missing_why = "it has no uri";
      }
      continue;
    }
    if (!uri->is_string()) d.fail(what + ": uri must be a string");
    const std::string& u = uri->get_ref<const std::string&>();
    if (is_data_uri(u)) {
      const size_t have = data_uri_size(u, d.file + ": " + what);
      if (have != b.byte_length)
        d.fail(what + ": data URI holds " + std::to_string(have) + " bytes, byteLength says " +
               std::to_string(b.byte_length));
    }
    b.data = read_uri(d, u, what, UriUse::Buffer);
    if (b.data.size() < b.byte_length)
      d.fail(what + ": " + describe_uri(u) + " has " + std::to_string(b.data.size()) + " bytes, byteLength says " +
             std::to_string(b.byte_length));
    b.data.resize(size_t(b.byte_length));
    b.present = true;
  }
}

void read_views(Document& d) {
  const Json& list = d.array("bufferViews");
  d.views.resize(list.size());
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string what = "bufferView " + std::to_string(i);
    const Json& o = d.element("bufferViews", int64_t(i), what);
    BufferView& v = d.views[i];
    v.buffer = index_into(d, o, "buffer", "buffers", what);
    if (v.buffer < 0) d.fail(what + ": has no buffer");
    v.offset = uint64_t(integer(d, o, "byteOffset", 0, what));
    v.length = uint64_t(integer(d, o, "byteLength", 0, what));
    const int64_t stride = integer(d, o, "byteStride", 0, what);
    if (stride != 0 && (stride < 4 || stride > 252 || stride % 4))
      d.fail(what + ": byteStride " + std::to_string(stride) + " is not a multiple of 4 in [4, 252]");
    v.stride = uint32_t(stride);
    if (const Json* ext = object_member(d, o, "extensions", what))
      if (const Json* m = member(*ext, "EXT_meshopt_compression")) {
        if (!m->is_object()) d.fail(what + ": EXT_meshopt_compression must be an object");
        v.meshopt = m;
      }
  }
}

}  // namespace

void Document::fail(const std::string& what) const { throw Error(file + ": " + what); }

void Document::warn(const std::string& what) const {
  if (warnings && warnings->size() < 200) warnings->push_back(file + ": " + what);
}

bool Document::uses(const std::string& extension) const {
  for (const std::string& e : extensions_used)
    if (e == extension) return true;
  return false;
}

const Json& Document::array(const char* name) const {
  static const Json empty = Json::array();
  const Json* a = member(json, name);
  if (!a) return empty;
  if (!a->is_array()) fail(std::string(name) + " must be an array");
  return *a;
}

const Json& Document::element(const char* name, int64_t index, const std::string& what) const {
  const Json& a = array(name);
  if (index < 0 || uint64_t(index) >= a.size())
    fail(what + ": " + std::string(name) + " index " + std::to_string(index) + " does not exist (the file has " +
         std::to_string(a.size()) + ")");
  const Json& e = a[size_t(index)];
  if (!e.is_object()) fail(std::string(name) + "[" + std::to_string(index) + "] must be an object");
  return e;
}

const Buffer& Document::buffer(int index, const std::string& what) const {
  if (index < 0 || size_t(index) >= buffers.size())
    fail(what + ": buffer " + std::to_string(index) + " does not exist (the file has " +
         std::to_string(buffers.size()) + ")");
  const Buffer& b = buffers[size_t(index)];
  if (!b.present) fail(what + ": buffer " + std::to_string(index) + " has no data: " + b.missing_why);
  return b;
}

Bytes Document::view(int index, const std::string& what) {
  if (index < 0 || size_t(index) >= views.size())
    fail(what + ": bufferView " + std::to_string(index) + " does not exist (the file has " +
         std::to_string(views.size()) + ")");
  const BufferView& v = views[size_t(index)];
  const std::string vwhat = "bufferView " + std::to_string(index);
  if (v.meshopt) {
    if (decoded_.size() < views.size()) decoded_.resize(views.size());
    auto& slot = decoded_[size_t(index)];
    if (!slot) slot = std::make_unique<std::vector<uint8_t>>(decode_meshopt_view(*this, *v.meshopt, v.length, vwhat));
    return {slot->data(), slot->size()};
  }
  const Buffer& b = buffer(v.buffer, vwhat);
  const uint64_t size = b.data.size();
  if (v.offset > size || v.length > size - v.offset)
    fail(vwhat + ": bytes [" + std::to_string(v.offset) + ", " + std::to_string(v.offset + v.length) +
         ") exceed buffer " + std::to_string(v.buffer) + " of " + std::to_string(size) + " bytes");
  return {b.data.data() + v.offset, size_t(v.length)};
}

const uint8_t* Document::view_range(int index, uint64_t offset, size_t elem, size_t stride, size_t count,
                                    const std::string& what) {
  const Bytes bytes = view(index, what);
  if (count == 0) return bytes.data;
  // Overflow-safe: count ≤ 2^28 and stride ≤ 2^16 (checked by callers).
  const uint64_t need = offset + uint64_t(stride) * (count - 1) + elem;
  if (offset > bytes.size || need > bytes.size)
    fail(what + ": " + std::to_string(count) + " elements of " + std::to_string(elem) + " bytes (stride " +
         std::to_string(stride) + ", offset " + std::to_string(offset) + ") need " + std::to_string(need) +
         " bytes but bufferView " + std::to_string(index) + " has " + std::to_string(bytes.size));
  return bytes.data + offset;
}

std::vector<uint8_t> read_uri(const Document& doc, const std::string& uri, const std::string& what, UriUse use) {
  const std::string where = doc.file + ": " + what;
  if (is_data_uri(uri)) {
    DataUri d = decode_data_uri(uri, where);
    static const char* const buffer_types[] = {"application/octet-stream", "application/gltf-buffer"};
    static const char* const image_types[] = {"image/png", "image/jpeg", "image/webp", "image/ktx2", "image/bmp",
                                              "image/gif", "application/octet-stream"};
    bool known = false;
    if (use == UriUse::Buffer)
      for (const char* t : buffer_types) known |= d.media_type == t;
    else
      for (const char* t : image_types) known |= d.media_type == t;
    if (!known)
      throw Error(where + ": unsupported " + describe_uri(uri) + ": media type '" + printable(d.media_type, 40) +
                  "' is not one glTF uses for " + (use == UriUse::Buffer ? "buffers" : "images"));
    return std::move(d.bytes);
  }
  const fs::path p = resolve_uri(doc.guard, uri, where);
  doc.files_read.push_back(p.string());
  return read_file(p, kMaxFileBytes, where, describe_uri(uri));
}

std::unique_ptr<Document> read_document(const std::string& path, const ReadOptions& options,
                                        std::vector<std::string>* warnings) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw Error(path + ": no such file");
  const std::string bytes = read_text_file(path, size_t(kMaxFileBytes));
  auto doc = std::make_unique<Document>();
  Document& d = *doc;
  d.file = path;
  d.files_read.push_back(path);
  d.warnings = warnings;
  d.guard.base = fs::weakly_canonical(fs::absolute(fs::path(path)).parent_path(), ec);
  d.guard.allow_outside = options.allow_outside_uris;
  d.glb = bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0;
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));

  std::string bin;
  bool has_bin = false;
  if (!d.glb) {
    if (bytes.compare(0, 3, "\xEF\xBB\xBF") == 0) parse_json(bytes, 0, bytes.size(), path);  // names the BOM
    if (looks_like_html(bytes))
      throw Error(path + ": not a glTF file (it looks like an HTML/XML page, perhaps a download error page)");
    if (ext == ".glb") throw Error(path + ": not a binary glTF file (no 'glTF' magic)");
    size_t i = 0;
    while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
    if (i == bytes.size() || bytes[i] != '{') throw Error(path + ": not a glTF file (expected a JSON object)");
    d.json = parse_json(bytes, 0, bytes.size(), path);
  } else {
    if (bytes.size() < 20) throw Error(path + ": truncated binary glTF (" + std::to_string(bytes.size()) + " bytes)");
    const uint32_t version = read_u32(bytes, 4), length = read_u32(bytes, 8);
    if (version != 2) throw Error(path + ": binary glTF version " + std::to_string(version) + ", expected 2");
    if (length > bytes.size())
      throw Error(path + ": binary glTF header declares " + std::to_string(length) + " bytes but the file has " +
                  std::to_string(bytes.size()));
    const uint64_t json_len = read_u32(bytes, 12);
    if (read_u32(bytes, 16) != 0x4E4F534A) throw Error(path + ": first GLB chunk is not JSON");
    if (20 + json_len > length) throw Error(path + ": GLB JSON chunk runs past the end of the file");
    d.json = parse_json(bytes, 20, size_t(20 + json_len), path);
    const uint64_t at = 20 + ((json_len + 3) & ~uint64_t(3));
    if (at + 8 <= length) {
      const uint64_t bin_len = read_u32(bytes, size_t(at));
      if (at + 8 + bin_len > length) throw Error(path + ": GLB BIN chunk runs past the end of the file");
      if (read_u32(bytes, size_t(at + 4)) == 0x004E4942) {
        bin = bytes.substr(size_t(at + 8), size_t(bin_len));
        has_bin = true;
      }
    }
  }
  if (!d.json.is_object()) throw Error(path + ": not a glTF file (expected a JSON object)");
  const Json* asset = member(d.json, "asset");
  if (!asset || !asset->is_object()) d.fail("has no asset object (not glTF 2.0)");
  const std::string version = string(d, *asset, "version", "", "asset");
  if (version.rfind("2.", 0) != 0) d.fail("asset version '" + printable(version, 20) + "' is not 2.x");
  d.extensions_used = string_list(d, "extensionsUsed");
  d.extensions_required = string_list(d, "extensionsRequired");
  read_buffers(d, bin, has_bin);
  read_views(d);
  return doc;
}

}  // namespace prism::render::gltf
