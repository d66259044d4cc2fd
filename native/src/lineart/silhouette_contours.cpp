// Silhouettes of the enhanced frame buffer as the contour n·v = level
// (thesis 3.5.2: "the silhouette that has been grabbed from an image buffer
// and converted to a set of polygons"), by marching squares over the pixel
// centres, chained into polylines. See frame_buffer.h.
#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <utility>
#include <vector>

#include "surfvol/errors.h"
#include "surfvol/frame_buffer.h"

namespace surfvol {

ImagePolylines silhouette_contours(const FrameBuffer& fb, double level) {
  if (fb.width <= 0 || fb.height <= 0 || fb.n_dot_v.size() != fb.size())
    throw InvalidInput("silhouette_contours: the frame buffer is empty or inconsistent");
  if (!std::isfinite(level)) throw InvalidInput("silhouette_contours: level must be finite");
  const std::size_t W = std::size_t(fb.width), H = std::size_t(fb.height);
  auto f = [&](std::size_t i, std::size_t j) { return double(fb.n_dot_v[j * W + i]) - level; };
  // Edge ids: horizontal edge (i,j)-(i+1,j) is 2(jW+i), vertical (i,j)-(i,j+1) is 2(jW+i)+1.
  auto horizontal = [&](std::size_t i, std::size_t j) { return uint64_t(2 * (j * W + i)); };
  auto vertical = [&](std::size_t i, std::size_t j) { return uint64_t(2 * (j * W + i) + 1); };
  std::unordered_map<uint64_t, std::array<double, 2>> crossing;  // edge -> point
  auto point_on = [&](uint64_t edge) {
    auto it = crossing.find(edge);
    if (it != crossing.end()) return;
    const std::size_t cell = edge / 2, i = cell % W, j = cell / W;
    const bool vert = edge & 1;
    const double f0 = f(i, j), f1 = vert ? f(i, j + 1) : f(i + 1, j);
    const double t = f0 / (f0 - f1);
    crossing[edge] = {i + 0.5 + (vert ? 0 : t), j + 0.5 + (vert ? t : 0)};
  };
  std::vector<std::pair<uint64_t, uint64_t>> segments;
  for (std::size_t j = 0; j + 1 < H; ++j)
    for (std::size_t i = 0; i + 1 < W; ++i) {
      const double a = f(i, j), b = f(i + 1, j), c = f(i + 1, j + 1), d = f(i, j + 1);
      const bool ia = a > 0, ib = b > 0, ic = c > 0, id = d > 0;
      const uint64_t top = horizontal(i, j), right = vertical(i + 1, j), bottom = horizontal(i, j + 1),
                     left = vertical(i, j);
      std::vector<uint64_t> cut;
      if (ia != ib) cut.push_back(top);
      if (ib != ic) cut.push_back(right);
      if (ic != id) cut.push_back(bottom);
      if (id != ia) cut.push_back(left);
      for (uint64_t e : cut) point_on(e);
      if (cut.size() == 2) {
        segments.emplace_back(cut[0], cut[1]);
      } else if (cut.size() == 4) {
        // Saddle: the cell mean decides which diagonal pair is connected.
        const bool centre = 0.25 * (a + b + c + d) > 0;
        if (centre == ia) {  // the inside of a connects through the centre: cut off b and d
          segments.emplace_back(top, right);
          segments.emplace_back(bottom, left);
        } else {             // cut off a and c
          segments.emplace_back(left, top);
          segments.emplace_back(right, bottom);
        }
      }
    }
  // Chain segments that share a crossing (at most two per edge).
  std::unordered_map<uint64_t, std::array<int64_t, 2>> at;
  at.reserve(crossing.size());
  for (std::size_t s = 0; s < segments.size(); ++s)
    for (uint64_t e : {segments[s].first, segments[s].second}) {
      auto [it, fresh] = at.try_emplace(e, std::array<int64_t, 2>{-1, -1});
      it->second[it->second[0] < 0 ? 0 : 1] = int64_t(s);
    }
  std::vector<uint8_t> used(segments.size(), 0);
  auto extend = [&](std::vector<uint64_t>& chain) {
    for (;;) {
      const auto& pair = at[chain.back()];
      int64_t next = -1;
      for (int64_t s : pair)
        if (s >= 0 && !used[std::size_t(s)]) next = s;
      if (next < 0) return;
      used[std::size_t(next)] = 1;
      const auto& seg = segments[std::size_t(next)];
      chain.push_back(seg.first == chain.back() ? seg.second : seg.first);
    }
  };
  ImagePolylines out;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    if (used[s]) continue;
    used[s] = 1;
    std::vector<uint64_t> chain{segments[s].first, segments[s].second};
    extend(chain);
    if (chain.back() != chain.front()) {  // open: grow the other end too
      std::reverse(chain.begin(), chain.end());
      extend(chain);
    }
    for (uint64_t e : chain) {
      const auto& p = crossing[e];
      out.points.insert(out.points.end(), {p[0], p[1]});
    }
    out.offsets.push_back(uint32_t(out.num_points()));
  }
  return out;
}

}  // namespace surfvol
