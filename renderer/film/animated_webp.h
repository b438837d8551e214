#pragma once
// An animated WebP (a turntable's preview), through libwebp's animation
// encoder (libwebpmux, part of Debian's libwebp-dev): frames of 8-bit RGBA
// added one at a time (lossless, so a frame is its PNG's pixels), written
// atomically by finish(). libwebp stays out of this header.
#include <memory>
#include <string>
#include <vector>

namespace prism::render {

class AnimatedWebp {
 public:
  // Throws prism::Error "<path>: ..." when the encoder cannot be set up.
  AnimatedWebp(const std::string& path, int width, int height, double fps);
  ~AnimatedWebp();
  AnimatedWebp(const AnimatedWebp&) = delete;
  AnimatedWebp& operator=(const AnimatedWebp&) = delete;
  // rgba: width × height × 4 bytes, top row first.
  void add(const std::vector<unsigned char>& rgba);
  void finish();  // loops forever, like a GIF turntable

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace prism::render
