// Benchmarks and measured comparisons for the feature lines (docs/features.md).
//
//   bench_features accuracy DATA_DIR     precision/recall tables on the CAD meshes
//   bench_features speed MESH [runs]     phase timings on MESH refined to ~1M vertices
//   bench_features scaling MESH [runs]   time per vertex of MESH refined 0, 1, 2, ... times
//
// Build (no CMake target; the core and its dependencies are enough):
//   g++ -std=c++20 -O3 -DNDEBUG -I native/include -I tests/cpp bench/bench_features.cpp \
//       build/feat/native/libsurfvol_core.a -lOpenMeshCore -ltbb -o build/feat/bench_features
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "surfvol/curvature.h"
#include "surfvol/errors.h"
#include "surfvol/features.h"
#include "surfvol/mesh.h"
#include "test_features_eval.h"

using namespace surfvol;
using Clock = std::chrono::steady_clock;

namespace {

const char* kCad[] = {"fandisk", "blade", "turbine", "anchor", "rotor", "mech-holes-shark"};

struct Cad {
  std::string name;
  Mesh mesh;
  VertexRings rings;
  std::vector<uint8_t> reference;
  std::vector<std::pair<int32_t, int32_t>> reference_edges;
};

std::vector<Cad> load_cad(const std::string& dir) {
  std::vector<Cad> out;
  for (const char* name : kCad) {
    Cad c;
    c.name = name;
    c.mesh = read_mesh(dir + "/" + name + ".off");
    c.rings = vertex_rings(c.mesh.view());
    c.reference = test::dihedral_reference(c.mesh.view(), 30.0);
    c.reference_edges = test::dihedral_reference_edges(c.mesh.view(), 30.0);
    out.push_back(std::move(c));
  }
  return out;
}

// One row: P/R per mesh and the minimum over all of them.
double row(const std::vector<Cad>& cads, const std::string& label, const FeatureOptions& o) {
  std::printf("| %-34s |", label.c_str());
  double worst = 1;
  for (const Cad& c : cads) {
    const FeatureResult r = feature_lines_from_curvature(c.mesh.view(), o);
    const auto pr = test::within_one_ring(c.rings, r.lines, c.reference);
    std::printf(" %.3f / %.3f |", pr.precision, pr.recall);
    worst = std::min({worst, pr.precision, pr.recall});
  }
  std::printf(" %.3f |\n", worst);
  std::fflush(stdout);
  return worst;
}

void header(const std::vector<Cad>& cads, const char* first) {
  std::printf("| %-34s |", first);
  for (const Cad& c : cads) std::printf(" %s P / R |", c.name.c_str());
  std::printf(" min |\n|---|");
  for (std::size_t i = 0; i <= cads.size(); ++i) std::printf("---|");
  std::printf("\n");
}

int accuracy(const std::string& dir) {
  const std::vector<Cad> cads = load_cad(dir);
  std::printf("## The parameter set (crease_options())\n\n");
  std::printf("| mesh | V | reference vertices | levels | refined V | detected | precision | recall | reference edges | "
              "detected edges | edge precision | edge recall | seconds |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Cad& c : cads) {
    const auto t0 = Clock::now();
    const FeatureResult r = feature_lines_from_curvature(c.mesh.view());
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    const auto pr = test::within_one_ring(c.rings, r.lines, c.reference);
    const auto pe = test::edges_exact(r.graph.edges, c.reference_edges);
    std::printf("| %s | %zu | %zu | %d | %zu | %zu | %.3f | %.3f | %zu | %zu | %.3f | %.3f | %.2f |\n", c.name.c_str(),
                c.mesh.view().num_vertices(), pr.reference, r.refinement_levels,
                r.refinement_levels ? r.refined.mesh.mesh.view().num_vertices() : c.mesh.view().num_vertices(),
                pr.detected, pr.precision, pr.recall, pe.reference, pe.detected, pe.precision, pe.recall, s);
  }
  std::fflush(stdout);

  std::printf("\n## Strength scale x refinement (absolute threshold: the best of 0.05 * 1.5^k, k = 0..15)\n\n");
  header(cads, "scale, levels, best threshold");
  const std::pair<StrengthScale, const char*> scales[] = {{StrengthScale::None, "max abs k"},
                                                          {StrengthScale::MeanEdgeLength, "max abs k * mean edge"},
                                                          {StrengthScale::SqrtArea, "max abs k * sqrt(area)"},
                                                          {StrengthScale::PrincipalWidth, "max abs k * principal width"}};
  for (int levels : {0, 3})
    for (const auto& [scale, name] : scales) {
      double best = -1, best_threshold = 0;
      for (int k = 0; k < 16; ++k) {
        FeatureOptions o = crease_options();
        o.strength_scale = scale;
        o.refine_levels = levels;
        o.threshold_mode = ThresholdMode::Absolute;
        o.threshold = 0.05 * std::pow(1.5, k);
        double worst = 1;
        for (const Cad& c : cads) {
          const auto pr = test::within_one_ring(c.rings, feature_lines_from_curvature(c.mesh.view(), o).lines, c.reference);
          worst = std::min({worst, pr.precision, pr.recall});
          if (worst <= best) break;  // cannot beat the best any more
        }
        if (worst > best) best = worst, best_threshold = o.threshold;
      }
      FeatureOptions o = crease_options();
      o.strength_scale = scale;
      o.refine_levels = levels;
      o.threshold_mode = ThresholdMode::Absolute;
      o.threshold = best_threshold;
      char label[96];
      std::snprintf(label, sizeof label, "%s, %d, %.3g", name, levels, best_threshold);
      row(cads, label, o);
    }
  for (int levels : {0, 3})
    for (double pct : {80.0, 90.0, 95.0}) {
      FeatureOptions o;
      o.strength_scale = StrengthScale::None;
      o.refine_levels = levels;
      o.threshold_mode = ThresholdMode::Percentile;
      o.threshold = pct;
      row(cads, "max abs k, percentile " + std::to_string(int(pct)) + ", levels " + std::to_string(levels), o);
    }

  std::printf("\n## Threshold angle (principal width, 3 levels)\n\n");
  header(cads, "angle");
  for (double angle : {20.0, 22.5, 25.0, 27.5, 30.0, 32.5, 35.0, 40.0, 45.0}) {
    FeatureOptions o = crease_options();
    o.threshold = angle;
    row(cads, std::to_string(angle).substr(0, 4), o);
  }

  std::printf("\n## Morphology and pruning (principal width, 30 degrees)\n\n");
  header(cads, "levels, closing, opening, m");
  for (int levels : {2, 3})
    for (auto [cl, op, m] : {std::tuple{0, 0, 4}, {1, 0, 4}, {2, 0, 4}, {1, 1, 4}, {1, 0, 0}, {1, 0, 2}, {1, 0, 8}, {1, 0, 16}}) {
      FeatureOptions o = crease_options();
      o.refine_levels = levels;
      o.closing_iterations = cl;
      o.opening_iterations = op;
      o.prune_length = m;
      row(cads, std::to_string(levels) + ", " + std::to_string(cl) + ", " + std::to_string(op) + ", " + std::to_string(m), o);
    }

  std::printf("\n## Options (principal width, 30 degrees)\n\n");
  header(cads, "option");
  for (int levels : {0, 3}) {
    FeatureOptions o = crease_options();
    o.refine_levels = levels;
    const std::string l = ", levels " + std::to_string(levels);
    row(cads, "default" + l, o);
    o.ridge_valley = true;
    row(cads, "ridge/valley" + l, o);
    o.ridge_valley = false;
    o.boundary_complex = true;
    row(cads, "boundary complex" + l, o);
    o.boundary_complex = false;
    for (auto kind : {Neighbourhood::Euclidean, Neighbourhood::Geodesic})
      for (double radius : {1.0, 2.0, 3.0}) {
        o.neighbourhood = kind;
        o.neighbourhood_radius = radius;
        row(cads, std::string(kind == Neighbourhood::Euclidean ? "Euclidean" : "geodesic") + " closing r=" +
                      std::to_string(int(radius)) + l, o);
      }
  }
  return 0;
}


double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Timings of `runs` calls of f: the median, and the minimum (the machine is
// shared; the minimum is the run least disturbed by other processes).
struct Timing {
  double median = 0, min = 0;
};
Timing median_time(int runs, const std::function<void()>& f) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = Clock::now();
    f();
    t.push_back(seconds(t0));
  }
  std::sort(t.begin(), t.end());
  return {t[t.size() / 2], t.front()};
}
Timing operator+(Timing a, Timing b) { return {a.median + b.median, a.min + b.min}; }
Timing operator-(Timing a, Timing b) { return {a.median - b.median, a.min - b.min}; }

void print(const char* pipeline, const std::string& phase, Timing t) {
  std::printf("| %s | %s | %.3f | %.3f |\n", pipeline, phase.c_str(), t.median, t.min);
}

std::size_t count(const FeatureSet& f) { return std::size_t(std::count(f.begin(), f.end(), 1)); }

// The phases of the pipeline one by one, as feature_lines runs them.
void phases(MeshView mesh, std::span<const double> values, const FeatureOptions& o, int runs, const char* label) {
  VertexRings rings;
  FeatureSet region, skeleton, pre, lines;
  FeatureGraph graph;
  int steps = 0;
  const Timing t_rings = median_time(runs, [&] { rings = vertex_rings(mesh); });
  const Timing t_region = median_time(runs, [&] {
    // threshold + closing + opening, as in the pipeline
    std::vector<double> sorted(values.begin(), values.end());
    double thr = o.threshold;
    if (o.threshold_mode == ThresholdMode::Percentile) {
      const auto k = std::size_t(std::llround(o.threshold / 100.0 * double(sorted.size() - 1)));
      std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(k), sorted.end());
      thr = sorted[k];
    } else if (o.threshold_mode == ThresholdMode::Angle) {
      thr = std::sin(o.threshold * 3.14159265358979323846 / 360.0);
    }
    region = FeatureSet(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) region[i] = values[i] >= thr;
    region = opening(rings, closing(rings, region, o.closing_iterations), o.opening_iterations);
  });
  const Timing t_skel = median_time(runs, [&] { skeleton = skeletonize(rings, region, o.boundary_complex, &steps); });
  const Timing t_pre = median_time(runs, [&] { pre = preprune(rings, skeleton, o.boundary_complex); });
  const Timing t_prune = median_time(runs, [&] { lines = prune(rings, pre, o.prune_length, o.boundary_complex); });
  const Timing t_graph = median_time(runs, [&] { graph = feature_graph(mesh, rings, lines); });
  print(label, "rings", t_rings);
  print(label, "threshold + closing/opening (" + std::to_string(count(region)) + " region vertices)", t_region);
  print(label, "skeletonize (" + std::to_string(steps) + " steps)", t_skel);
  print(label, "preprune", t_pre);
  print(label, "prune (m = " + std::to_string(o.prune_length) + "; " + std::to_string(count(lines)) + " line vertices)",
        t_prune);
  print(label, "feature graph + patches (" + std::to_string(graph.nodes.size()) + " nodes, " +
                   std::to_string(graph.arcs.size()) + " arcs, " + std::to_string(graph.num_patches) + " patches)",
        t_graph);
  print(label, "sum of the phases", t_rings + t_region + t_skel + t_pre + t_prune + t_graph);
}

int speed(const std::string& path, int runs) {
  const Mesh input = read_mesh(path);
  // Refine to about a million vertices.
  int levels = 0;
  while (midpoint_refinement_vertices(input.view(), levels + 1) <= 1'100'000) ++levels;
  const RefinedMesh refined = midpoint_refinement(input.view(), levels);
  const MeshView mesh = refined.mesh.view();
  std::printf("mesh: %s refined %d times: %zu vertices, %zu triangles; %d runs each\n\n", path.c_str(), levels,
              mesh.num_vertices(), mesh.num_triangles(), runs);
  CurvatureResult c;
  const Timing t_curv = median_time(runs, [&] { c = vertex_curvature(mesh, {}); });
  std::vector<double> maxk(c.k1.size());
  for (std::size_t i = 0; i < maxk.size(); ++i) maxk[i] = std::max(std::abs(c.k1[i]), std::abs(c.k2[i]));
  std::vector<double> strength;
  const VertexRings rings = vertex_rings(mesh);
  const Timing t_strength =
      median_time(runs, [&] { strength = feature_strength(mesh, rings, c, StrengthScale::PrincipalWidth); });
  std::printf("| pipeline | phase | median s | min s |\n|---|---|---:|---:|\n");
  print("both", "vertex_curvature", t_curv);
  print("curvature", "feature_strength (principal width)", t_strength);
  const FeatureOptions defaults;
  phases(mesh, maxk, defaults, runs, "values");
  FeatureOptions crease = crease_options();
  phases(mesh, strength, crease, runs, "curvature");

  FeatureResult r;
  const Timing t_values = median_time(runs, [&] { r = feature_lines(mesh, maxk, defaults); });
  print("values", "**feature_lines** (max abs k, default options)", t_values);
  print("values", "**vertex_curvature + feature_lines**", t_curv + t_values);
  const Timing t_crease = median_time(runs, [&] { r = feature_lines_from_curvature(mesh, crease); });
  if (r.refinement_levels != 0) throw Error("expected no refinement within the budget");
  print("curvature", "**feature_lines_from_curvature** (crease_options(): not refined, over budget; includes the curvature)", t_crease);
  print("curvature", "of which not vertex_curvature", t_crease - t_curv);
  const Timing t_refine = median_time(runs, [&] { midpoint_refinement(input.view(), levels); });
  print("-", "midpoint_refinement of the input to this mesh", t_refine);
  return 0;
}

// Time per vertex over refinement levels: constant for a linear algorithm.
int scaling(const std::string& path, int runs) {
  const Mesh input = read_mesh(path);
  std::printf("| levels | vertices | vertex_curvature s | feature_lines s | feature_lines ns/vertex | skeleton steps |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|\n");
  for (int levels = 0; midpoint_refinement_vertices(input.view(), levels) <= 4'500'000; ++levels) {
    const RefinedMesh refined = midpoint_refinement(input.view(), levels);
    const MeshView mesh = refined.mesh.view();
    CurvatureResult c;
    const Timing t_curv = median_time(runs, [&] { c = vertex_curvature(mesh, {}); });
    std::vector<double> maxk(c.k1.size());
    for (std::size_t i = 0; i < maxk.size(); ++i) maxk[i] = std::max(std::abs(c.k1[i]), std::abs(c.k2[i]));
    FeatureResult r;
    const Timing t = median_time(runs, [&] { r = feature_lines(mesh, maxk); });
    std::printf("| %d | %zu | %.3f | %.3f | %.0f | %d |\n", levels, mesh.num_vertices(), t_curv.median, t.median,
                1e9 * t.median / double(mesh.num_vertices()), r.skeleton_steps);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "accuracy" && argc > 2) return accuracy(argv[2]);
    if (mode == "speed" && argc > 2) return speed(argv[2], argc > 3 ? std::atoi(argv[3]) : 5);
    if (mode == "scaling" && argc > 2) return scaling(argv[2], argc > 3 ? std::atoi(argv[3]) : 3);
    std::fprintf(stderr, "usage: bench_features accuracy DATA_DIR | speed MESH [runs] | scaling MESH [runs]\n");
    return 2;
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
