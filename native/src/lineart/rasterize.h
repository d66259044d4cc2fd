// Internal: the scan conversion shared by the depth buffer and the enhanced
// frame buffer. Perspective-correct: 1/z (and barycentrics / z) are linear in
// screen space.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "surfvol/lineart_camera.h"
#include "surfvol/mesh.h"

namespace surfvol::detail {

// Calls visit(triangle, x, y, z, lambda) for every pixel centre covered by a
// triangle that is nearer than what `depth` holds, after storing z there.
// `depth` has width * height entries, +infinity for "nothing yet".
// Triangles with a corner at or behind the near plane are skipped.
template <class Visit>
void rasterize(MeshView mesh, const Projection& projection, double near, std::vector<float>& depth, Visit&& visit) {
  const DrawingCamera& camera = projection.camera();
  std::vector<std::array<double, 3>> screen(mesh.num_vertices());
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
    screen[v] = projection.project({mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]});
  const bool ortho = camera.orthographic;
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const auto& a = screen[std::size_t(mesh.triangles[3 * t])];
    const auto& b = screen[std::size_t(mesh.triangles[3 * t + 1])];
    const auto& c = screen[std::size_t(mesh.triangles[3 * t + 2])];
    if (!ortho && (a[2] <= near || b[2] <= near || c[2] <= near)) continue;
    const double area = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    if (area == 0 || !std::isfinite(area)) continue;
    // Per-corner weights: 1/z for perspective, 1 for orthographic.
    const double qa = ortho ? 1 : 1 / a[2], qb = ortho ? 1 : 1 / b[2], qc = ortho ? 1 : 1 / c[2];
    const int x0 = std::max(0, int(std::floor(std::min({a[0], b[0], c[0]}))));
    const int x1 = std::min(camera.width - 1, int(std::ceil(std::max({a[0], b[0], c[0]}))));
    const int y0 = std::max(0, int(std::floor(std::min({a[1], b[1], c[1]}))));
    const int y1 = std::min(camera.height - 1, int(std::ceil(std::max({a[1], b[1], c[1]}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;  // pixel centre
        const double wa = ((b[0] - px) * (c[1] - py) - (c[0] - px) * (b[1] - py)) / area;
        const double wb = ((c[0] - px) * (a[1] - py) - (a[0] - px) * (c[1] - py)) / area;
        const double wc = 1 - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        const double q = wa * qa + wb * qb + wc * qc;
        const std::array<double, 3> lambda{wa * qa / q, wb * qb / q, wc * qc / q};
        const double z = lambda[0] * a[2] + lambda[1] * b[2] + lambda[2] * c[2];
        float& d = depth[std::size_t(y) * std::size_t(camera.width) + std::size_t(x)];
        if (float(z) < d) {
          d = float(z);
          visit(t, x, y, z, lambda);
        }
      }
  }
}

}  // namespace surfvol::detail
