// Vector output of line drawings (thesis Section 3.5: the illustrations are
// resolution independent, the thesis writes Postscript). SVG and PDF are
// written directly by the core: Blender does not ship cairo, and the add-on's
// bundled module must not depend on it.
#pragma once
#include <string>

#include "surfvol/curvature_lines.h"

namespace surfvol {

struct VectorDrawingOptions {
  // One path per stroke with the stroke's mean per-point width (SVG and PDF
  // have one width per path). Colours per layer as "#rrggbb".
  std::string silhouette_color = "#000000", hatch_color = "#000000", cross_hatch_color = "#000000",
              feature_color = "#000000";
  bool background = true;  // a white rectangle behind the strokes
};

// SVG 1.1: one <g id="silhouettes|hatches|cross_hatches|feature_lines"> per
// layer (present even when empty), one <path> per stroke, round caps and
// joins, viewBox = the drawing's pixel size. Throws Error when the file
// cannot be written.
void write_svg(const std::string& path, const Drawing& drawing, const VectorDrawingOptions& options = {});
std::string svg_string(const Drawing& drawing, const VectorDrawingOptions& options = {});

// PDF 1.4, one page of width x height points (1 pixel = 1 pt), one
// uncompressed content stream with one stroked path per stroke (y flipped).
void write_pdf(const std::string& path, const Drawing& drawing, const VectorDrawingOptions& options = {});
std::string pdf_string(const Drawing& drawing, const VectorDrawingOptions& options = {});

}  // namespace surfvol
