#pragma once
// The project's wavelength range: that of the CIE 1931 observer we ship.
// All colorimetry integrates on the 1 nm grid over [kLambdaMin, kLambdaMax].
namespace prism {

constexpr double kLambdaMin = 360.0;
constexpr double kLambdaMax = 830.0;
constexpr int kGridCount = 471;  // 360, 361, ..., 830
constexpr double kLambdaRange = kLambdaMax - kLambdaMin;

inline constexpr double grid_lambda(int i) { return kLambdaMin + i; }

}  // namespace prism
