#pragma once
// prism.Cube: a cube file's bytes with its header and, built on first use,
// one uplifter per interpolation mode (cubes.cpp; fitting.cpp returns them).
#include <memory>
#include <mutex>
#include <string>

#include "uplift/cube_file.h"
#include "uplift/uplifter.h"

namespace prism::python {

struct Cube {
  std::string source;  // builtin name, path, or "fitted <model> cube"
  std::string bytes;   // the cube file
  CubeHeader header;
  std::string report;  // a fit's report (the lines `prism fit` prints)
  // Lazily decoded uplifters (decoding a moment cube costs a few ms).
  const Uplifter& uplifter(Interpolation interp) const;

  static std::shared_ptr<Cube> from_bytes(std::string bytes, std::string source);
  static std::shared_ptr<Cube> load(const std::string& name_or_path);

 private:
  mutable std::mutex mutex_;
  mutable std::unique_ptr<Uplifter> spectra_, coeff_;
};

}  // namespace prism::python
