#include "surfvol/polylines.h"

#include <cstdio>

#include "surfvol/errors.h"

namespace surfvol {

std::vector<int32_t> polyline_segments(const Polylines& lines) {
  std::vector<int32_t> segments;
  segments.reserve(2 * lines.num_points());
  for (std::size_t i = 0; i < lines.size(); ++i)
    for (uint32_t p = lines.offsets[i]; p + 1 < lines.offsets[i + 1]; ++p)
      segments.insert(segments.end(), {int32_t(p), int32_t(p + 1)});
  return segments;
}

void write_obj_polylines(const std::string& path, std::span<const NamedPolylines> groups) {
  for (const NamedPolylines& g : groups) {
    const Polylines& l = *g.lines;
    if (l.offsets.empty() || l.offsets.front() != 0 || l.offsets.back() != l.num_points() ||
        l.points.size() % 3 != 0)
      throw InvalidInput("polylines '" + g.name + "': offsets must run from 0 to the number of points (" +
                         std::to_string(l.num_points()) + ")");
    if (g.name.empty() || g.name.find_first_of(" \t\r\n") != std::string::npos)
      throw InvalidInput("polyline group name '" + g.name + "' must be a non-empty word (OBJ object name)");
  }
  // stdio with %.9g: an order of magnitude faster than iostreams for
  // millions of coordinates, and round-trips float precision.
  std::FILE* out = std::fopen(path.c_str(), "w");  // nothing below throws before fclose
  if (!out) throw Error("cannot write '" + path + "'");
  std::fprintf(out, "# written by surfvol: polylines as OBJ line elements\n");
  std::size_t first_point = 1;  // OBJ indices are 1-based and global over the file
  for (const NamedPolylines& g : groups) {
    const Polylines& l = *g.lines;
    std::fprintf(out, "o %s\n", g.name.c_str());
    for (std::size_t p = 0; p < l.num_points(); ++p)
      std::fprintf(out, "v %.9g %.9g %.9g\n", l.points[3 * p], l.points[3 * p + 1], l.points[3 * p + 2]);
    for (std::size_t i = 0; i < l.size(); ++i) {
      if (l.offsets[i + 1] - l.offsets[i] < 2) continue;  // a single point draws nothing
      std::fputc('l', out);
      for (uint32_t p = l.offsets[i]; p < l.offsets[i + 1]; ++p) std::fprintf(out, " %zu", first_point + p);
      std::fputc('\n', out);
    }
    first_point += l.num_points();
  }
  const bool failed = std::ferror(out) != 0;
  if (std::fclose(out) != 0 || failed) throw Error("writing '" + path + "' failed");
}

}  // namespace surfvol
