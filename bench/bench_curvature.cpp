// Benchmark: surfvol::vertex_curvature (normal-based curvature tensor, thesis
// Sections 3.2/3.3, which reports 2.9 s for 1.5 million triangles on a 3 GHz
// Pentium 4) side by side with CGAL's Monge jet fitting (Cazals & Pouget 2005,
// CGAL/Monge_via_jet_fitting.h) on the same mesh, in the same run.
//
// The input mesh is read with surfvol::read_mesh and refined with OpenMesh's
// uniform sqrt(3) subdivision (Kobbelt 2000) until it has --min-triangles
// (default 1.5 million, the size of the thesis' data set). Each step triples
// the count, which lands closer to that than 1-to-4 splits do: the default
// camel.off goes from 19,536 to 1,582,416 triangles. The subdivider leaves
// neighbouring triangles far apart in memory, so the mesh is also renumbered
// in a spatially coherent order, as scanned and modelled meshes usually come;
// surfvol is timed on both orders, CGAL on the coherent one.
//
// Timed: surfvol::vertex_curvature with default options, i.e. including the
// estimation of the vertex normals, input validation and the vertex-to-corner
// table; for CGAL the neighbourhood table, gathering the rings and the fits.
// Not timed: reading, subdividing and reordering the mesh. CGAL runs on one thread (it has
// no parallel mode); the fair per-thread ratio is against surfvol threads=1.
//
// Usage: bench_curvature [mesh] [--runs N] [--min-triangles M] [--skip-cgal]
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/Sqrt3T.hh>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "surfvol/curvature.h"
#include "surfvol/mesh.h"

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double seconds_of(const std::function<void()>& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

struct Timing {
  double median = 0, min = 0;  // wall-clock seconds
};

// `runs` timed calls after one untimed warm-up call (which pays for TBB's
// thread start-up). The minimum is reported next to the median because this
// machine may be shared: it is the run least disturbed by other processes.
Timing time_runs(int runs, const std::function<void()>& f) {
  f();
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) t.push_back(seconds_of(f));
  return {median(t), *std::min_element(t.begin(), t.end())};
}

// Share of the machine's CPU time that other processes (or the hypervisor,
// as steal time) used since construction: busy time of all CPUs from
// /proc/stat minus our own from getrusage. This machine may be shared, and
// timings are only meaningful while this stays near 0.
class ForeignLoad {
 public:
  ForeignLoad() : busy_(machine_busy_seconds()), own_(own_cpu_seconds()), start_(std::chrono::steady_clock::now()) {}

  double fraction() const {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double foreign = (machine_busy_seconds() - busy_) - (own_cpu_seconds() - own_);
    return std::max(0.0, foreign) / (wall * double(std::thread::hardware_concurrency()));
  }

 private:
  static double machine_busy_seconds() {
    std::ifstream f("/proc/stat");
    std::string cpu;
    double user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
    f >> cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal;
    return (user + nice + system + irq + softirq + steal) / double(sysconf(_SC_CLK_TCK));
  }
  static double own_cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    auto sec = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
    return sec(u.ru_utime) + sec(u.ru_stime);
  }
  double busy_, own_;
  std::chrono::steady_clock::time_point start_;
};

// --- Mesh refinement ---------------------------------------------------------

// Double-precision points: OpenMesh's default float points would round the
// subdivided positions, i.e. add noise to the curvature we compare.
struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using HalfedgeMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

// Applies sqrt(3) steps until the mesh has at least `min_triangles` (each step
// triples a closed mesh; boundaries are refined too, slightly differently).
surfvol::Mesh refine(const surfvol::Mesh& in, std::size_t min_triangles, int& steps) {
  HalfedgeMesh om;
  std::vector<HalfedgeMesh::VertexHandle> vh;
  for (std::size_t v = 0; v < in.positions.size() / 3; ++v)
    vh.push_back(om.add_vertex({in.positions[3 * v], in.positions[3 * v + 1], in.positions[3 * v + 2]}));
  for (std::size_t t = 0; t < in.triangles.size() / 3; ++t)
    if (!om.add_face(vh[in.triangles[3 * t]], vh[in.triangles[3 * t + 1]], vh[in.triangles[3 * t + 2]]).is_valid())
      throw std::runtime_error("triangle " + std::to_string(t) + " is non-manifold; the subdivider needs a manifold mesh");
  steps = 0;
  for (std::size_t m = om.n_faces(); m < min_triangles; m *= 3) ++steps;
  OpenMesh::Subdivider::Uniform::Sqrt3T<HalfedgeMesh> sqrt3;
  if (steps > 0 && !sqrt3(om, std::size_t(steps))) throw std::runtime_error("sqrt(3) subdivision failed");

  surfvol::Mesh out;
  for (const auto v : om.vertices()) {
    const auto& p = om.point(v);
    out.positions.insert(out.positions.end(), {p[0], p[1], p[2]});
  }
  for (const auto f : om.faces())
    for (const auto v : om.fv_range(f)) out.triangles.push_back(v.idx());
  return out;
}

// Spreads the low 21 bits of x to every third bit (for Morton codes).
uint64_t spread_bits(uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

// The same mesh with vertices renumbered along a Morton (Z-order) curve and
// triangles sorted by their smallest vertex, corner order (orientation) kept.
// Sqrt(3) subdivision appends two of every triangle's three children, and
// every new vertex, at the end of the arrays, so after a few steps neighbours
// lie far apart in memory; scanned and modelled meshes are rarely like that.
surfvol::Mesh spatially_ordered(const surfvol::Mesh& in) {
  const std::size_t n = in.positions.size() / 3, m = in.triangles.size() / 3;
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = hi[k] = in.positions[k];
    for (std::size_t v = 0; v < n; ++v) {
      lo[k] = std::min(lo[k], in.positions[3 * v + k]);
      hi[k] = std::max(hi[k], in.positions[3 * v + k]);
    }
  }
  std::vector<std::pair<uint64_t, uint32_t>> key(n);
  for (std::size_t v = 0; v < n; ++v) {
    uint64_t code = 0;
    for (int k = 0; k < 3; ++k) {
      const double unit = hi[k] > lo[k] ? (in.positions[3 * v + k] - lo[k]) / (hi[k] - lo[k]) : 0.0;
      code |= spread_bits(uint64_t(unit * double(0x1fffff))) << k;
    }
    key[v] = {code, uint32_t(v)};
  }
  std::sort(key.begin(), key.end());
  std::vector<int32_t> new_index(n);
  surfvol::Mesh out;
  out.positions.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    new_index[key[i].second] = int32_t(i);
    for (int k = 0; k < 3; ++k) out.positions[3 * i + k] = in.positions[3 * key[i].second + k];
  }
  std::vector<std::pair<int32_t, uint32_t>> order(m);
  for (std::size_t t = 0; t < m; ++t)
    order[t] = {std::min({new_index[in.triangles[3 * t]], new_index[in.triangles[3 * t + 1]],
                          new_index[in.triangles[3 * t + 2]]}),
                uint32_t(t)};
  std::sort(order.begin(), order.end());
  for (const auto& [first, t] : order)
    for (int k = 0; k < 3; ++k) out.triangles.push_back(new_index[in.triangles[3 * t + k]]);
  return out;
}

// --- CGAL jet fitting --------------------------------------------------------

using Kernel = CGAL::Simple_cartesian<double>;
using JetFitting = CGAL::Monge_via_jet_fitting<Kernel>;

// Vertex-to-vertex adjacency (edges of the triangles) in compressed rows.
struct Adjacency {
  std::vector<uint32_t> offsets, neighbours;
};

Adjacency vertex_adjacency(const surfvol::Mesh& mesh) {
  const std::size_t n = mesh.positions.size() / 3;
  const auto& T = mesh.triangles;
  // Every corner sees its two triangle neighbours; interior edges are seen
  // twice, so rows are sorted and deduplicated afterwards.
  std::vector<uint32_t> count(n + 1, 0);
  for (int32_t v : T) count[std::size_t(v) + 1] += 2;
  for (std::size_t v = 0; v < n; ++v) count[v + 1] += count[v];
  std::vector<uint32_t> raw(count[n]), fill(count.begin(), count.end() - 1);
  for (std::size_t c = 0; c < T.size(); ++c) {
    const std::size_t t = c / 3, k = c % 3;
    raw[fill[std::size_t(T[c])]++] = uint32_t(T[3 * t + (k + 1) % 3]);
    raw[fill[std::size_t(T[c])]++] = uint32_t(T[3 * t + (k + 2) % 3]);
  }
  Adjacency a;
  a.offsets.reserve(n + 1);
  a.offsets.push_back(0);
  for (std::size_t v = 0; v < n; ++v) {
    const auto begin = raw.begin() + count[v], end = raw.begin() + count[v + 1];
    std::sort(begin, end);
    a.neighbours.insert(a.neighbours.end(), begin, std::unique(begin, end));
    a.offsets.push_back(uint32_t(a.neighbours.size()));
  }
  return a;
}

struct JetResult {
  std::vector<double> mean, gauss;  // NaN where the ring had too few points
  std::size_t skipped = 0;
  double seconds = 0;
};

// Jet fit of total degree `degree` to the `rings`-ring of every vertex, Monge
// form of degree 2 (curvature only). `normals` orient CGAL's Monge frame, whose
// normal otherwise follows the arbitrary orientation of its PCA basis. CGAL's coefficients are those of
// z = (k1 x^2 + k2 y^2) / 2 along its normal, so convex with outward normal is
// negative: we negate the mean curvature to match surfvol's convention.
JetResult jet_fitting(const surfvol::Mesh& mesh, const std::vector<double>& normals, int rings, int degree) {
  const std::size_t n = mesh.positions.size() / 3;
  const std::size_t min_points = std::size_t((degree + 1) * (degree + 2) / 2);
  JetResult r;
  r.mean.assign(n, kNaN);
  r.gauss.assign(n, kNaN);
  r.seconds = seconds_of([&] {
    const Adjacency adj = vertex_adjacency(mesh);
    std::vector<uint32_t> seen(n, UINT32_MAX);  // seen[w] == v: w is already in v's ring
    std::vector<uint32_t> ring;
    std::vector<Kernel::Point_3> points;
    JetFitting fit;
    for (std::size_t v = 0; v < n; ++v) {
      // Breadth-first, v first: CGAL evaluates the fit at the first point.
      ring.assign(1, uint32_t(v));
      seen[v] = uint32_t(v);
      std::size_t level_begin = 0;
      for (int k = 0; k < rings; ++k) {
        const std::size_t level_end = ring.size();
        for (std::size_t i = level_begin; i < level_end; ++i)
          for (uint32_t j = adj.offsets[ring[i]]; j < adj.offsets[ring[i] + 1]; ++j)
            if (const uint32_t w = adj.neighbours[j]; seen[w] != v) {
              seen[w] = uint32_t(v);
              ring.push_back(w);
            }
        level_begin = level_end;
      }
      if (ring.size() < min_points) {
        ++r.skipped;
        continue;
      }
      points.clear();
      for (uint32_t w : ring)
        points.emplace_back(mesh.positions[3 * w], mesh.positions[3 * w + 1], mesh.positions[3 * w + 2]);
      JetFitting::Monge_form form = fit(points.begin(), points.end(), std::size_t(degree), 2);
      form.comply_wrt_given_normal({normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]});
      const double k1 = form.principal_curvatures(0), k2 = form.principal_curvatures(1);
      r.mean[v] = -0.5 * (k1 + k2);
      r.gauss[v] = k1 * k2;
    }
  });
  return r;
}

// --- Agreement ---------------------------------------------------------------

struct Agreement {
  std::size_t count = 0;
  double rank_correlation = 0, median_abs_diff = 0, median_abs_value = 0, within_10_percent = 0;
};

// Ranks 0..n-1 of the values (ties are rare for doubles and broken by order).
std::vector<double> ranks(const std::vector<double>& x) {
  std::vector<std::size_t> order(x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> r(x.size());
  for (std::size_t i = 0; i < order.size(); ++i) r[order[i]] = double(i);
  return r;
}

// Over vertices where both are finite: Spearman's rank correlation, median
// |a - b| against the median |a| as its scale, and the fraction of vertices
// where |a - b| <= 10% of max(|a|, |b|). Rank statistics, because sharp
// creases give a few vertices curvatures 10^3 times the median, where the
// estimators differ most and a Pearson correlation would only measure those.
Agreement agreement(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> x, y, diff, mag;
  std::size_t close = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) {
      x.push_back(a[i]);
      y.push_back(b[i]);
      diff.push_back(std::abs(a[i] - b[i]));
      mag.push_back(std::abs(a[i]));
      close += diff.back() <= 0.1 * std::max(std::abs(a[i]), std::abs(b[i]));
    }
  Agreement g;
  g.count = x.size();
  if (g.count < 2) return g;
  // Ranks are a permutation of 0..n-1 for both, so mean and variance agree.
  const std::vector<double> rx = ranks(x), ry = ranks(y);
  const double mean = 0.5 * double(g.count - 1);
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < g.count; ++i) {
    sxy += (rx[i] - mean) * (ry[i] - mean);
    sxx += (rx[i] - mean) * (rx[i] - mean);
  }
  g.rank_correlation = sxy / sxx;
  g.median_abs_diff = median(diff);
  g.median_abs_value = median(mag);
  g.within_10_percent = double(close) / double(g.count);
  return g;
}

struct Args {
  std::string mesh = SURFVOL_SHARED_DATA "/meshes/camel.off";
  int runs = 7;
  std::size_t min_triangles = 1500000;
  bool cgal = true;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&] {
      if (i + 1 >= argc) throw std::runtime_error(s + " needs a value");
      return std::string(argv[++i]);
    };
    if (s == "--runs") {
      a.runs = std::stoi(value());
      if (a.runs < 1) throw std::runtime_error("--runs must be at least 1");
    } else if (s == "--min-triangles") {
      a.min_triangles = std::stoul(value());
    } else if (s == "--skip-cgal") {
      a.cgal = false;
    } else if (!s.empty() && s[0] == '-') {
      throw std::runtime_error("unknown option " + s +
                               "\nusage: bench_curvature [mesh] [--runs N] [--min-triangles M] [--skip-cgal]");
    } else {
      a.mesh = s;
    }
  }
  return a;
}

struct SurfvolTimes {
  Timing all_threads, one_thread;  // vertex_curvature with default options
};

// Times vertex_curvature with default options, and prints its phases as far
// as the public API separates them: the difference between the total and the
// normals-given call is what estimating the normals costs inside it.
SurfvolTimes time_surfvol(surfvol::MeshView view, int runs, const std::vector<double>& normals) {
  const ForeignLoad foreign;
  auto curvature = [&](int threads, std::span<const double> given) {
    surfvol::CurvatureOptions o;
    o.threads = threads;
    surfvol::vertex_curvature(view, given, o);
  };
  SurfvolTimes t;
  t.all_threads = time_runs(runs, [&] { curvature(0, {}); });
  t.one_thread = time_runs(runs, [&] { curvature(1, {}); });
  std::printf("  %-36s %20s %20s\n", "median (min) s", "threads=0", "threads=1");
  auto print = [](const char* name, Timing all, Timing one) {
    std::printf("  %-36s %11.4f (%.4f) %11.4f (%.4f)\n", name, all.median, all.min, one.median, one.min);
  };
  print("vertex_curvature, default (total)", t.all_threads, t.one_thread);
  auto phase = [&](const char* name, const std::function<void(int)>& f) {
    const Timing all = time_runs(runs, [&] { f(0); });
    print(name, all, time_runs(runs, [&] { f(1); }));
  };
  phase("  validate_mesh (serial)", [&](int) { surfvol::validate_mesh(view); });
  phase("  vertex_normals(Area)", [&](int th) { surfvol::vertex_normals(view, surfvol::NormalWeighting::Area, th); });
  phase("  vertex_curvature, normals given", [&](int th) { curvature(th, normals); });
  std::printf("  other processes used %.1f%% of the CPUs meanwhile\n\n", 100 * foreign.fraction());
  return t;
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse(argc, argv);
  const surfvol::Mesh input = surfvol::read_mesh(args.mesh);
  surfvol::validate_mesh(input.view());  // an empty mesh would never reach --min-triangles
  int steps = 0;
  const surfvol::Mesh subdivided = refine(input, args.min_triangles, steps);
  const surfvol::Mesh mesh = spatially_ordered(subdivided);
  const surfvol::MeshView view = mesh.view();
  std::printf("build:  %s\n", BENCH_BUILD);
  std::printf("input:  %s: %zu vertices, %zu triangles\n", args.mesh.c_str(), input.positions.size() / 3,
              input.triangles.size() / 3);
  std::printf("bench:  %d sqrt(3) steps -> %zu vertices, %zu triangles\n", steps, view.num_vertices(),
              view.num_triangles());
  std::printf("timing: surfvol median of %d runs (after 1 warm-up); CGAL 1 run each\n", args.runs);
  std::printf("\n");

  const surfvol::CurvatureResult ours = surfvol::vertex_curvature(view, {});
  std::printf("surfvol: %zu invalid vertices, %zu degenerate corners\n\n", ours.invalid_vertices,
              ours.degenerate_corners);
  std::printf("surfvol, spatially ordered mesh (Morton order):\n");
  const SurfvolTimes coherent = time_surfvol(view, args.runs, ours.normals);
  // Same vertices, order as the subdivider left it; normals permuted along.
  std::printf("surfvol, same mesh in the order the subdivider left it:\n");
  const SurfvolTimes scattered =
      time_surfvol(subdivided.view(), args.runs, surfvol::vertex_normals(subdivided.view(), surfvol::NormalWeighting::Area));

  struct Row {
    std::string method, neighbourhood, threads;
    Timing seconds;
    std::string note;
  };
  const std::string all_threads = "0 (= " + std::to_string(std::thread::hardware_concurrency()) + ")";
  std::vector<Row> rows = {
      {"surfvol normal-based", "incident triangles", all_threads, coherent.all_threads, ""},
      {"surfvol normal-based", "incident triangles", "1", coherent.one_thread, ""},
      {"surfvol normal-based", "incident triangles", all_threads, scattered.all_threads, "subdivider's order"},
      {"surfvol normal-based", "incident triangles", "1", scattered.one_thread, "subdivider's order"},
  };
  double fastest_cgal = std::numeric_limits<double>::infinity();
  if (args.cgal) {
    const ForeignLoad foreign;
    struct Config {
      int rings, degree;
    };
    for (const Config c : {Config{1, 2}, Config{2, 2}, Config{2, 3}}) {
      const JetResult j = jet_fitting(mesh, ours.normals, c.rings, c.degree);
      const Agreement h = agreement(ours.mean, j.mean), k = agreement(ours.gauss, j.gauss);
      const std::string name = "CGAL jet d=" + std::to_string(c.degree) + ", Monge d=2";
      rows.push_back({name, std::to_string(c.rings) + "-ring", "1", {j.seconds, j.seconds},
                      std::to_string(j.skipped) + " vertices skipped (< " +
                          std::to_string((c.degree + 1) * (c.degree + 2) / 2) + " points)"});
      fastest_cgal = std::min(fastest_cgal, j.seconds);
      std::printf("agreement surfvol vs %s, %d-ring, over %zu vertices:\n", name.c_str(), c.rings, h.count);
      std::printf("  mean curvature H:  rank correlation %.4f, median |dH| %.4g (median |H| %.4g), within 10%%: %.1f%%\n",
                  h.rank_correlation, h.median_abs_diff, h.median_abs_value, 100 * h.within_10_percent);
      std::printf("  Gauss curvature K: rank correlation %.4f, median |dK| %.4g (median |K| %.4g), within 10%%: %.1f%%\n",
                  k.rank_correlation, k.median_abs_diff, k.median_abs_value, 100 * k.within_10_percent);
    }
    std::printf("other processes used %.1f%% of the CPUs during the CGAL runs\n\n", 100 * foreign.fraction());
  }

  // Ratios of medians; the reference is surfvol on the spatially ordered mesh.
  const double ref_one = coherent.one_thread.median, ref_all = coherent.all_threads.median;
  std::printf("| %-26s | %-18s | %-7s | %8s | %8s | %12s | %12s | %s\n", "method", "neighbourhood", "threads",
              "median s", "min s", "/ surfvol(1)", "/ surfvol(0)", "note");
  for (const Row& r : rows)
    std::printf("| %-26s | %-18s | %-7s | %8.3f | %8.3f | %12.2f | %12.2f | %s\n", r.method.c_str(),
                r.neighbourhood.c_str(), r.threads.c_str(), r.seconds.median, r.seconds.min, r.seconds.median / ref_one,
                r.seconds.median / ref_all, r.note.c_str());
  std::printf("\n");
  // The target is stated for the thesis' size, 1.5 million triangles.
  std::printf("surfvol threads=0: median %.3f s, %.1f M triangles/s; target < 0.2 s for >= 1.5 M triangles: %s\n",
              ref_all, double(view.num_triangles()) / ref_all * 1e-6,
              view.num_triangles() < 1500000 ? "not applicable (mesh too small)" : ref_all < 0.2 ? "met" : "NOT met");
  if (args.cgal)
    std::printf("target surfvol >= 10x faster than CGAL, same thread count: %s (fastest CGAL / surfvol(1) = %.1f)\n",
                fastest_cgal >= 10 * ref_one ? "met" : "NOT met", fastest_cgal / ref_one);
  return EXIT_SUCCESS;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_curvature: %s\n", e.what());
  return EXIT_FAILURE;
}
