// The image loop shared by the ray casters (ray_traversal.h).
#include <string>

#include "common/parallel.h"
#include "surfvol/errors.h"
#include "volume/ray_traversal.h"

namespace surfvol::detail {
namespace {

Vec3 normalized(const Vec3& v) {
  const double l = std::hypot(v[0], v[1], v[2]);
  return {v[0] / l, v[1] / l, v[2] / l};
}
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }


}  // namespace

RangeBricks range_bricks(const std::array<int, 3>& n, int threads, const RangeRow& row) {
  RangeBricks r;
  r.cells = n;
  for (int a = 0; a < 3; ++a) r.blocks[a] = (n[a] + kRayBlock - 1) / kRayBlock;
  const std::size_t count = std::size_t(r.blocks[0]) * std::size_t(r.blocks[1]) * std::size_t(r.blocks[2]);
  constexpr float inf = std::numeric_limits<float>::infinity();
  r.block.assign(count, {inf, -inf});
  // Cells past the grid's end in the last bricks are never visited; empty ranges anyway.
  r.cell.assign(count * std::size_t(kBrickCells), {inf, -inf});
  // One task item per row of blocks (by, bz): its bricks and blocks are its own.
  const std::size_t block_rows = std::size_t(r.blocks[1]) * std::size_t(r.blocks[2]);
  parallel_for(block_rows, threads, [&](std::size_t begin, std::size_t end) {
    std::vector<float> lo(static_cast<std::size_t>(n[0])), hi(lo.size());
    for (std::size_t block_row = begin; block_row < end; ++block_row) {
      const int by = int(block_row % std::size_t(r.blocks[1])), bz = int(block_row / std::size_t(r.blocks[1]));
      const std::size_t first_block = block_index(r, 0, std::size_t(by), std::size_t(bz));
      for (int k = bz * kRayBlock; k < std::min(n[2], (bz + 1) * kRayBlock); ++k)
        for (int j = by * kRayBlock; j < std::min(n[1], (by + 1) * kRayBlock); ++j) {
          row(j, k, lo.data(), hi.data());
          for (int i = 0; i < n[0]; ++i) {
            const std::size_t b = first_block + std::size_t(i / kRayBlock);
            const float l = lo[std::size_t(i)], h = hi[std::size_t(i)];
            r.cell[b * kBrickCells + cell_in_brick(i, j, k)] = {l, h};
            r.block[b][0] = std::min(r.block[b][0], l);
            r.block[b][1] = std::max(r.block[b][1], h);
          }
        }
    }
  });
  return r;
}

GridBox active_box(const RangeBricks& r, double iso) {
  // The box of the blocks that hold iso, in block indices [lo, hi].
  std::array<int, 3> lo{r.blocks}, hi{-1, -1, -1};
  for (int bz = 0; bz < r.blocks[2]; ++bz)
    for (int by = 0; by < r.blocks[1]; ++by)
      for (int bx = 0; bx < r.blocks[0]; ++bx) {
        if (!range_holds(r.block[block_index(r, bx, by, bz)], iso)) continue;
        const int b[3] = {bx, by, bz};
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], b[a]);
          hi[a] = std::max(hi[a], b[a]);
        }
      }
  if (hi[0] < 0) return GridBox{{1, 1, 1}, {0, 0, 0}};  // empty
  // Tightened to cells: the lowest cell on an axis that holds iso lies in
  // a block of the box's lowest layer on that axis (every block that holds
  // iso has a cell that does), so the cells of the blocks on the box's
  // faces give the cell box. Rays then skip the empty cells at the edge of
  // the blocks as well (most of the rays of a frame miss the surface).
  std::array<int, 3> cell_lo{r.cells}, cell_hi{-1, -1, -1};
  for (int bz = lo[2]; bz <= hi[2]; ++bz)
    for (int by = lo[1]; by <= hi[1]; ++by) {
      const bool face_row = by == lo[1] || by == hi[1] || bz == lo[2] || bz == hi[2];
      // A row inside the box has face blocks only at its two ends.
      for (int bx = lo[0]; bx <= hi[0]; bx = face_row || bx == hi[0] ? bx + 1 : hi[0]) {
        const std::size_t block = block_index(r, bx, by, bz);
        if (!range_holds(r.block[block], iso)) continue;
        const std::array<float, 2>* brick = r.cell.data() + block * std::size_t(kBrickCells);
        for (int dz = 0; dz < kRayBlock; ++dz)
          for (int dy = 0; dy < kRayBlock; ++dy)
            for (int dx = 0; dx < kRayBlock; ++dx) {
              if (!range_holds(brick[cell_in_brick(dx, dy, dz)], iso)) continue;
              const int c[3] = {bx * kRayBlock + dx, by * kRayBlock + dy, bz * kRayBlock + dz};
              for (int a = 0; a < 3; ++a) {
                cell_lo[a] = std::min(cell_lo[a], c[a]);
                cell_hi[a] = std::max(cell_hi[a], c[a]);
              }
            }
      }
    }
  GridBox box;
  for (int a = 0; a < 3; ++a) {
    box.lo[a] = double(cell_lo[a]);
    box.hi[a] = double(cell_hi[a] + 1);
  }
  return box;
}

void render_image(const RaycastOptions& o, const std::function<RayHit(const Vec3&, const Vec3&)>& cast,
                  RaycastImage& img) {
  const Camera& cam = o.camera;
  if (cam.width < 1 || cam.height < 1) throw InvalidInput("camera width and height must be >= 1");
  if (!(cam.fov_y_degrees > 0 && cam.fov_y_degrees < 180))
    throw InvalidInput("camera fov_y_degrees must be in (0, 180)");
  if (!std::isfinite(cam.shift[0]) || !std::isfinite(cam.shift[1])) throw InvalidInput("camera shift must be finite");
  if (!std::isfinite(o.iso)) throw InvalidInput("iso-value must be finite");
  const Vec3 view{cam.target[0] - cam.eye[0], cam.target[1] - cam.eye[1], cam.target[2] - cam.eye[2]};
  if (!(std::hypot(view[0], view[1], view[2]) > 0)) throw InvalidInput("camera eye and target must differ");
  const Vec3 forward = normalized(view);
  const Vec3 side = cross(forward, cam.up);
  if (!(std::hypot(side[0], side[1], side[2]) > 1e-12))
    throw InvalidInput("camera up must not be parallel to the view");
  const Vec3 right = normalized(side), up = cross(right, forward);
  const double tan_half = std::tan(0.5 * cam.fov_y_degrees * M_PI / 180), aspect = double(cam.width) / cam.height;
  const double shift_x = 2 * tan_half * cam.shift[0], shift_y = 2 * tan_half * cam.shift[1];  // in the view plane

  img.width = cam.width;
  img.height = cam.height;
  const std::size_t pixels = std::size_t(cam.width) * std::size_t(cam.height);
  img.rgb.assign(3 * pixels, 0.0f);
  img.depth.assign(pixels, std::numeric_limits<float>::infinity());
  img.normals.assign(3 * pixels, 0.0f);
  // 8 x 8 pixel tiles, in Morton (Z) order inside groups of 8 x 8 tiles and
  // the groups row by row: consecutive tiles are neighbours in both
  // directions, so nearby rays meet the same cells while their ranges and
  // the spline caster's cube coefficients are still cached. Indices past the
  // image (in the groups at its right and lower edges) are skipped.
  const int tiles_x = (cam.width + 7) / 8, tiles_y = (cam.height + 7) / 8;
  const std::size_t groups_x = std::size_t(tiles_x + 7) / 8, groups_y = std::size_t(tiles_y + 7) / 8;
  detail::parallel_for(
      groups_x * groups_y * 64, o.threads,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t index = begin; index < end; ++index) {
          const std::size_t group = index / 64, in_group = index % 64;
          int tx = int(group % groups_x) * 8, ty = int(group / groups_x) * 8;
          for (int bit = 0; bit < 3; ++bit) {
            tx += int(in_group >> (2 * bit) & 1) << bit;
            ty += int(in_group >> (2 * bit + 1) & 1) << bit;
          }
          if (tx >= tiles_x || ty >= tiles_y) continue;
          const int x0 = tx * 8, y0 = ty * 8;
          for (int y = y0; y < std::min(y0 + 8, cam.height); ++y)
            for (int x = x0; x < std::min(x0 + 8, cam.width); ++x) {
              const double px = (2 * (x + 0.5) / cam.width - 1) * tan_half * aspect + shift_x;
              const double py = (1 - 2 * (y + 0.5) / cam.height) * tan_half + shift_y;
              const Vec3 dir =
                  normalized({forward[0] + px * right[0] + py * up[0], forward[1] + px * right[1] + py * up[1],
                              forward[2] + px * right[2] + py * up[2]});
              const std::size_t p = std::size_t(y) * std::size_t(cam.width) + std::size_t(x);
              const RayHit h = cast(cam.eye, dir);
              float* rgb = &img.rgb[3 * p];
              if (!h.hit) {
                for (int c = 0; c < 3; ++c) rgb[c] = float(o.shading.background[c]);
                continue;
              }
              img.depth[p] = float(h.t);
              for (int c = 0; c < 3; ++c) img.normals[3 * p + std::size_t(c)] = float(h.normal[c]);
              // Phong with a headlight, two-sided: the normal is turned towards the viewer.
              const Vec3 to_eye{-dir[0], -dir[1], -dir[2]};
              const double facing = dot(h.normal, to_eye);
              const double nl = std::abs(facing);
              const double spec = std::pow(std::max(0.0, 2 * nl * nl - 1), o.shading.shininess);  // (r·v) for l = v
              for (int c = 0; c < 3; ++c)
                rgb[c] = float(std::clamp(o.shading.colour[c] * (o.shading.ambient + o.shading.diffuse * nl) +
                                              o.shading.specular * spec,
                                          0.0, 1.0));
            }
        }
      },
      o.progress);
  img.hits = 0;
  for (float d : img.depth) img.hits += std::isfinite(d);
}

}  // namespace surfvol::detail
