// Colours for per-vertex scalars, shown in Blender as a colour attribute.
#include <algorithm>
#include <cmath>

#include "surfvol/errors.h"
#include "surfvol/mesh.h"

namespace surfvol {

namespace {

// RGBA per value: colour(t, rgb) fills rgb for finite values; non-finite ones are grey.
template <class Colour>
std::vector<float> map_colors(std::span<const double> values, const Colour& colour) {
  std::vector<float> rgba(4 * values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    float* c = &rgba[4 * i];
    c[3] = 1.0f;
    if (std::isfinite(values[i])) {
      colour(values[i], c);
    } else {
      c[0] = c[1] = c[2] = 0.25f;
    }
  }
  return rgba;
}

}  // namespace

std::vector<float> diverging_colors(std::span<const double> values, double vmin, double vmax) {
  if (!(vmax > vmin)) vmax = vmin + 1.0;  // constant field: everything maps to the middle
  // Blue - white - red (linear RGB), a perceptually even, colour-blind-safe
  // diverging map in the style of Moreland's "cool to warm".
  static const float blue[3] = {0.085f, 0.180f, 0.620f}, white[3] = {0.90f, 0.90f, 0.90f},
                     red[3] = {0.600f, 0.030f, 0.040f};
  return map_colors(values, [&](double v, float* c) {
    const double t = std::clamp((v - vmin) / (vmax - vmin), 0.0, 1.0) * 2.0 - 1.0;  // [-1, 1]
    const float* end = t < 0 ? blue : red;
    const float a = float(std::abs(t));
    for (int k = 0; k < 3; ++k) c[k] = white[k] + a * (end[k] - white[k]);
  });
}

std::vector<float> rainbow_colors(std::span<const double> values, double vmin, double vmax) {
  if (!(vmax > vmin)) vmax = vmin + 1.0;
  // Hue from 240° (blue) down to 0° (red) at full saturation and value, in
  // sRGB, converted to linear RGB (what colour attributes hold).
  auto linear = [](double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); };
  return map_colors(values, [&](double v, float* c) {
    const double h = 4.0 * (1.0 - std::clamp((v - vmin) / (vmax - vmin), 0.0, 1.0));  // 0 red .. 4 blue
    const int sector = std::min(3, int(h));
    const double f = h - sector;
    double rgb[3];
    switch (sector) {
      case 0: rgb[0] = 1, rgb[1] = f, rgb[2] = 0; break;       // red -> yellow
      case 1: rgb[0] = 1 - f, rgb[1] = 1, rgb[2] = 0; break;   // yellow -> green
      case 2: rgb[0] = 0, rgb[1] = 1, rgb[2] = f; break;       // green -> cyan
      default: rgb[0] = 0, rgb[1] = 1 - f, rgb[2] = 1; break;  // cyan -> blue
    }
    for (int k = 0; k < 3; ++k) c[k] = float(linear(rgb[k]));
  });
}

double symmetric_range(std::span<const double> values, double percentile) {
  if (!(percentile > 0 && percentile <= 100)) throw InvalidInput("percentile must be in (0, 100], got " + std::to_string(percentile));
  std::vector<double> mags;
  mags.reserve(values.size());
  for (double v : values)
    if (std::isfinite(v)) mags.push_back(std::abs(v));
  if (mags.empty()) return 1.0;
  const auto k = std::size_t(std::llround((percentile / 100.0) * double(mags.size() - 1)));
  std::nth_element(mags.begin(), mags.begin() + std::ptrdiff_t(k), mags.end());
  return mags[k] > 0 ? mags[k] : 1.0;
}

}  // namespace surfvol
