// Line art, approach 1 (curvature_lines.h, lineart_camera.h, vector_drawing.h).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <set>
#include <string>

#include "surfaces.h"
#include "surfvol/curvature.h"
#include "surfvol/curvature_lines.h"
#include "surfvol/errors.h"
#include "surfvol/fishbone_hatching.h"
#include "surfvol/frame_buffer.h"
#include "surfvol/vector_drawing.h"

using namespace surfvol;

namespace {

CurvatureResult curvature_of(const test::Sampled& s) { return vertex_curvature(s.mesh.view(), s.normals); }

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  void add(double x) { lo = std::min(lo, x), hi = std::max(hi, x); }
  double width() const { return hi - lo; }
};

// Smallest angular range of a set of angles (handles the wrap at ±pi).
double angle_spread(const std::vector<double>& a) {
  Range plain, shifted;
  for (double x : a) {
    plain.add(x);
    shifted.add(x < 0 ? x + 2 * M_PI : x);
  }
  return std::min(plain.width(), shifted.width());
}

double point(const CurvatureLines& l, std::size_t i, int k) { return l.lines.points[3 * i + std::size_t(k)]; }

double total_length(const Drawing& d, StrokeLayer layer) {
  double s = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (d.layers[k] != layer) continue;
    for (uint32_t i = d.offsets[k] + 1; i < d.offsets[k + 1]; ++i)
      s += std::hypot(d.points[2 * i] - d.points[2 * i - 2], d.points[2 * i + 1] - d.points[2 * i - 1]);
  }
  return s;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// test::sphere with its two polar caps closed by fans (else one sees through them).
test::Sampled closed_sphere(int nu, int nv) {
  test::Sampled s = test::sphere(1, nu, nv);
  auto& m = s.mesh;
  const auto n = int32_t(m.positions.size() / 3);
  m.positions.insert(m.positions.end(), {0, 0, -1, 0, 0, 1});
  s.normals.insert(s.normals.end(), {0, 0, -1, 0, 0, 1});
  const int32_t top_row = nv * nu;
  for (int32_t i = 0; i < nu; ++i) {
    const int32_t j = (i + 1) % nu;
    m.triangles.insert(m.triangles.end(), {n, j, i, n + 1, top_row + i, top_row + j});
  }
  return s;
}

}  // namespace

TEST(CurvatureLines, OnACylinderMaxLinesAreCirclesAndMinLinesAreRulings) {
  const double r = 1, h = 3;
  const test::Sampled cyl = test::cylinder(r, h, 96, 48);
  CurvatureLineOptions o;
  o.separation = 0.15;
  o.max_length = 3;
  const CurvatureLines lines = curvature_lines(cyl.mesh.view(), curvature_of(cyl), o);
  std::size_t max_lines = 0, min_lines = 0;
  double worst_height = 0, worst_angle = 0, worst_radius = 0;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    Range z;
    std::vector<double> angles;
    for (uint32_t i = lines.lines.offsets[k]; i < lines.lines.offsets[k + 1]; ++i) {
      z.add(point(lines, i, 2));
      angles.push_back(std::atan2(point(lines, i, 1), point(lines, i, 0)));
      // On the mesh: between the inscribed polygon and the circle.
      worst_radius = std::max(worst_radius, std::abs(std::hypot(point(lines, i, 0), point(lines, i, 1)) - r));
    }
    if (lines.family[k] == LineFamily::Max) {
      ++max_lines;
      worst_height = std::max(worst_height, z.width());  // a circle: constant height
    } else {
      ++min_lines;
      worst_angle = std::max(worst_angle, angle_spread(angles));  // a ruling: constant angle
    }
  }
  EXPECT_GT(max_lines, 10u);
  EXPECT_GT(min_lines, 10u);
  EXPECT_LT(worst_height, 0.01 * h);
  EXPECT_LT(worst_angle, 1.0 * M_PI / 180);
  EXPECT_LT(worst_radius, 1 - std::cos(M_PI / 96) + 1e-9);
}

TEST(CurvatureLines, OnATorusLinesStayOnMeridiansAndParallelsAndFollowTheField) {
  const double R = 1, r = 0.4;
  const test::Sampled torus = test::torus(R, r, 120, 48, 7);  // random diagonals
  const CurvatureLines lines = curvature_lines(torus.mesh.view(), curvature_of(torus));
  ASSERT_GT(lines.size(), 50u);
  double worst_spread = 0, angle_sum = 0, worst_surface = 0;
  std::size_t segments = 0;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    std::vector<double> u, v;
    for (uint32_t i = lines.lines.offsets[k]; i < lines.lines.offsets[k + 1]; ++i) {
      const double x = point(lines, i, 0), y = point(lines, i, 1), z = point(lines, i, 2);
      const double rho = std::hypot(x, y);
      u.push_back(std::atan2(y, x));
      v.push_back(std::atan2(z, rho - R));
      worst_surface = std::max(worst_surface, std::abs(std::hypot(rho - R, z) - r));
      if (i == lines.lines.offsets[k]) continue;
      // Exact principal direction at the segment's midpoint: meridian (k1 = 1/r) or parallel.
      const double mx = 0.5 * (x + point(lines, i - 1, 0)), my = 0.5 * (y + point(lines, i - 1, 1)),
                   mz = 0.5 * (z + point(lines, i - 1, 2));
      const double mu = std::atan2(my, mx), mv = std::atan2(mz, std::hypot(mx, my) - R);
      const double along_u[3] = {-std::sin(mu), std::cos(mu), 0};
      const double along_v[3] = {-std::sin(mv) * std::cos(mu), -std::sin(mv) * std::sin(mu), std::cos(mv)};
      const double* exact = lines.family[k] == LineFamily::Max ? along_v : along_u;
      const double t[3] = {x - point(lines, i - 1, 0), y - point(lines, i - 1, 1), z - point(lines, i - 1, 2)};
      const double len = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
      const double c = std::abs(t[0] * exact[0] + t[1] * exact[1] + t[2] * exact[2]) / len;
      angle_sum += std::acos(std::min(1.0, c));
      ++segments;
    }
    worst_spread = std::max(worst_spread, angle_spread(lines.family[k] == LineFamily::Max ? u : v));
  }
  const double mean_angle = angle_sum / double(segments) * 180 / M_PI;
  EXPECT_LT(mean_angle, 5.0);  // the bound for following the field
  EXPECT_LT(worst_spread, 4.0 * M_PI / 180);
  EXPECT_LT(worst_surface, 0.01 * r);  // on the mesh, which is within 1% of the torus
}

TEST(CurvatureLines, RespectSeparationSeedAndMaxLength) {
  const test::Sampled torus = test::torus(1, 0.4, 80, 32);
  const CurvatureResult c = curvature_of(torus);
  CurvatureLineOptions o;
  o.separation = 0.1;
  o.max_length = 1.0;
  const CurvatureLines a = curvature_lines(torus.mesh.view(), c, o), b = curvature_lines(torus.mesh.view(), c, o);
  EXPECT_EQ(a.lines.points, b.lines.points);  // fixed seed: reproducible
  o.seed = 2;
  EXPECT_NE(curvature_lines(torus.mesh.view(), c, o).lines.points, a.lines.points);
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double length = a.arc[a.lines.offsets[k + 1] - 1] - a.arc[a.lines.offsets[k]];
    EXPECT_LE(length, o.max_length + 1e-9);
    EXPECT_GE(length, a.min_length - 1e-9);
    EXPECT_EQ(a.arc[a.seed_points[k]], 0.0);
  }
  o.max_family = false;
  const CurvatureLines only_min = curvature_lines(torus.mesh.view(), c, o);
  EXPECT_TRUE(std::all_of(only_min.family.begin(), only_min.family.end(), [](LineFamily f) { return f == LineFamily::Min; }));
}

TEST(CurvatureLines, StopInUmbilicRegions) {
  // A sphere is umbilic everywhere: no lines.
  const test::Sampled sphere = test::sphere(1, 48, 24);
  EXPECT_EQ(curvature_lines(sphere.mesh.view(), curvature_of(sphere)).size(), 0u);
}

TEST(CurvatureLines, RejectBadInput) {
  const test::Sampled torus = test::torus(1, 0.4, 24, 12);
  CurvatureResult c = curvature_of(torus);
  CurvatureLineOptions o;
  o.separation = -1;
  EXPECT_THROW(curvature_lines(torus.mesh.view(), c, o), InvalidInput);
  c.dir1.pop_back();
  EXPECT_THROW(curvature_lines(torus.mesh.view(), c), InvalidInput);
  int calls = 0;
  CurvatureLineOptions cancel;
  cancel.progress = [&](double) { return ++calls < 2; };
  EXPECT_THROW(curvature_lines(torus.mesh.view(), curvature_of(torus), cancel), Cancelled);
}

TEST(DepthBuffer, HidesTheBackHalfOfASphere) {
  const test::Sampled sphere = closed_sphere(96, 48);
  for (bool ortho : {false, true}) {
    const DrawingCamera cam = frame_bounding_box(sphere.mesh.view(), 800, 600, 35, ortho, {0.3, -1, 0.2});
    const Projection proj(cam);
    const DepthBuffer depth = render_depth(sphere.mesh.view(), proj);
    std::size_t checked = 0, wrong = 0;
    for (std::size_t v = 0; v < sphere.mesh.positions.size() / 3; ++v) {
      const std::array<double, 3> p{sphere.mesh.positions[3 * v], sphere.mesh.positions[3 * v + 1],
                                    sphere.mesh.positions[3 * v + 2]};
      const auto to_eye = proj.to_viewer(p);
      const double facing = p[0] * to_eye[0] + p[1] * to_eye[1] + p[2] * to_eye[2];  // n = p on the unit sphere
      // Within a few pixels of the silhouette the 3x3 test (lineart_camera.h) may see
      // the background; hatching also requires front-facing normals there.
      if (std::abs(facing) < 0.2) continue;
      const auto s = proj.project(p);
      ++checked;
      wrong += depth.visible(s[0], s[1], s[2], 0.005) != (facing > 0);
    }
    EXPECT_GT(checked, 3000u);
    EXPECT_EQ(wrong, 0u) << (ortho ? "orthographic" : "perspective");
  }
  DrawingCamera bad;
  bad.eye = bad.target;
  EXPECT_THROW(Projection{bad}, InvalidInput);
}

TEST(Hatching, DarkerLightDrawsLongerStrokesAndAllPointsAreInTheImage) {
  const test::Sampled torus = test::torus(1, 0.4, 120, 48, 3);
  const CurvatureLines lines = curvature_lines(torus.mesh.view(), curvature_of(torus));
  HatchOptions o;
  o.camera = frame_bounding_box(torus.mesh.view(), 640, 480);
  o.silhouette_band = 0;  // tone only
  o.stroke_width = 1;     // fixed, to check the width range
  double previous = INFINITY;
  for (double ambient : {0.0, 0.3, 0.6, 0.9}) {
    o.ambient = ambient;
    const Drawing d = hatch_curvature_lines(torus.mesh.view(), lines, o);
    const double length = total_length(d, StrokeLayer::Hatch) + total_length(d, StrokeLayer::CrossHatch);
    EXPECT_LT(length, previous) << "ambient " << ambient;
    previous = length;
    for (std::size_t i = 0; i < d.num_points(); ++i) {
      ASSERT_GE(d.points[2 * i], 0);
      ASSERT_LT(d.points[2 * i], 640);
      ASSERT_GE(d.points[2 * i + 1], 0);
      ASSERT_LT(d.points[2 * i + 1], 480);
      ASSERT_GE(d.widths[i], o.min_width * o.stroke_width - 1e-12);
      ASSERT_LE(d.widths[i], o.stroke_width * 1.5);
    }
    EXPECT_GT(d.count(StrokeLayer::Silhouette), 0u);
  }
  // A light from behind the viewer's back side: a dark view, more cross hatches than a head light.
  o.ambient = 0;
  const Drawing head = hatch_curvature_lines(torus.mesh.view(), lines, o);
  o.light = {-o.camera.eye[0], -o.camera.eye[1], -o.camera.eye[2]};
  const Drawing back = hatch_curvature_lines(torus.mesh.view(), lines, o);
  EXPECT_GT(total_length(back, StrokeLayer::CrossHatch), 2 * total_length(head, StrokeLayer::CrossHatch));
  o.cross_hatching = false;
  EXPECT_EQ(hatch_curvature_lines(torus.mesh.view(), lines, o).count(StrokeLayer::CrossHatch), 0u);
}

TEST(Hatching, CalibratedWidthIsTheScreenSpacingOfTheLines) {
  // stroke_width 0: the width at darkness 1 is the lines' spacing on screen, so
  // halving the separation halves the widths, and they stay within the cap.
  const test::Sampled torus = test::torus(1, 0.4, 160, 64, 3);
  const CurvatureResult curvature = curvature_of(torus);
  HatchOptions o;
  o.camera = frame_bounding_box(torus.mesh.view(), 640, 480);
  o.silhouette_band = 0;
  o.min_width = 1;  // width independent of the tone
  std::vector<double> median_width;
  for (double separation : {0.08, 0.04}) {
    CurvatureLineOptions lo;
    lo.separation = separation;
    const Drawing d = hatch_curvature_lines(torus.mesh.view(), curvature_lines(torus.mesh.view(), curvature, lo), o);
    std::vector<double> w;
    for (std::size_t s = 0; s < d.size(); ++s)
      if (d.layers[s] == StrokeLayer::Hatch) w.insert(w.end(), d.widths.begin() + d.offsets[s], d.widths.begin() + d.offsets[s + 1]);
    ASSERT_GT(w.size(), 100u);
    for (double x : w) {
      ASSERT_GT(x, 0);
      ASSERT_LE(x, kMaxCalibratedWidth);
    }
    std::nth_element(w.begin(), w.begin() + std::ptrdiff_t(w.size() / 2), w.end());
    median_width.push_back(w[w.size() / 2]);
  }
  EXPECT_NEAR(median_width[1] / median_width[0], 0.5, 0.1);
  o.stroke_width = -1;
  EXPECT_THROW(hatch_curvature_lines(torus.mesh.view(), CurvatureLines{}, o), InvalidInput);
}

TEST(Hatching, SilhouettePriorityDrawsLinesNearTheContourInFull) {
  const test::Sampled torus = test::torus(1, 0.4, 120, 48, 3);
  const CurvatureLines lines = curvature_lines(torus.mesh.view(), curvature_of(torus));
  HatchOptions o;
  o.camera = frame_bounding_box(torus.mesh.view(), 640, 480);
  o.ambient = 1;  // no tone at all: only priority strokes remain
  o.silhouette_band = 0;
  EXPECT_EQ(hatch_curvature_lines(torus.mesh.view(), lines, o).count(StrokeLayer::Hatch), 0u);
  o.silhouette_band = 0.3;
  EXPECT_GT(hatch_curvature_lines(torus.mesh.view(), lines, o).count(StrokeLayer::Hatch), 10u);
}

TEST(Hatching, FeatureEdgesAreDrawnWhereVisible) {
  const test::Sampled torus = test::torus(1, 0.4, 120, 48, 3);
  const CurvatureLines lines = curvature_lines(torus.mesh.view(), curvature_of(torus));
  HatchOptions o;
  o.camera = frame_bounding_box(torus.mesh.view(), 640, 480);
  for (int32_t i = 0; i < 120; ++i) o.feature_edges.push_back({i, (i + 1) % 120});  // the outer equator
  const Drawing d = hatch_curvature_lines(torus.mesh.view(), lines, o);
  ASSERT_GE(d.count(StrokeLayer::Feature), 1u);
  std::size_t points = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (d.layers[k] != StrokeLayer::Feature) continue;
    for (uint32_t i = d.offsets[k]; i < d.offsets[k + 1]; ++i, ++points) {
      EXPECT_NEAR(std::hypot(d.points3d[3 * i], d.points3d[3 * i + 1]), 1.4, 1e-3);
      // Only the near side of the equator is visible: its normal (radial) faces the eye.
      EXPECT_GT(d.points3d[3 * i] * o.camera.eye[0] + d.points3d[3 * i + 1] * o.camera.eye[1], 0.0);
    }
  }
  EXPECT_GT(points, 50u);
  o.feature_edges.push_back({0, int32_t(torus.mesh.positions.size())});
  EXPECT_THROW(hatch_curvature_lines(torus.mesh.view(), lines, o), InvalidInput);
}

TEST(VectorDrawing, SvgAndPdfHaveOnePathPerStrokeAndCorrectXrefOffsets) {
  const test::Sampled torus = test::torus(1, 0.4, 60, 24);
  const CurvatureLines lines = curvature_lines(torus.mesh.view(), curvature_of(torus));
  HatchOptions o;
  o.camera = frame_bounding_box(torus.mesh.view(), 320, 240);
  const Drawing d = hatch_curvature_lines(torus.mesh.view(), lines, o);
  ASSERT_GT(d.size(), 5u);
  const std::string svg = svg_string(d);
  EXPECT_EQ(count_of(svg, "<path "), d.size());
  EXPECT_EQ(count_of(svg, "<g id="), 4u);
  const std::string pdf = pdf_string(d);
  EXPECT_EQ(pdf.rfind("%PDF-1.4", 0), 0u);
  EXPECT_EQ(count_of(pdf, "\nS\n"), d.size());
  // Every xref entry points at "N 0 obj".
  const std::size_t startxref = pdf.rfind("startxref\n");
  const std::size_t xref = std::stoul(pdf.substr(startxref + 10));
  ASSERT_EQ(pdf.compare(xref, 5, "xref\n"), 0);
  for (int obj = 1; obj <= 4; ++obj) {
    const std::size_t entry = xref + 5 + 4 + 20 * std::size_t(obj);  // "0 5\n", 20-byte entries
    const std::size_t offset = std::stoul(pdf.substr(entry, 10));
    EXPECT_EQ(pdf.compare(offset, std::to_string(obj).size() + 6, std::to_string(obj) + " 0 obj"), 0) << obj;
  }
  VectorDrawingOptions bad;
  bad.hatch_color = "red";
  EXPECT_THROW(svg_string(d, bad), InvalidInput);
  EXPECT_THROW(write_svg("/nonexistent/dir/x.svg", d), Error);
}

namespace {

DrawingCamera ortho_camera(std::array<double, 3> eye, std::array<double, 3> up) {
  DrawingCamera c;
  c.eye = eye;
  c.target = {0, 0, 0};
  c.up = up;
  c.orthographic = true;
  c.ortho_height = 3;  // 100 pixels per unit at 300x300
  c.width = c.height = 300;
  return c;
}

}  // namespace

TEST(FrameBuffer, SphereCoverageNormalsAndShading) {
  const test::Sampled sphere = closed_sphere(96, 48);
  FrameBufferOptions o;
  o.camera = ortho_camera({0, -5, 0}, {0, 0, 1});
  o.filter = BufferFilter::None;  // the rasterized values themselves (filtered grey is not exactly filtered n·v)
  const FrameBuffer fb = render_frame_buffer(sphere.mesh.view(), curvature_of(sphere), o);
  std::size_t covered = 0;
  for (std::size_t i = 0; i < fb.size(); ++i) {
    if (fb.triangle[i] < 0) {
      EXPECT_EQ(fb.grey[i], 1.0f);
      EXPECT_EQ(fb.n_dot_v[i], -1.0f);
      continue;
    }
    ++covered;
    // Orthographic head light: grey = n·v, and n·v = sqrt(1 - rho^2) on the unit sphere.
    const double x = (double(i % 300) + 0.5 - 150) / 100, z = (150 - double(i / 300) - 0.5) / 100;
    const double exact = std::sqrt(std::max(0.0, 1 - x * x - z * z));
    if (x * x + z * z > 0.81) continue;  // near the outline the polygon and the sphere differ most
    EXPECT_NEAR(fb.n_dot_v[i], exact, 0.02) << i;
    EXPECT_NEAR(fb.grey[i], std::max(0.0f, fb.n_dot_v[i]), 1e-5);
    EXPECT_NEAR(fb.depth[i], 5 - exact, 0.01) << i;
  }
  // The inscribed polygon covers a little less than the disc of radius 100 pixels.
  EXPECT_NEAR(double(covered) / (M_PI * 100 * 100), 1.0, 0.02);
  CurvatureResult wrong = curvature_of(sphere);
  wrong.normals.pop_back();
  EXPECT_THROW(render_frame_buffer(sphere.mesh.view(), wrong, o), InvalidInput);
}

TEST(FrameBuffer, TorusPrincipalDirectionsProjectRadiallyAndTangentially) {
  const test::Sampled torus = test::torus(1, 0.4, 120, 48, 5);
  FrameBufferOptions o;
  o.camera = ortho_camera({0, 0, 5}, {0, 1, 0});  // from the top: image x = world x, image y = -world y
  const FrameBuffer fb = render_frame_buffer(torus.mesh.view(), curvature_of(torus), o);
  double radial = 0, tangential = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < fb.size(); ++i) {
    if (fb.triangle[i] < 0) continue;
    const double dx = double(i % 300) + 0.5 - 150, dy = double(i / 300) + 0.5 - 150, len = std::hypot(dx, dy);
    // Max curvature: along the meridians (radial in this view); min: along the parallels.
    radial += std::abs(fb.dir1[2 * i] * dx + fb.dir1[2 * i + 1] * dy) / len;
    tangential += std::abs(-fb.dir2[2 * i] * dy + fb.dir2[2 * i + 1] * dx) / len;
    ++count;
  }
  ASSERT_GT(count, 20000u);
  EXPECT_GT(radial / double(count), 0.99);
  EXPECT_GT(tangential / double(count), 0.99);
}

TEST(SilhouetteContours, SphereOutlineIsOneClosedCircleAndTorusTwo) {
  const test::Sampled sphere = closed_sphere(96, 48);
  FrameBufferOptions o;
  o.camera = ortho_camera({0, -5, 0}, {0, 0, 1});
  const ImagePolylines outline = silhouette_contours(render_frame_buffer(sphere.mesh.view(), curvature_of(sphere), o));
  ASSERT_EQ(outline.size(), 1u);
  const std::size_t last = outline.num_points() - 1;
  EXPECT_EQ(outline.points[0], outline.points[2 * last]);  // closed
  EXPECT_EQ(outline.points[1], outline.points[2 * last + 1]);
  for (std::size_t k = 0; k < outline.num_points(); ++k)
    EXPECT_NEAR(std::hypot(outline.points[2 * k] - 150, outline.points[2 * k + 1] - 150), 100, 1.5);

  const test::Sampled torus = test::torus(1, 0.4, 120, 48);
  o.camera = ortho_camera({0, 0, 5}, {0, 1, 0});
  const ImagePolylines rings = silhouette_contours(render_frame_buffer(torus.mesh.view(), curvature_of(torus), o));
  ASSERT_EQ(rings.size(), 2u);
  std::vector<double> radii;
  for (std::size_t r = 0; r < 2; ++r) {
    Range range;
    for (uint32_t k = rings.offsets[r]; k < rings.offsets[r + 1]; ++k)
      range.add(std::hypot(rings.points[2 * k] - 150, rings.points[2 * k + 1] - 150));
    EXPECT_LT(range.width(), 3.0);
    radii.push_back(0.5 * (range.lo + range.hi));
  }
  std::sort(radii.begin(), radii.end());
  EXPECT_NEAR(radii[0], 60, 1.5);   // R - r
  EXPECT_NEAR(radii[1], 140, 1.5);  // R + r
  EXPECT_THROW(silhouette_contours(FrameBuffer{}), InvalidInput);
}

// Line art, approach 2 (fishbone_hatching.h).
namespace {

struct Fishbone {
  FrameBuffer fb;
  DrawingCamera camera;
  FishboneResult res;
};

// The cylinder x^2 + y^2 = 1, 0 <= z <= 3 seen from -y (orthographic, 75 pixels per unit): image x = world x,
// image y = 150 - 75 (z - 1.5); the axis is vertical in the image, the circles horizontal.
Fishbone cylinder_from_the_side(const FishboneOptions& o, double ambient = 0) {
  const test::Sampled cyl = test::cylinder(1, 3, 128, 48);
  Fishbone f;
  f.camera = ortho_camera({0, -5, 1.5}, {0, 0, 1});
  f.camera.target = {0, 0, 1.5};
  f.camera.ortho_height = 4;
  FrameBufferOptions fo;
  fo.camera = f.camera;
  fo.ambient = ambient;
  f.fb = render_frame_buffer(cyl.mesh.view(), curvature_of(cyl), fo);
  f.res = fishbone_hatching(f.fb, f.camera, o);
  return f;
}

// Sum over the strokes of a layer of edge length times black width.
double ink(const Drawing& d, StrokeLayer layer) {
  double s = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (d.layers[k] != layer) continue;
    for (uint32_t i = d.offsets[k] + 1; i < d.offsets[k + 1]; ++i)
      s += 0.5 * (d.widths[i] + d.widths[i - 1]) *
           std::hypot(d.points[2 * i] - d.points[2 * i - 2], d.points[2 * i + 1] - d.points[2 * i - 1]);
  }
  return s;
}

}  // namespace

TEST(Fishbone, OnACylinderRibsAreCirclesAndTheBackboneIsTheAxis) {
  FishboneOptions o;
  const Fishbone f = cylinder_from_the_side(o);
  ASSERT_EQ(f.res.num_regions, 1);
  const Drawing& d = f.res.drawing;
  // Backbone: vertical, through the middle, long.
  const auto& b = f.res.backbones;
  ASSERT_EQ(b.size(), 1u);
  double worst_backbone = 0;
  for (std::size_t i = 1; i < b.num_points(); ++i)
    worst_backbone = std::max(worst_backbone, std::atan2(std::abs(b.points[2 * i] - b.points[2 * i - 2]),
                                                         std::abs(b.points[2 * i + 1] - b.points[2 * i - 1])));
  EXPECT_LT(worst_backbone, 2 * M_PI / 180);
  EXPECT_NEAR(f.res.starts[0][0], 150, 2);
  EXPECT_GT(b.num_points() * o.h, 0.9 * 225);  // most of the cylinder's 225 pixels height
  // Ribs: horizontal, constant edge length h, spaced w apart along the backbone.
  std::vector<double> heights;
  double worst_rib = 0, worst_edge = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (d.layers[k] != StrokeLayer::Hatch) continue;
    EXPECT_EQ(d.bands[k], o.w);
    heights.push_back(d.points[2 * d.offsets[k] + 1]);
    for (uint32_t i = d.offsets[k] + 1; i < d.offsets[k + 1]; ++i) {
      const double dx = d.points[2 * i] - d.points[2 * i - 2], dy = d.points[2 * i + 1] - d.points[2 * i - 1];
      worst_rib = std::max(worst_rib, std::atan2(std::abs(dy), std::abs(dx)));
      worst_edge = std::max(worst_edge, std::abs(std::hypot(dx, dy) - o.h));
    }
  }
  EXPECT_LT(worst_rib, 2 * M_PI / 180);
  EXPECT_LT(worst_edge, 1e-9);
  ASSERT_GT(heights.size(), 50u);
  std::sort(heights.begin(), heights.end());
  for (std::size_t i = 1; i < heights.size(); ++i) EXPECT_NEAR(heights[i] - heights[i - 1], o.w, 0.1);
  // 3D points lie on the cylinder.
  for (std::size_t i = 0; i < d.num_points(); ++i)
    EXPECT_NEAR(std::hypot(d.points3d[3 * i], d.points3d[3 * i + 1]), 1, 0.01);
  EXPECT_GE(d.count(StrokeLayer::Silhouette), 1u);
}

TEST(Fishbone, WidthsAreClampedDarkerIsMoreInkAndCrossHatchesOnlyBelowCmin) {
  FishboneOptions o;
  o.c_min = 0.6;
  o.c_max = 0.9;
  double previous = INFINITY;
  for (double ambient : {0.0, 0.2, 0.4, 0.7}) {
    const Fishbone f = cylinder_from_the_side(o, ambient);
    const Drawing& d = f.res.drawing;
    const double total = ink(d, StrokeLayer::Hatch) + ink(d, StrokeLayer::CrossHatch);
    EXPECT_LT(total, previous) << ambient;
    previous = total;
    for (std::size_t k = 0; k < d.size(); ++k)
      for (uint32_t i = d.offsets[k]; i < d.offsets[k + 1]; ++i) {
        const double x = d.points[2 * i], y = d.points[2 * i + 1];
        const float c = f.fb.grey[std::size_t(y) * 300 + std::size_t(x)];
        if (d.layers[k] == StrokeLayer::Hatch) {
          EXPECT_GE(d.widths[i], (1 - o.c_max) * o.w - 1e-9);
          EXPECT_LE(d.widths[i], (1 - o.c_min) * o.w + 1e-9);
        } else if (d.layers[k] == StrokeLayer::CrossHatch) {
          EXPECT_EQ(d.bands[k], 0);
          EXPECT_LT(c, o.c_min + 0.02) << x << " " << y;  // bilinear grey vs the pixel's
          EXPECT_GT(d.widths[i], 0);
          EXPECT_LE(d.widths[i], o.c_min * o.w + 1e-9);
        }
      }
    // Head light on a cylinder: grey = n.v = sqrt(1 - x^2) below c_min only for |x| > 0.8, 15 pixels each side.
    if (ambient == 0) EXPECT_GE(d.count(StrokeLayer::CrossHatch), 4u);
    if (ambient >= 0.7) EXPECT_EQ(d.count(StrokeLayer::CrossHatch), 0u);  // grey >= ambient > c_min
  }
  o.cross_hatching = false;
  EXPECT_EQ(cylinder_from_the_side(o).res.drawing.count(StrokeLayer::CrossHatch), 0u);
}

TEST(Fishbone, BitReversedOrderIsAPermutationWithEvenlySpacedPrefixes) {
  EXPECT_EQ(bit_reversed_order(8), (std::vector<uint32_t>{0, 4, 2, 6, 1, 5, 3, 7}));
  for (uint32_t n : {1u, 2u, 5u, 64u, 100u, 1000u}) {
    std::vector<uint32_t> order = bit_reversed_order(n);
    std::vector<uint32_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<uint32_t> all(n);
    std::iota(all.begin(), all.end(), 0u);
    EXPECT_EQ(sorted, all) << n;
  }
  // The thesis' levels: the first half drawn are the lines 2i, then 4i + 1, then 8i + 3, ...
  const uint32_t n = 1024;
  const std::vector<uint32_t> order = bit_reversed_order(n);
  uint32_t start = 0;
  for (uint32_t k = 1; (1u << k) <= n; ++k) {
    const uint32_t count = n >> k;
    for (uint32_t j = start; j < start + count; ++j)
      EXPECT_EQ(order[j] % (1u << k), (1u << (k - 1)) - 1) << k << " " << j;
    start += count;
  }
  // Every prefix of 2^k lines is evenly spaced, n / 2^k apart.
  for (uint32_t m = 1; m <= n; m *= 2) {
    std::vector<uint32_t> prefix(order.begin(), order.begin() + m);
    std::sort(prefix.begin(), prefix.end());
    for (uint32_t i = 1; i < m; ++i) EXPECT_EQ(prefix[i] - prefix[i - 1], n / m);
  }
}

TEST(Fishbone, DrawsRibsInBitReversedOrderAndWritesBandsToSvg) {
  FishboneOptions o;
  o.cross_hatching = o.silhouettes = false;
  const Fishbone f = cylinder_from_the_side(o);
  const Drawing& d = f.res.drawing;
  std::vector<double> heights;
  for (std::size_t k = 0; k < d.size(); ++k) heights.push_back(d.points[2 * d.offsets[k] + 1]);
  ASSERT_EQ(heights.size(), f.res.rib_counts[0]);
  std::vector<double> sorted = heights;
  std::sort(sorted.begin(), sorted.end());
  const std::vector<uint32_t> order = bit_reversed_order(uint32_t(heights.size()));
  // Rib 0 is at one end of the backbone, whichever way it was traced.
  const bool downwards = heights[0] == sorted[0];
  for (std::size_t j = 0; j < heights.size(); ++j)
    EXPECT_EQ(heights[j], sorted[downwards ? order[j] : heights.size() - 1 - order[j]]) << j;
  // SVG: per stroke one white band path and one black path per edge.
  const std::string svg = svg_string(d);
  EXPECT_EQ(count_of(svg, "stroke=\"#ffffff\""), d.size());
  EXPECT_EQ(count_of(svg, "<path"), d.size() + (d.num_points() - d.size()));
  EXPECT_EQ(count_of(pdf_string(d), "1.000 1.000 1.000 RG"), d.size());
}

TEST(Fishbone, StartPointsAndRejectBadInput) {
  FishboneOptions o;
  o.start_points = {{120, 100}};
  const Fishbone f = cylinder_from_the_side(o);
  EXPECT_EQ(f.res.starts[0][0], 120);
  EXPECT_EQ(f.res.starts[0][1], 100);
  for (auto bad : {+[](FishboneOptions& b) { b.w = 0; }, +[](FishboneOptions& b) { b.h = -1; },
                   +[](FishboneOptions& b) { b.c_min = 0.9; }, +[](FishboneOptions& b) { b.c_max = 1.5; },
                   +[](FishboneOptions& b) { b.spacing = NAN; }, +[](FishboneOptions& b) { b.min_region_pixels = 0; },
                   +[](FishboneOptions& b) { b.direction_break_degrees = 0; }}) {
    FishboneOptions b;
    bad(b);
    EXPECT_THROW(fishbone_hatching(f.fb, f.camera, b), InvalidInput);
  }
  DrawingCamera other = f.camera;
  other.width = 200;
  EXPECT_THROW(fishbone_hatching(f.fb, other, o), InvalidInput);
  EXPECT_THROW(fishbone_hatching(FrameBuffer{}, f.camera, o), InvalidInput);
}

TEST(CreasePatches, CubeHasSixPatchesSphereOne) {
  Mesh cube;
  cube.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
  cube.triangles = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                    1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
  const std::vector<int32_t> p = crease_patches(cube.view(), 30);
  ASSERT_EQ(p.size(), 12u);
  EXPECT_EQ(std::set<int32_t>(p.begin(), p.end()).size(), 6u);
  for (std::size_t t = 0; t < 12; t += 2) EXPECT_EQ(p[t], p[t + 1]);  // the two triangles of a face
  // Above the cube's 90 degrees everything is one patch.
  const std::vector<int32_t> one = crease_patches(cube.view(), 91);
  EXPECT_EQ(std::set<int32_t>(one.begin(), one.end()).size(), 1u);
  const test::Sampled sphere = closed_sphere(64, 32);
  const std::vector<int32_t> q = crease_patches(sphere.mesh.view(), 30);
  EXPECT_EQ(std::set<int32_t>(q.begin(), q.end()).size(), 1u);
  EXPECT_THROW(crease_patches(cube.view(), 0), InvalidInput);
  EXPECT_THROW(crease_patches(cube.view(), NAN), InvalidInput);
}

// The fandisk (a CAD part with sharp edges) from the default view: without
// patches it is one region (its vertex directions are smooth across the
// creases), with crease patches it splits, and the region boundaries run
// along creases: where two 4-adjacent pixels carry different region labels,
// the face normals of their visible triangles turn by more than 30 degrees
// (the crease angle) or the depth jumps.
TEST(Fishbone, CreasePatchesSplitTheFandiskAlongItsSharpEdges) {
  const auto path = std::filesystem::path(SURFVOL_SHARED_DATA) / "meshes" / "fandisk.off";
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const Mesh mesh = read_mesh(path.string());
  const CurvatureResult c = vertex_curvature(mesh.view(), {});
  FrameBufferOptions fo;
  fo.camera = frame_bounding_box(mesh.view());
  const FrameBuffer fb = render_frame_buffer(mesh.view(), c, fo);
  FishboneOptions o;
  const FishboneResult plain = fishbone_hatching(fb, fo.camera, o);
  EXPECT_EQ(plain.num_regions, 1);
  o.face_patches = crease_patches(mesh.view(), 30);
  const FishboneResult split = fishbone_hatching(fb, fo.camera, o);
  EXPECT_GE(split.num_regions, 5);
  EXPECT_EQ(split.rib_counts.size(), std::size_t(split.num_regions));
  const auto face_normal = [&](int32_t t) {
    const auto at = [&](int k) {
      const auto v = std::size_t(mesh.triangles[3 * std::size_t(t) + std::size_t(k)]);
      return Eigen::Vector3d(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]);
    };
    return Eigen::Vector3d((at(1) - at(0)).cross(at(2) - at(0)).normalized());
  };
  std::size_t pairs = 0, at_creases = 0;
  const auto w = std::size_t(fb.width);
  for (std::size_t i = 0; i < fb.size(); ++i)
    for (const std::size_t j : {i % w + 1 < w ? i + 1 : SIZE_MAX, i + w}) {
      if (j >= fb.size() || split.labels[i] < 0 || split.labels[j] < 0 || split.labels[i] == split.labels[j]) continue;
      ++pairs;
      const bool crease = face_normal(fb.triangle[i]).dot(face_normal(fb.triangle[j])) < std::cos(M_PI / 6);
      const bool jump = std::abs(fb.depth[i] - fb.depth[j]) > o.depth_break * std::min(fb.depth[i], fb.depth[j]);
      at_creases += crease || jump;
    }
  ASSERT_GT(pairs, 100u);
  EXPECT_GT(double(at_creases) / double(pairs), 0.9) << at_creases << " of " << pairs;
  // More regions, more backbones: hatching now covers the flat faces separately.
  EXPECT_GT(split.drawing.count(StrokeLayer::Hatch), plain.drawing.count(StrokeLayer::Hatch));
  FishboneOptions bad = o;
  bad.face_patches.resize(10);
  EXPECT_THROW(fishbone_hatching(fb, fo.camera, bad), InvalidInput);
}

// Filtering of the frame buffer: per-pixel noise on the directions (random
// rotations and random signs) and on the grey of a torus seen from above is
// reduced by both filters, the sign flips alone change nothing (directions
// are filtered in the double-angle form), and the background stays.
TEST(FrameBufferFilter, RemovesPixelNoiseAndIgnoresDirectionSigns) {
  const test::Sampled t = test::torus(1, 0.4, 160, 64);
  FrameBufferOptions o;
  o.camera = ortho_camera({0, 0, 5}, {0, 1, 0});
  o.filter = BufferFilter::None;
  const FrameBuffer clean = render_frame_buffer(t.mesh.view(), curvature_of(t), o);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-0.5, 0.5), shade(-0.1, 0.1);
  FrameBuffer noisy = clean, flipped = clean;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    if (clean.triangle[i] < 0) continue;
    const double a = angle(rng), ca = std::cos(a), sa = std::sin(a), sign = rng() % 2 ? 1 : -1;
    const float x = clean.dir1[2 * i], y = clean.dir1[2 * i + 1];
    noisy.dir1[2 * i] = float(sign * (ca * x - sa * y)), noisy.dir1[2 * i + 1] = float(sign * (sa * x + ca * y));
    noisy.grey[i] = float(std::clamp(clean.grey[i] + shade(rng), 0.0, 1.0));
    flipped.dir1[2 * i] = float(sign * x), flipped.dir1[2 * i + 1] = float(sign * y);
  }
  // Mean angle (degrees) of dir1 against the clean one, and mean |grey difference|,
  // over pixels whose 5x5 neighbourhood is foreground.
  const auto errors = [&](const FrameBuffer& f) {
    double angle_sum = 0, grey_sum = 0;
    std::size_t count = 0;
    for (int y = 2; y < clean.height - 2; ++y)
      for (int x = 2; x < clean.width - 2; ++x) {
        bool inside = true;
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx) inside &= clean.triangle[std::size_t((y + dy) * clean.width + x + dx)] >= 0;
        if (!inside) continue;
        const auto i = std::size_t(y * clean.width + x);
        const double c = std::abs(f.dir1[2 * i] * clean.dir1[2 * i] + f.dir1[2 * i + 1] * clean.dir1[2 * i + 1]);
        angle_sum += std::acos(std::min(1.0, c)) * 180 / M_PI;
        grey_sum += std::abs(f.grey[i] - clean.grey[i]);
        ++count;
      }
    return std::array<double, 2>{angle_sum / double(count), grey_sum / double(count)};
  };
  const auto before = errors(noisy);
  EXPECT_GT(before[0], 12);  // uniform in ±0.5 rad: 14.3 degrees on average
  for (const BufferFilter filter : {BufferFilter::Gaussian, BufferFilter::Median}) {
    FrameBuffer f = noisy;
    filter_frame_buffer(f, o.camera, filter, 1);
    const auto after = errors(f);
    EXPECT_LT(after[0], 0.6 * before[0]) << int(filter);
    EXPECT_LT(after[1], 0.6 * before[1]) << int(filter);
    for (std::size_t i = 0; i < f.size(); ++i)
      if (clean.triangle[i] < 0) ASSERT_EQ(f.grey[i], 1.0f);
  }
  FrameBuffer g = flipped, reference = clean;
  filter_frame_buffer(g, o.camera, BufferFilter::Gaussian, 1);
  filter_frame_buffer(reference, o.camera, BufferFilter::Gaussian, 1);
  EXPECT_LT(errors(g)[0], 1e-2 + errors(reference)[0]);
  // The default (Gaussian) keeps the clean torus's directions radial: filtering is mild.
  EXPECT_LT(errors(reference)[0], 1.0);
  FrameBuffer same = clean;
  filter_frame_buffer(same, o.camera, BufferFilter::None, 1);
  EXPECT_EQ(same.dir1, clean.dir1);
  EXPECT_THROW(filter_frame_buffer(same, o.camera, BufferFilter::Gaussian, 0), InvalidInput);
}

// Coons-patch direction field on an ellipse (semi-axes 80 and 40 pixels,
// turned by 30 degrees): smooth, dir1 follows the boundary where it is the
// patch's lower or upper curve, dir2 straight across; on a rectangle dir1 is
// constant along its long side.
TEST(CoonsField, SmoothAndInterpolatesTheBoundaryDirections) {
  const int W = 240, H = 200;
  const double a = 80, b = 40, phi = M_PI / 6, cx = 120, cy = 100;
  std::vector<int32_t> labels(std::size_t(W * H), -1);
  const auto local = [&](double x, double y) {
    const double dx = x - cx, dy = y - cy;
    return std::array<double, 2>{dx * std::cos(phi) + dy * std::sin(phi), -dx * std::sin(phi) + dy * std::cos(phi)};
  };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const auto q = local(x + 0.5, y + 0.5);
      if (q[0] * q[0] / (a * a) + q[1] * q[1] / (b * b) <= 1) labels[std::size_t(y * W + x)] = 3;
    }
  std::vector<float> d1(2 * labels.size(), 0), d2(2 * labels.size(), 0);
  coons_direction_field(labels, W, H, 3, d1, d2);
  double worst_step = 0, worst_boundary = 0;
  std::size_t boundary = 0;
  for (int y = 1; y < H - 1; ++y)
    for (int x = 1; x < W - 1; ++x) {
      const auto i = std::size_t(y * W + x);
      if (labels[i] != 3) continue;
      EXPECT_NEAR(std::hypot(d1[2 * i], d1[2 * i + 1]), 1, 1e-5);
      const auto q = local(x + 0.5, y + 0.5);
      for (const std::size_t j : {i + 1, i + std::size_t(W)})
        if (labels[j] == 3 && std::abs(q[0]) < 0.7 * a)
          worst_step = std::max(worst_step, std::acos(std::min(1.0, double(std::abs(d1[2 * i] * d1[2 * j] + d1[2 * i + 1] * d1[2 * j + 1])))));
      // A boundary pixel (a 4-neighbour outside) away from the ends: dir1 against the ellipse's tangent there.
      const bool edge = labels[i - 1] != 3 || labels[i + 1] != 3 || labels[i - std::size_t(W)] != 3 || labels[i + std::size_t(W)] != 3;
      if (!edge || std::abs(q[0]) > 0.7 * a) continue;
      const double t = std::atan2(q[1] / b, q[0] / a);
      const double tx = -a * std::sin(t), ty = b * std::cos(t);  // tangent in the ellipse frame
      const double gx = tx * std::cos(phi) - ty * std::sin(phi), gy = tx * std::sin(phi) + ty * std::cos(phi);
      const double c = std::abs(d1[2 * i] * gx + d1[2 * i + 1] * gy) / std::hypot(gx, gy);
      worst_boundary = std::max(worst_boundary, std::acos(std::min(1.0, c)));
      ++boundary;
    }
  EXPECT_GT(boundary, 100u);
  EXPECT_LT(worst_step * 180 / M_PI, 3.0);
  EXPECT_LT(worst_boundary * 180 / M_PI, 8.0);
  // dir2: across the long axis everywhere (the PCA axis of the pixels is within 0.6 degrees of phi).
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == 3) ASSERT_NEAR(std::abs(d2[2 * i] * std::cos(phi) + d2[2 * i + 1] * std::sin(phi)), 0, 0.01);
  // Pixels of other regions are untouched.
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] != 3) ASSERT_EQ(d1[2 * i], 0.0f);
  // A rectangle 150 x 60: a constant field along its long side.
  std::vector<int32_t> rect(std::size_t(W * H), -1);
  for (int y = 70; y < 130; ++y)
    for (int x = 40; x < 190; ++x) rect[std::size_t(y * W + x)] = 0;
  coons_direction_field(rect, W, H, 0, d1, d2);
  for (std::size_t i = 0; i < rect.size(); ++i)
    if (rect[i] == 0) ASSERT_GT(std::abs(d1[2 * i]), std::cos(0.5 * M_PI / 180)) << i;
  EXPECT_THROW(coons_direction_field(rect, W, H, 7, d1, d2), InvalidInput);
  EXPECT_THROW(coons_direction_field(rect, W, H + 1, 0, d1, d2), InvalidInput);
}

// A sphere (umbilic everywhere): its arbitrary directions break it into
// fragments; with synthetic fields it is one region hatched along a Coons field.
TEST(Fishbone, SyntheticFieldsHatchASphere) {
  const test::Sampled sphere = closed_sphere(96, 48);
  FrameBufferOptions fo;
  fo.camera = ortho_camera({0, -5, 0}, {0, 0, 1});
  const FrameBuffer fb = render_frame_buffer(sphere.mesh.view(), curvature_of(sphere), fo);
  std::size_t front = 0;
  for (std::size_t i = 0; i < fb.size(); ++i) front += fb.triangle[i] >= 0;
  FishboneOptions o;
  const auto covered = [&](const FishboneResult& r) {
    std::size_t c = 0;
    for (int32_t l : r.labels) c += l >= 0;
    return double(c) / double(front);
  };
  o.synthetic_fields = true;
  const FishboneResult synthetic = fishbone_hatching(fb, fo.camera, o);
  ASSERT_EQ(synthetic.num_regions, 1);
  EXPECT_EQ(synthetic.synthetic[0], 1);
  EXPECT_GT(covered(synthetic), 0.9);
  EXPECT_GT(synthetic.rib_counts[0], 40u);  // the disc is 200 pixels across, ribs every w = 4
  // Ribs stay inside the disc and are smooth (no turn over 30 degrees between edges).
  const Drawing& d = synthetic.drawing;
  double worst_turn = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (d.layers[k] != StrokeLayer::Hatch) continue;
    for (uint32_t i = d.offsets[k] + 2; i < d.offsets[k + 1]; ++i) {
      const double ax = d.points[2 * i - 2] - d.points[2 * i - 4], ay = d.points[2 * i - 1] - d.points[2 * i - 3];
      const double bx = d.points[2 * i] - d.points[2 * i - 2], by = d.points[2 * i + 1] - d.points[2 * i - 1];
      worst_turn = std::max(worst_turn, std::acos(std::clamp((ax * bx + ay * by) / (std::hypot(ax, ay) * std::hypot(bx, by)), -1.0, 1.0)));
    }
  }
  EXPECT_LT(worst_turn * 180 / M_PI, 30.0);
  o.synthetic_fields = false;
  const FishboneResult natural = fishbone_hatching(fb, fo.camera, o);
  EXPECT_LT(covered(natural), covered(synthetic));
}

// Key ribs and blended ribs (thesis 3.5.2): the [E0, {alpha_i}] shape
// reproduces its polygon; blending interpolates orientation and angles.
TEST(RibBlending, ShapeRoundTripAndInterpolation) {
  // A polygon of edge length 2 on a circle of radius 20 (constant turning angle 0.1 rad).
  std::vector<std::array<double, 2>> arc{{0, 0}};
  double heading = 0.3;
  for (int i = 0; i < 30; ++i) {
    arc.push_back({arc.back()[0] + 2 * std::cos(heading), arc.back()[1] + 2 * std::sin(heading)});
    heading += 0.1;
  }
  const RibShape a = rib_shape(arc);
  ASSERT_EQ(a.alpha.size(), 29u);
  for (double x : a.alpha) EXPECT_NEAR(x, 0.1, 1e-12);
  const auto back = rib_polygon(arc[0], a);
  ASSERT_EQ(back.size(), arc.size());
  for (std::size_t i = 0; i < arc.size(); ++i) EXPECT_NEAR(std::hypot(back[i][0] - arc[i][0], back[i][1] - arc[i][1]), 0, 1e-9);
  // b: a straight rib of 10 edges along +y.
  RibShape b;
  b.e0 = {0, 2};
  b.alpha.assign(9, 0.0);
  const RibShape g0 = blend_ribs(a, b, 0), g1 = blend_ribs(a, b, 1), half = blend_ribs(a, b, 0.5);
  EXPECT_EQ(g0.alpha, a.alpha);
  EXPECT_NEAR(g1.e0[0], 0, 1e-12);
  EXPECT_NEAR(g1.e0[1], 2, 1e-12);
  EXPECT_EQ(g1.alpha.size(), 9u);
  ASSERT_EQ(half.alpha.size(), 19u);  // round(0.5 * 29 + 0.5 * 9)
  for (std::size_t i = 0; i < 9; ++i) EXPECT_NEAR(half.alpha[i], 0.05, 1e-12);
  for (std::size_t i = 9; i < 19; ++i) EXPECT_NEAR(half.alpha[i], 0.1, 1e-12);  // a's angles continue
  // G0: between the orientations 0.3 rad and pi/2, length h.
  const double angle = std::atan2(half.e0[1], half.e0[0]);
  EXPECT_NEAR(angle, 0.5 * (0.3 + M_PI / 2), 1e-9);
  EXPECT_NEAR(std::hypot(half.e0[0], half.e0[1]), 2, 1e-12);
  EXPECT_TRUE(blend_ribs(RibShape{}, RibShape{}, 0.3).alpha.empty());
  EXPECT_EQ(blend_ribs(a, RibShape{}, 0.3).alpha, a.alpha);
  EXPECT_EQ(blend_ribs(a, RibShape{}, 0.7).e0[0], 0);
  EXPECT_THROW(blend_ribs(a, b, 1.5), InvalidInput);
}

// On the cylinder, blending between key ribs every 8 samples gives the same
// straight horizontal ribs as tracing them all: equally many, edge length h,
// and each blended rib within 0.5 pixel of its own backbone sample's height.
TEST(Fishbone, KeyRibsAndBlendedRibsOnACylinder) {
  FishboneOptions o;
  o.cross_hatching = false;
  const Fishbone traced = cylinder_from_the_side(o);
  o.key_rib_every = 8;
  const Fishbone blended = cylinder_from_the_side(o);
  ASSERT_EQ(blended.res.num_regions, 1);
  const Drawing& d = blended.res.drawing;
  EXPECT_NEAR(double(d.count(StrokeLayer::Hatch)), double(traced.res.drawing.count(StrokeLayer::Hatch)), 1);
  double worst_dy = 0, worst_edge = 0, length = 0, traced_length = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (d.layers[k] != StrokeLayer::Hatch) continue;
    const double y0 = d.points[2 * d.offsets[k] + 1];
    for (uint32_t i = d.offsets[k] + 1; i < d.offsets[k + 1]; ++i) {
      worst_dy = std::max(worst_dy, std::abs(d.points[2 * i + 1] - y0));
      const double e = std::hypot(d.points[2 * i] - d.points[2 * i - 2], d.points[2 * i + 1] - d.points[2 * i - 1]);
      worst_edge = std::max(worst_edge, std::abs(e - o.h));
      length += e;
    }
  }
  traced_length = total_length(traced.res.drawing, StrokeLayer::Hatch);
  EXPECT_LT(worst_dy, 0.5);
  EXPECT_LT(worst_edge, 1e-6);
  EXPECT_NEAR(length / traced_length, 1, 0.05);
  // Picked key points: the two given ones bound the blended ribs; outside them no ribs.
  o.key_rib_every = 0;
  o.key_points = {{150, 80}, {150, 220}};
  const Fishbone picked = cylinder_from_the_side(o);
  for (std::size_t k = 0; k < picked.res.drawing.size(); ++k)
    if (picked.res.drawing.layers[k] == StrokeLayer::Hatch) {
      const double y = picked.res.drawing.points[2 * picked.res.drawing.offsets[k] + 1];
      EXPECT_GT(y, 78);
      EXPECT_LT(y, 222);
    }
  EXPECT_NEAR(double(picked.res.rib_counts[0]), 140.0 / o.w + 1, 3);
}

// Drawn segment boundaries: a horizontal stroke across the cylinder (and
// beyond its outline) splits it into two regions, one above and one below,
// and no rib crosses it.
TEST(Fishbone, DrawnBoundariesSplitRegions) {
  FishboneOptions o;
  o.cross_hatching = false;
  o.boundaries.points = {40, 150.3, 150, 149.7, 260, 150.2};
  o.boundaries.offsets = {0, 3};
  const Fishbone f = cylinder_from_the_side(o);
  ASSERT_EQ(f.res.num_regions, 2);
  for (int x = 80; x < 220; ++x)  // the stroke passes through row 149 or 150 at every x
    EXPECT_TRUE(f.res.labels[std::size_t(149 * 300 + x)] == -1 || f.res.labels[std::size_t(150 * 300 + x)] == -1) << x;
  const Drawing& d = f.res.drawing;
  std::size_t above = 0, below = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (d.layers[k] != StrokeLayer::Hatch) continue;
    bool up = false, down = false;
    for (uint32_t i = d.offsets[k]; i < d.offsets[k + 1]; ++i) (d.points[2 * i + 1] < 150 ? up : down) = true;
    EXPECT_NE(up, down) << k;
    above += up, below += down;
  }
  EXPECT_GT(above, 20u);
  EXPECT_GT(below, 20u);
  FishboneOptions bad = o;
  bad.boundaries.offsets = {0, 5};
  EXPECT_THROW(cylinder_from_the_side(bad), InvalidInput);
}
