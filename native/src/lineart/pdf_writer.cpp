// A minimal PDF 1.4 writer for line drawings: catalog, pages, one page, one
// uncompressed content stream of stroked paths, and a cross-reference table
// with the byte offset of every object (PDF 1.4 reference, Section 3.4).
#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "lineart/vector_common.h"
#include "surfvol/vector_drawing.h"

namespace surfvol {

std::string pdf_string(const Drawing& d, const VectorDrawingOptions& o) {
  detail::validate_drawing(d);
  char buf[160];
  std::string content;
  if (o.background) {
    std::snprintf(buf, sizeof buf, "1 1 1 rg 0 0 %d %d re f\n", d.width, d.height);
    content += buf;
  }
  content += "1 J 1 j\n";  // round caps and joins
  for (std::size_t k = 0; k < d.size(); ++k) {
    const auto c = detail::parse_color(detail::layer_color(o, d.layers[k]));
    const auto path = [&](uint32_t a, uint32_t b, double width, const std::array<double, 3>& colour) {
      std::snprintf(buf, sizeof buf, "%.3f %.3f %.3f RG %.3f w\n", colour[0], colour[1], colour[2], width);
      content += buf;
      for (uint32_t i = a; i < b; ++i) {
        // PDF's y axis points up; the drawing's down.
        std::snprintf(buf, sizeof buf, "%.2f %.2f %s\n", d.points[2 * i], d.height - d.points[2 * i + 1], i == a ? "m" : "l");
        content += buf;
      }
      content += "S\n";
    };
    if (detail::band_width(d, k) > 0) path(d.offsets[k], d.offsets[k + 1], detail::band_width(d, k), {1, 1, 1});
    detail::stroke_paths(d, k, [&](uint32_t a, uint32_t b, double width) { path(a, b, width, c); });
  }
  std::vector<std::string> objects;
  objects.push_back("<< /Type /Catalog /Pages 2 0 R >>");
  objects.push_back("<< /Type /Pages /Kids [3 0 R] /Count 1 >>");
  std::snprintf(buf, sizeof buf, "<< /Type /Page /Parent 2 0 R /MediaBox [0 0 %d %d] /Contents 4 0 R /Resources << >> >>",
                d.width, d.height);
  objects.push_back(buf);
  objects.push_back("<< /Length " + std::to_string(content.size()) + " >>\nstream\n" + content + "endstream");
  std::string pdf = "%PDF-1.4\n%\xe2\xe3\xcf\xd3\n";
  std::vector<std::size_t> offsets;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    offsets.push_back(pdf.size());
    pdf += std::to_string(i + 1) + " 0 obj\n" + objects[i] + "\nendobj\n";
  }
  const std::size_t xref = pdf.size();
  pdf += "xref\n0 " + std::to_string(objects.size() + 1) + "\n0000000000 65535 f \n";
  for (std::size_t off : offsets) {
    std::snprintf(buf, sizeof buf, "%010zu 00000 n \n", off);
    pdf += buf;
  }
  pdf += "trailer\n<< /Size " + std::to_string(objects.size() + 1) + " /Root 1 0 R >>\nstartxref\n" +
         std::to_string(xref) + "\n%%EOF\n";
  return pdf;
}

void write_pdf(const std::string& path, const Drawing& d, const VectorDrawingOptions& o) {
  detail::write_file(path, pdf_string(d, o));
}

}  // namespace surfvol
