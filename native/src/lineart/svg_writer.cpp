// SVG output of a line drawing: plain paths, one per stroke, grouped by layer.
#include <array>
#include <cstdio>
#include <string>
#include <utility>

#include "lineart/vector_common.h"
#include "surfvol/vector_drawing.h"

namespace surfvol {

namespace {
constexpr std::array<std::pair<StrokeLayer, const char*>, 4> kLayers{{{StrokeLayer::Silhouette, "silhouettes"},
                                                                       {StrokeLayer::Hatch, "hatches"},
                                                                       {StrokeLayer::CrossHatch, "cross_hatches"},
                                                                       {StrokeLayer::Feature, "feature_lines"}}};
}

std::string svg_string(const Drawing& d, const VectorDrawingOptions& o) {
  detail::validate_drawing(d);
  for (const auto& [layer, name] : kLayers) detail::parse_color(detail::layer_color(o, layer));
  std::string s;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" "
                "width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\">\n",
                d.width, d.height, d.width, d.height);
  s += buf;
  if (o.background) s += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  for (const auto& [layer, name] : kLayers) {
    s += "<g id=\"" + std::string(name) + "\" fill=\"none\" stroke=\"" + detail::layer_color(o, layer) +
         "\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
    for (std::size_t k = 0; k < d.size(); ++k) {
      if (d.layers[k] != layer) continue;
      const auto path = [&](uint32_t a, uint32_t b, double width, const char* colour) {
        std::snprintf(buf, sizeof buf, "<path%s stroke-width=\"%.3g\" d=\"", colour, width);
        s += buf;
        for (uint32_t i = a; i < b; ++i) {
          std::snprintf(buf, sizeof buf, "%s%.2f %.2f", i == a ? "M" : " L", d.points[2 * i], d.points[2 * i + 1]);
          s += buf;
        }
        s += "\"/>\n";
      };
      if (detail::band_width(d, k) > 0) path(d.offsets[k], d.offsets[k + 1], detail::band_width(d, k), " stroke=\"#ffffff\"");
      detail::stroke_paths(d, k, [&](uint32_t a, uint32_t b, double width) { path(a, b, width, ""); });
    }
    s += "</g>\n";
  }
  s += "</svg>\n";
  return s;
}

void write_svg(const std::string& path, const Drawing& d, const VectorDrawingOptions& o) {
  detail::write_file(path, svg_string(d, o));
}

}  // namespace surfvol
