// The evaluation of thesis Section 3.3: every estimator on every test
// surface, triangulation and noise level, over several trials, against the
// exact curvature. The thesis compares CF, QF, QT, NP and NE; the table adds
// NE with angle-weighted normals, Rusinkiewicz 2004 and CGAL's jets, and the
// "better vertex normals" of the thesis' future work (NJ2, NJ3, CF-J3) and
// a robustness rule for folded triangles (NE-f).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <tuple>

#include "common/random.h"
#include "common/vertex_rings.h"
#include "surfvol/curvature_estimators.h"
#include "surfvol/curvature_evaluation.h"
#include "surfvol/errors.h"

namespace surfvol {
namespace {

// What every estimator run gets besides the mesh.
struct RunSettings {
  int threads = 0;
  double min_reciprocal_condition = FitOptions{}.min_reciprocal_condition;  // CF, QF, QT
};

using Run = std::function<CurvatureResult(const TestMesh&, const RunSettings&)>;

struct Registered {
  EstimatorInfo info;
  Run run;
};

// Under strong noise some triangles fold: their normal is far from the
// vertex normal, ñ·m̃ (the denominator of (3.13) and (3.14)) nearly vanishes
// and their tensors are noise times a huge factor. The variants leave out
// corners whose triangle normal is more than 60 degrees off (min_alignment
// = cos 60 degrees); the thesis' NP and NE keep everything but exact zeros.
const double kThesisAlignment = CurvatureOptions{}.min_alignment;
constexpr double kFoldedTriangle = 0.5;

CurvatureResult normal_based(const TestMesh& m, int threads, std::span<const double> normals,
                             NormalWeighting weighting, double min_alignment = kThesisAlignment) {
  CurvatureOptions o;
  o.threads = threads;
  o.normal_weighting = weighting;
  o.min_alignment = min_alignment;
  return vertex_curvature(m.mesh.view(), normals, o);
}

FitOptions fit_options(const RunSettings& r) {
  FitOptions o;
  o.threads = r.threads;
  o.min_reciprocal_condition = r.min_reciprocal_condition;
  return o;
}

CurvatureResult jet(const TestMesh& m, int threads, int degree, int rings) {
  JetFitOptions o;
  o.threads = threads;
  o.degree = degree;
  o.rings = rings;
  return jet_fit_curvature(m.mesh.view(), {}, o);
}

// Better vertex normals (the thesis' future work): the normal-based
// estimator, unchanged, on the normals of a jet fitted to the 2-ring. A jet
// of degree d has an O(h^d) normal error where area-weighted normals have
// O(h) on irregular meshes, and its least-squares fit averages noise.
CurvatureResult normal_based_on_jet_normals(const TestMesh& m, int threads, int degree) {
  return normal_based(m, threads, jet(m, threads, degree, 2).normals, NormalWeighting::Area, kFoldedTriangle);
}

const std::vector<Registered>& registry() {
  static const std::vector<Registered> estimators = {
      {{"NP", "normal-based (thesis 3.2), exact normals"},
       [](const TestMesh& m, const RunSettings& r) { return normal_based(m, r.threads, m.exact.normals, NormalWeighting::Area); }},
      {{"NE", "normal-based, area-weighted normals (the thesis' NE)"},
       [](const TestMesh& m, const RunSettings& r) { return normal_based(m, r.threads, {}, NormalWeighting::Area); }},
      {{"NE-angle", "normal-based, angle-weighted normals"},
       [](const TestMesh& m, const RunSettings& r) { return normal_based(m, r.threads, {}, NormalWeighting::Angle); }},
      {{"CF", "cubic fit with normals (Goldfeather & Interrante 2004)"},
       [](const TestMesh& m, const RunSettings& r) { return cubic_fit_curvature(m.mesh.view(), {}, fit_options(r)); }},
      {{"QF", "quadratic height fit (Goldfeather & Interrante 2004)"},
       [](const TestMesh& m, const RunSettings& r) { return quadratic_fit_curvature(m.mesh.view(), {}, fit_options(r)); }},
      {{"QT", "quadratic Taylor fit, exponential map (Welch & Witkin 1994)"},
       [](const TestMesh& m, const RunSettings& r) {
         return quadratic_taylor_curvature(m.mesh.view(), {}, fit_options(r));
       }},
      {{"RU", "per-triangle normal differences (Rusinkiewicz 2004)"},
       [](const TestMesh& m, const RunSettings& r) {
         EstimatorOptions o;
         o.threads = r.threads;
         return rusinkiewicz_curvature(m.mesh.view(), {}, o);
       }},
      {{"JET2-1", "CGAL jet, degree 2, 1-ring"}, [](const TestMesh& m, const RunSettings& r) { return jet(m, r.threads, 2, 1); }},
      {{"JET2-2", "CGAL jet, degree 2, 2-ring"}, [](const TestMesh& m, const RunSettings& r) { return jet(m, r.threads, 2, 2); }},
      {{"JET3-1", "CGAL jet, degree 3, 1-ring (grown to 10 points)"},
       [](const TestMesh& m, const RunSettings& r) { return jet(m, r.threads, 3, 1); }},
      {{"JET3-2", "CGAL jet, degree 3, 2-ring"}, [](const TestMesh& m, const RunSettings& r) { return jet(m, r.threads, 3, 2); }},
      {{"NE-f", "NE with folded corners (triangle normal > 60 degrees off) left out (beyond the thesis)"},
       [](const TestMesh& m, const RunSettings& r) { return normal_based(m, r.threads, {}, NormalWeighting::Area, kFoldedTriangle); }},
      {{"NJ2", "normal-based on normals of the degree-2 jet (2-ring); folded corners left out (beyond the thesis)"},
       [](const TestMesh& m, const RunSettings& r) { return normal_based_on_jet_normals(m, r.threads, 2); }},
      {{"NJ3", "normal-based on normals of the degree-3 jet (2-ring); folded corners left out (beyond the thesis)"},
       [](const TestMesh& m, const RunSettings& r) { return normal_based_on_jet_normals(m, r.threads, 3); }},
      {{"CF-J3", "cubic fit with normals of the degree-3 jet (2-ring) (beyond the thesis)"},
       [](const TestMesh& m, const RunSettings& r) {
         return cubic_fit_curvature(m.mesh.view(), jet(m, r.threads, 3, 2).normals, fit_options(r));
       }},
  };
  return estimators;
}

const Registered& find(const std::string& name) {
  for (const auto& r : registry())
    if (r.info.name == name) return r;
  std::string names;
  for (const auto& r : registry()) names += (names.empty() ? "" : ", ") + r.info.name;
  throw InvalidInput("unknown estimator '" + name + "' (known: " + names + ")");
}

std::vector<std::size_t> valence_histogram(MeshView mesh) {
  const detail::VertexNeighbours adjacency(mesh);
  std::vector<std::size_t> histogram;
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    const std::size_t k = adjacency.degree(v);
    if (histogram.size() <= k) histogram.resize(k + 1, 0);
    ++histogram[k];
  }
  return histogram;
}

CurvatureErrors mean_of(const std::vector<CurvatureErrors>& trials) {
  CurvatureErrors m;
  for (const auto& t : trials) {
    m.dist_K += t.dist_K / double(trials.size());
    m.dist_H += t.dist_H / double(trials.size());
    m.dist_P += t.dist_P / double(trials.size());
    m.vertices += t.vertices;
    m.invalid += t.invalid;
  }
  return m;
}

}  // namespace

const std::vector<EstimatorInfo>& evaluation_estimators() {
  static const std::vector<EstimatorInfo> infos = [] {
    std::vector<EstimatorInfo> out;
    for (const auto& r : registry()) out.push_back(r.info);
    return out;
  }();
  return infos;
}

CurvatureResult run_evaluation_estimator(const std::string& name, const TestMesh& mesh, int threads) {
  RunSettings settings;
  settings.threads = threads;
  return find(name).run(mesh, settings);
}

EvaluationTable evaluate_curvature_estimators(const EvaluationOptions& options) {
  if (options.trials < 1) throw InvalidInput("trials must be >= 1, got " + std::to_string(options.trials));
  if (options.threads < 0) throw InvalidInput("threads must be >= 0 (0: all cores)");
  if (!(options.min_reciprocal_condition > 0 && options.min_reciprocal_condition < 1))
    throw InvalidInput("min_reciprocal_condition must be in (0, 1), got " +
                       std::to_string(options.min_reciprocal_condition));
  const RunSettings settings{options.threads, options.min_reciprocal_condition};
  for (double s : options.noise_levels)
    if (!(s >= 0) || !std::isfinite(s)) throw InvalidInput("noise levels must be finite and >= 0, got " + std::to_string(s));
  std::vector<const Registered*> estimators;
  if (options.estimators.empty())
    for (const auto& r : registry()) estimators.push_back(&r);
  else
    for (const auto& name : options.estimators) estimators.push_back(&find(name));

  EvaluationTable table;
  // Rows in their final order; trials are appended as they are measured.
  std::map<std::tuple<std::size_t, std::size_t, std::size_t, std::size_t>, std::size_t> row_of;
  for (std::size_t si = 0; si < options.surfaces.size(); ++si)
    for (std::size_t ti = 0; ti < options.triangulations.size(); ++ti)
      for (std::size_t ni = 0; ni < options.noise_levels.size(); ++ni)
        for (std::size_t ei = 0; ei < estimators.size(); ++ei) {
          row_of[{si, ti, ni, ei}] = table.rows.size();
          table.rows.push_back({options.surfaces[si], options.triangulations[ti], options.noise_levels[ni],
                                estimators[ei]->info.name, {}, {}, 0});
        }

  const std::size_t total = table.rows.size() * std::size_t(options.trials);
  std::size_t done = 0;
  for (std::size_t si = 0; si < options.surfaces.size(); ++si)
    for (std::size_t ti = 0; ti < options.triangulations.size(); ++ti)
      for (int trial = 0; trial < options.trials; ++trial) {
        // Seeds depend only on (seed, surface, triangulation, trial, noise
        // level), not on which other cases run, so any subset reproduces
        // the full table's numbers.
        const uint64_t case_seed = detail::mix_seed(
            detail::mix_seed(detail::mix_seed(options.seed, uint64_t(options.surfaces[si])),
                             uint64_t(options.triangulations[ti])),
            uint64_t(trial));
        TestMeshOptions mo;
        mo.surface = options.surfaces[si];
        mo.triangulation = options.triangulations[ti];
        mo.triangles = options.triangles;
        mo.seed = case_seed;
        const TestMesh clean = make_test_mesh(mo);
        table.meshes.push_back({mo.surface, mo.triangulation, trial, clean.mesh.view().num_vertices(),
                                clean.mesh.view().num_triangles(),
                                std::size_t(std::count(clean.evaluated.begin(), clean.evaluated.end(), 1)),
                                clean.bbox_diagonal, valence_histogram(clean.mesh.view())});
        for (std::size_t ni = 0; ni < options.noise_levels.size(); ++ni) {
          const double s = options.noise_levels[ni];
          TestMesh noisy = clean;
          // Noise seeds are tagged by s itself (not its position in the list).
          add_normal_noise(noisy, s * clean.bbox_diagonal / 100, detail::mix_seed(case_seed, uint64_t(1000 * s) + 1));
          for (std::size_t ei = 0; ei < estimators.size(); ++ei) {
            const auto t0 = std::chrono::steady_clock::now();
            const CurvatureResult estimate = estimators[ei]->run(noisy, settings);
            EvaluationRow& row = table.rows[row_of[{si, ti, ni, ei}]];
            row.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            row.trials.push_back(curvature_errors(estimate, noisy));
            ++done;
            if (options.progress && !options.progress(double(done) / double(total))) throw Cancelled();
          }
        }
      }
  for (auto& row : table.rows) row.mean = mean_of(row.trials);
  return table;
}

}  // namespace surfvol
