#include "tools/wavelength_range.h"

#include <cmath>
#include <sstream>

#include "common/error.h"
#include "uplift/wavelengths.h"

namespace prism::cli {

std::vector<float> parse_wavelength_range(const std::string& spec) {
  double a, b, s;
  char c1, c2;
  std::istringstream in(spec);
  if (!(in >> a >> c1 >> b >> c2 >> s) || c1 != ':' || c2 != ':' || !in.eof() ||
      !std::isfinite(a) || !std::isfinite(b) || !std::isfinite(s))
    throw Error("--wavelengths: '" + spec + "' is not start:end:step");
  if (s <= 0 || b < a) throw Error("--wavelengths: need step > 0 and end >= start");
  if (a < kLambdaMin || b > kLambdaMax)
    throw Error("--wavelengths: range must lie inside 360..830 nm");
  if ((b - a) / s > 100000) throw Error("--wavelengths: more than 100000 wavelengths");
  std::vector<float> out;
  for (int i = 0;; ++i) {
    const double l = a + i * s;
    if (l > b + 1e-9) break;
    out.push_back(static_cast<float>(l));
  }
  return out;
}

}  // namespace prism::cli
