// Gaussian or median filtering of the enhanced frame buffer (thesis 3.5.2:
// "we apply simple Gaussian or Median filters to remove high frequency noise
// from the attribute fields"). See frame_buffer.h.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "common/parallel.h"
#include "surfvol/errors.h"
#include "surfvol/frame_buffer.h"

namespace surfvol {

namespace {

// The filtered channels per pixel: normal (3), dir1 and dir2 in the
// double-angle form (cos 2θ, sin 2θ) — directions have no sign, so d and -d
// must average to d, not to zero — and grey.
constexpr int kChannels = 8;

std::array<float, kChannels> channels_of(const FrameBuffer& fb, std::size_t i) {
  const auto doubled = [](float x, float y) { return std::array<float, 2>{x * x - y * y, 2 * x * y}; };
  const auto a = doubled(fb.dir1[2 * i], fb.dir1[2 * i + 1]), b = doubled(fb.dir2[2 * i], fb.dir2[2 * i + 1]);
  return {fb.normal[3 * i], fb.normal[3 * i + 1], fb.normal[3 * i + 2], a[0], a[1], b[0], b[1], fb.grey[i]};
}

// A unit direction from the double-angle form (zero where it cancelled).
std::array<float, 2> halved(float c, float s) {
  const double len = std::hypot(c, s);
  if (!(len > 1e-6)) return {0, 0};
  const double t = 0.5 * std::atan2(s, c);
  return {float(std::cos(t)), float(std::sin(t))};
}

}  // namespace

void filter_frame_buffer(FrameBuffer& fb, const DrawingCamera& camera, BufferFilter filter, double radius) {
  if (filter == BufferFilter::None) return;
  if (!(radius > 0 && radius <= 16))
    throw InvalidInput("filter_frame_buffer: radius must be in (0, 16] pixels, got " + std::to_string(radius));
  if (camera.width != fb.width || camera.height != fb.height)
    throw InvalidInput("filter_frame_buffer: the camera's image size differs from the frame buffer's");
  const Projection proj(camera);
  const std::size_t n = fb.size(), width = std::size_t(fb.width), height = std::size_t(fb.height);
  std::vector<std::array<float, kChannels>> in(n), out(n);
  for (std::size_t i = 0; i < n; ++i)
    if (fb.triangle[i] >= 0) in[i] = out[i] = channels_of(fb, i);
  // Only foreground pixels at about the same depth take part (relative jump
  // at most 2 %, the fishbone's default depth break): filtering must not
  // blend a surface with the one it occludes, nor with the background.
  const auto same_surface = [&](std::size_t i, std::size_t j) {
    if (fb.triangle[j] < 0) return false;
    const float zi = fb.depth[i], zj = fb.depth[j];
    return std::abs(zi - zj) <= 0.02f * std::min(zi, zj);
  };
  const long reach = filter == BufferFilter::Gaussian ? long(std::ceil(2 * radius)) : long(std::round(radius));
  if (filter == BufferFilter::Gaussian) {
    // Separable normalised convolution (sigma = radius): each 1D pass divides
    // by the weight of the pixels that took part.
    std::vector<float> kernel(std::size_t(reach) + 1);
    for (long k = 0; k <= reach; ++k) kernel[std::size_t(k)] = float(std::exp(-0.5 * double(k * k) / (radius * radius)));
    const auto pass = [&](const std::vector<std::array<float, kChannels>>& src, std::vector<std::array<float, kChannels>>& dst,
                          bool horizontal) {
      detail::parallel_for(height, 0, [&](std::size_t y0, std::size_t y1) {
        for (std::size_t y = y0; y < y1; ++y)
          for (std::size_t x = 0; x < width; ++x) {
            const std::size_t i = y * width + x;
            if (fb.triangle[i] < 0) continue;
            std::array<double, kChannels> sum{};
            double total = 0;
            for (long k = -reach; k <= reach; ++k) {
              const long xx = long(x) + (horizontal ? k : 0), yy = long(y) + (horizontal ? 0 : k);
              if (xx < 0 || yy < 0 || xx >= long(width) || yy >= long(height)) continue;
              const std::size_t j = std::size_t(yy) * width + std::size_t(xx);
              if (!same_surface(i, j)) continue;
              const double w = kernel[std::size_t(std::abs(k))];
              for (int c = 0; c < kChannels; ++c) sum[std::size_t(c)] += w * src[j][std::size_t(c)];
              total += w;
            }
            for (int c = 0; c < kChannels; ++c) dst[i][std::size_t(c)] = float(sum[std::size_t(c)] / total);
          }
      });
    };
    std::vector<std::array<float, kChannels>> tmp = in;
    pass(in, tmp, true);
    pass(tmp, out, false);
  } else {
    // Median per channel over the (2 reach + 1)^2 window.
    detail::parallel_for(height, 0, [&](std::size_t y0, std::size_t y1) {
      std::vector<float> values;
      for (std::size_t y = y0; y < y1; ++y)
        for (std::size_t x = 0; x < width; ++x) {
          const std::size_t i = y * width + x;
          if (fb.triangle[i] < 0) continue;
          for (int c = 0; c < kChannels; ++c) {
            values.clear();
            for (long dy = -reach; dy <= reach; ++dy)
              for (long dx = -reach; dx <= reach; ++dx) {
                const long xx = long(x) + dx, yy = long(y) + dy;
                if (xx < 0 || yy < 0 || xx >= long(width) || yy >= long(height)) continue;
                const std::size_t j = std::size_t(yy) * width + std::size_t(xx);
                if (same_surface(i, j)) values.push_back(in[j][std::size_t(c)]);
              }
            auto mid = values.begin() + std::ptrdiff_t(values.size() / 2);
            std::nth_element(values.begin(), mid, values.end());
            out[i][std::size_t(c)] = *mid;
          }
        }
    });
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (fb.triangle[i] < 0) continue;
    const auto& v = out[i];
    double nx = v[0], ny = v[1], nz = v[2];
    const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
    if (len > 0) nx /= len, ny /= len, nz /= len;
    fb.normal[3 * i] = float(nx), fb.normal[3 * i + 1] = float(ny), fb.normal[3 * i + 2] = float(nz);
    // Keep a vanished direction vanished (it marks a degenerate projection).
    if (fb.dir1[2 * i] != 0 || fb.dir1[2 * i + 1] != 0) {
      const auto d = halved(v[3], v[4]);
      fb.dir1[2 * i] = d[0], fb.dir1[2 * i + 1] = d[1];
    }
    if (fb.dir2[2 * i] != 0 || fb.dir2[2 * i + 1] != 0) {
      const auto d = halved(v[5], v[6]);
      fb.dir2[2 * i] = d[0], fb.dir2[2 * i + 1] = d[1];
    }
    fb.grey[i] = std::clamp(v[7], 0.0f, 1.0f);
    const auto to_viewer = proj.to_viewer({fb.position[3 * i], fb.position[3 * i + 1], fb.position[3 * i + 2]});
    fb.n_dot_v[i] = float(nx * to_viewer[0] + ny * to_viewer[1] + nz * to_viewer[2]);
  }
}

}  // namespace surfvol
