#pragma once
// A contact sheet of small spectrum plots as SVG (the paper's Figure 5):
// per constraint its measured spectrum, its moment round trip and each
// cube's uplift.
#include <string>
#include <vector>

#include "uplift/spectrum.h"

namespace prism {

struct PlotCurve {
  std::string label, colour;
  bool dashed = false;
};

struct PlotPanel {
  std::string title;
  std::vector<GridSpectrum> curves;  // one per PlotCurve
};

std::string spectrum_sheet_svg(const std::vector<PlotCurve>& legend, const std::vector<PlotPanel>& panels);

}  // namespace prism
