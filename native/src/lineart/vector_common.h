// Internal: shared parts of the SVG and PDF writers.
#pragma once
#include <array>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "surfvol/errors.h"
#include "surfvol/vector_drawing.h"

namespace surfvol::detail {

inline const std::string& layer_color(const VectorDrawingOptions& o, StrokeLayer layer) {
  switch (layer) {
    case StrokeLayer::Silhouette: return o.silhouette_color;
    case StrokeLayer::Hatch: return o.hatch_color;
    case StrokeLayer::CrossHatch: return o.cross_hatch_color;
    case StrokeLayer::Feature: break;
  }
  return o.feature_color;
}

// "#rrggbb" -> components in [0, 1]; throws InvalidInput otherwise.
inline std::array<double, 3> parse_color(const std::string& c) {
  unsigned r = 0, g = 0, b = 0;
  char tail = 0;
  if (c.size() != 7 || std::sscanf(c.c_str(), "#%2x%2x%2x%c", &r, &g, &b, &tail) != 3)
    throw InvalidInput("colour '" + c + "' is not of the form #rrggbb");
  return {r / 255.0, g / 255.0, b / 255.0};
}

inline double mean_width(const Drawing& d, std::size_t stroke) {
  double s = 0;
  for (uint32_t i = d.offsets[stroke]; i < d.offsets[stroke + 1]; ++i) s += d.widths[i];
  return s / double(d.offsets[stroke + 1] - d.offsets[stroke]);
}

inline double band_width(const Drawing& d, std::size_t stroke) { return d.bands.empty() ? 0 : d.bands[stroke]; }

// Calls emit(first point, last point, width) for the paths of one stroke: the
// whole polyline at its mean width, or, for a stroke with a white band, one
// path per edge at the edge's mean width (its black portion varies along the
// stroke with the tone, and SVG and PDF have one width per path).
template <class Emit>
void stroke_paths(const Drawing& d, std::size_t stroke, Emit&& emit) {
  const uint32_t a = d.offsets[stroke], b = d.offsets[stroke + 1];
  if (band_width(d, stroke) <= 0) {
    emit(a, b, mean_width(d, stroke));
    return;
  }
  for (uint32_t i = a; i + 1 < b; ++i) emit(i, i + 2, 0.5 * (d.widths[i] + d.widths[i + 1]));
}

inline void validate_drawing(const Drawing& d) {
  const std::size_t n = d.num_points();
  if (d.points.size() != 2 * n || d.widths.size() != n || d.offsets.empty() || d.offsets.back() != n ||
      d.layers.size() != d.size() || (!d.bands.empty() && d.bands.size() != d.size()) || d.width <= 0 ||
      d.height <= 0)
    throw InvalidInput("drawing: inconsistent arrays or non-positive size");
}

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error("cannot open '" + path + "' for writing");
  out << text;
  if (!out.flush()) throw Error("writing '" + path + "' failed");
}

}  // namespace surfvol::detail
