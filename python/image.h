#pragma once
// prism.Image: one rendered film with the options it was rendered with,
// exposed to numpy as views of these buffers (render.cpp).
#include <string>
#include <vector>

#include "renderer/integrator/aov.h"
#include "renderer/job/render_job.h"

namespace prism::python {

struct Image {
  render::RenderJob job;  // the options (save() writes the EXR `prism render` would)
  render::Film film;      // CIE XYZ
  std::vector<float> rgb;  // film in the output space: what the EXR's R, G, B hold (unless --xyz)
  bool has_spectral = false;
  render::SpectralFilm spectral;
  render::AovImages aov;
  std::vector<unsigned char> key_mask;  // the preview's exposure key (RenderOutcome::key_mask)
  int spp = 0, spp_requested = 0;
  bool stopped = false;      // by a StopToken, a progress callback or Ctrl-C
  bool interrupted = false;  // by Ctrl-C
  render::RenderStats stats;
  std::string summary, label;
};

// The image of an outcome: rgb computed as write_film_outputs does.
Image make_image(const render::RenderJob& job, render::Film film, int spp);

}  // namespace prism::python
