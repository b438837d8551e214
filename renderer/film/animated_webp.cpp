#include "renderer/film/animated_webp.h"

#include <webp/encode.h>
#include <webp/mux.h>

#include <cmath>

#include "common/error.h"
#include "uplift/spectra_csv.h"

namespace prism::render {

struct AnimatedWebp::Impl {
  std::string path;
  int width = 0, height = 0;
  double frame_ms = 0;
  int frames = 0;
  WebPAnimEncoder* encoder = nullptr;
  WebPConfig config{};
};

AnimatedWebp::AnimatedWebp(const std::string& path, int width, int height, double fps) : impl_(std::make_unique<Impl>()) {
  impl_->path = path, impl_->width = width, impl_->height = height;
  impl_->frame_ms = 1000.0 / fps;
  WebPAnimEncoderOptions options;
  if (!WebPAnimEncoderOptionsInit(&options) || !WebPConfigInit(&impl_->config))
    throw Error(path + ": the WebP library does not match its headers");
  options.anim_params.loop_count = 0;
  impl_->config.lossless = 1;
  impl_->config.quality = 50;  // lossless effort: quick
  impl_->encoder = WebPAnimEncoderNew(width, height, &options);
  if (!impl_->encoder) throw Error(path + ": cannot start a WebP animation of " + std::to_string(width) + "x" +
                                   std::to_string(height) + " pixels");
}

AnimatedWebp::~AnimatedWebp() {
  if (impl_->encoder) WebPAnimEncoderDelete(impl_->encoder);
}

void AnimatedWebp::add(const std::vector<unsigned char>& rgba) {
  if (rgba.size() != size_t(impl_->width) * size_t(impl_->height) * 4)
    throw Error(impl_->path + ": a frame of the wrong size");
  WebPPicture pic;
  if (!WebPPictureInit(&pic)) throw Error(impl_->path + ": the WebP library does not match its headers");
  pic.use_argb = 1;
  pic.width = impl_->width, pic.height = impl_->height;
  const bool ok = WebPPictureImportRGBA(&pic, rgba.data(), impl_->width * 4) &&
                  WebPAnimEncoderAdd(impl_->encoder, &pic, int(std::lround(impl_->frames * impl_->frame_ms)), &impl_->config);
  WebPPictureFree(&pic);
  if (!ok) throw Error(impl_->path + ": cannot encode frame " + std::to_string(impl_->frames) + " (" +
                       WebPAnimEncoderGetError(impl_->encoder) + ")");
  ++impl_->frames;
}

void AnimatedWebp::finish() {
  WebPData data;
  WebPDataInit(&data);
  const bool ok = WebPAnimEncoderAdd(impl_->encoder, nullptr, int(std::lround(impl_->frames * impl_->frame_ms)), nullptr) &&
                  WebPAnimEncoderAssemble(impl_->encoder, &data);
  if (!ok) throw Error(impl_->path + ": cannot assemble the animation (" + WebPAnimEncoderGetError(impl_->encoder) + ")");
  const std::string bytes(reinterpret_cast<const char*>(data.bytes), data.size);
  WebPDataClear(&data);
  write_file_atomically(impl_->path, bytes);
}

}  // namespace prism::render
