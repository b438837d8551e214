#include "uplift/spectrum_plot.h"

#include <algorithm>
#include <cstdio>

namespace prism {
namespace {

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

}  // namespace

std::string spectrum_sheet_svg(const std::vector<PlotCurve>& legend, const std::vector<PlotPanel>& panels) {
  const int cols = 6, cw = 230, ch = 150, pad_l = 30, pad_r = 8, pad_t = 20, pad_b = 22, top = 36;
  const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  const int width = cols * cw, height = top + rows * ch;
  std::string svg;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" font-family=\"sans-serif\" "
                "font-size=\"10\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
                width, height);
  svg += buf;
  int lx = 10;
  for (const PlotCurve& c : legend) {
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%d\" y1=\"18\" x2=\"%d\" y2=\"18\" stroke=\"%s\" stroke-width=\"2\"%s/>"
                  "<text x=\"%d\" y=\"22\" font-size=\"12\">%s</text>\n",
                  lx, lx + 24, c.colour.c_str(), c.dashed ? " stroke-dasharray=\"4 3\"" : "", lx + 30,
                  escape(c.label).c_str());
    svg += buf;
    lx += 40 + 7 * static_cast<int>(c.label.size());
  }
  for (size_t p = 0; p < panels.size(); ++p) {
    const int x0 = static_cast<int>(p % cols) * cw, y0 = top + static_cast<int>(p / cols) * ch;
    const int pw = cw - pad_l - pad_r, ph = ch - pad_t - pad_b;
    const int ax = x0 + pad_l, ay = y0 + pad_t;
    std::snprintf(buf, sizeof buf,
                  "<text x=\"%d\" y=\"%d\" font-size=\"11\">%s</text>\n"
                  "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"none\" stroke=\"#999\"/>\n"
                  "<text x=\"%d\" y=\"%d\">400</text><text x=\"%d\" y=\"%d\">700 nm</text>"
                  "<text x=\"%d\" y=\"%d\">1</text><text x=\"%d\" y=\"%d\">0</text>\n",
                  ax, y0 + 14, escape(panels[p].title).c_str(), ax, ay, pw, ph,
                  ax + pw * 40 / 470 - 8, ay + ph + 13, ax + pw * 340 / 470 - 8, ay + ph + 13, x0 + 18, ay + 8,
                  x0 + 18, ay + ph);
    svg += buf;
    for (size_t c = 0; c < panels[p].curves.size() && c < legend.size(); ++c) {
      std::string pts;
      for (int i = 0; i < kGridCount; i += 5) {
        const double v = std::clamp(panels[p].curves[c][i], 0.0, 1.0);
        std::snprintf(buf, sizeof buf, "%.1f,%.1f ", ax + pw * double(i) / (kGridCount - 1), ay + ph * (1 - v));
        pts += buf;
      }
      std::snprintf(buf, sizeof buf, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"1.3\"%s points=\"",
                    legend[c].colour.c_str(), legend[c].dashed ? " stroke-dasharray=\"4 3\"" : "");
      svg += buf;
      svg += pts + "\"/>\n";
    }
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace prism
