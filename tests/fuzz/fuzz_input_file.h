#pragma once
// The fuzz targets whose readers take a path (glTF, EXR, HDR): the input is
// written to a private file in /dev/shm (a RAM disk, when there is one) and
// the file is removed after the run. One folder per process, so parallel
// fuzzers (-jobs, -workers) never share a file.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace prism_fuzz {

inline std::filesystem::path work_dir(const char* target) {
  static const std::filesystem::path dir = [target] {
    const std::filesystem::path base =
        std::filesystem::exists("/dev/shm") ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path();
    auto d = base / (std::string("prism_") + target + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes data[0, size) to work_dir(target)/name and removes it on scope exit.
class InputFile {
 public:
  InputFile(const char* target, const std::string& name, const uint8_t* data, size_t size)
      : path_((work_dir(target) / name).string()) {
    std::ofstream f(path_, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  ~InputFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace prism_fuzz
