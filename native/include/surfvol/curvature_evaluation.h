// The evaluation protocol of thesis Section 3.3 for curvature estimators:
// analytic test surfaces with exact curvature tensors, two kinds of irregular
// triangulation, noise along the normal, and the error measures distK, distH
// and distP. `surfvol eval curvature` runs it; docs/curvature-evaluation.md
// has the surfaces' formulas and the measured table.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "surfvol/curvature.h"
#include "surfvol/mesh.h"
#include "surfvol/progress.h"

namespace surfvol {

// Test surfaces. Lengths are in the units of the formulas below.
enum class TestSurface {
  Torus,      // R = 1, r = 0.4, (u, v) in [0, 2pi)^2: elliptic outside, hyperbolic inside, parabolic circles between
  Ellipsoid,  // z = c sqrt(1 - x^2/a^2 - y^2/b^2), a = 1, b = 0.5, c = 0.75, |x| <= 0.6 a, |y| <= 0.6 b: elliptic, no umbilic
  Cubic,      // z = x^2/2 + y^2/4 + x y^2/2 on [-1, 1]^2: elliptic for x > y^2 - 1/2, hyperbolic below, parabolic on it
  Sphere,     // z = sqrt(1 - x^2 - y^2) on [-0.6, 0.6]^2: umbilic everywhere (a check, not part of the protocol)
};

enum class TestTriangulation {
  RandomDiagonals,    // grid vertices, each cell split along a random diagonal (valences 4-8): "1" in the thesis
  PerturbedDelaunay,  // grid points moved randomly, then 2D Delaunay in the parameter domain: "2" in the thesis
};

std::string to_string(TestSurface surface);              // "torus", "ellipsoid", "cubic", "sphere"
std::string to_string(TestTriangulation triangulation);  // "grid", "delaunay"
TestSurface parse_test_surface(const std::string& name);  // throws InvalidInput naming the choices
TestTriangulation parse_test_triangulation(const std::string& name);

// Exact differential geometry of a test surface at parameters (u, v) (for
// the height fields u = x, v = y). Normals are unit and outward (upward for
// the height fields); curvatures follow the library's convention (t -> D_t n).
struct SurfacePoint {
  Vec3 position{}, normal{};
  double k1 = 0, k2 = 0;   // k1 >= k2
  Vec3 dir1{}, dir2{};     // unit principal directions, dir2 = normal x dir1
};
SurfacePoint test_surface_point(TestSurface surface, double u, double v);

struct TestMeshOptions {
  TestSurface surface = TestSurface::Torus;
  TestTriangulation triangulation = TestTriangulation::RandomDiagonals;
  // Target triangle count; 0 means the protocol's: 20,000 for the torus,
  // 10,000 for the other surfaces. The grid has cells of about equal side
  // lengths (nu : nv follows the domain's aspect ratio).
  std::size_t triangles = 0;
  uint64_t seed = 1;  // the random diagonals, or the perturbation of the grid points
  // PerturbedDelaunay: each grid point moves by up to this fraction of a cell
  // along each parameter axis (boundary points only along the boundary;
  // corners stay). Must be in [0, 0.5).
  double perturbation = 0.3;
};

struct TestMesh {
  Mesh mesh;
  std::vector<double> parameters;  // 2n: (u, v) of each vertex
  // Exact values at each vertex's (u, v), in the layout of the estimators'
  // results; exact.normals are the exact unit normals (what NP uses).
  CurvatureResult exact;
  // 1: the vertex counts in the error measures. On the open patches, vertices
  // closer than 2 edges to the boundary are left out: there every estimator
  // sees a one-sided neighbourhood, which would dominate the comparison.
  std::vector<uint8_t> evaluated;
  double bbox_diagonal = 0;  // d of the protocol, of the noise-free mesh
};

// Throws InvalidInput for a target below 50 triangles or a perturbation
// outside [0, 0.5).
TestMesh make_test_mesh(const TestMeshOptions& options);

// The protocol's noise: moves every vertex along its exact normal by a
// length drawn uniformly from [0, max_length]. Exact values stay those of
// the noise-free point.
void add_normal_noise(TestMesh& mesh, double max_length, uint64_t seed);

// distP(i) of the thesis: half the smaller of the summed angles
// angle(t1, s1) + angle(t2, s2) and angle(t1, s2) + angle(t2, s1), where
// angle(a, b) = arccos |a·b| for unit a, b (computed as atan2(|a x b|, |a·b|),
// which is exact near 0). Arguments need not be unit. Radians.
double principal_direction_distance(const Vec3& t1, const Vec3& t2, const Vec3& s1, const Vec3& s2);

struct CurvatureErrors {
  double dist_K = 0, dist_H = 0;  // mean squared difference of K, of H
  double dist_P = 0;              // mean of distP(i), radians
  std::size_t vertices = 0;       // vertices compared
  std::size_t invalid = 0;        // masked-in vertices left out because either side is invalid or not finite
};

// The distances between two per-vertex estimates over the vertices with
// mask[v] != 0 (an empty mask compares all). Throws InvalidInput if the two
// have different vertex counts or the mask has the wrong size.
CurvatureErrors curvature_distance(const CurvatureResult& a, const CurvatureResult& b, std::span<const uint8_t> mask);

// An estimate against a test mesh's exact values, over its evaluated vertices.
CurvatureErrors curvature_errors(const CurvatureResult& estimate, const TestMesh& reference);

// The estimators of the evaluation, by name (NP, NE, CF, ...).
struct EstimatorInfo {
  std::string name, description;
};
const std::vector<EstimatorInfo>& evaluation_estimators();

// Runs the named estimator on a test mesh (NP uses its exact normals, all
// others only the positions). Throws InvalidInput for an unknown name.
CurvatureResult run_evaluation_estimator(const std::string& name, const TestMesh& mesh, int threads = 0);

struct EvaluationOptions {
  std::vector<TestSurface> surfaces = {TestSurface::Torus, TestSurface::Ellipsoid, TestSurface::Cubic};
  std::vector<TestTriangulation> triangulations = {TestTriangulation::RandomDiagonals,
                                                   TestTriangulation::PerturbedDelaunay};
  std::vector<double> noise_levels = {0, 0.5, 1, 2, 3};  // s: noise up to s * d / 100
  std::vector<std::string> estimators;                   // empty: all of evaluation_estimators()
  int trials = 3;              // each trial has its own triangulation and noise
  std::size_t triangles = 0;   // 0: the protocol's sizes
  uint64_t seed = 1;           // all randomness derives from this
  // Passed to the height-field fits (CF, QF, QT, CF-J3): FitOptions.
  double min_reciprocal_condition = 0.1;
  int threads = 0;
  ProgressCallback progress;
};

struct EvaluationRow {
  TestSurface surface;
  TestTriangulation triangulation;
  double noise;  // s
  std::string estimator;
  std::vector<CurvatureErrors> trials;
  CurvatureErrors mean;  // of the trials' distances
  double seconds = 0;    // estimator time summed over the trials
};

struct EvaluationMesh {
  TestSurface surface;
  TestTriangulation triangulation;
  int trial;
  std::size_t vertices, triangles, evaluated_vertices;
  double bbox_diagonal;
  std::vector<std::size_t> valence_histogram;  // [k]: vertices of valence k (interior and boundary)
};

struct EvaluationTable {
  std::vector<EvaluationMesh> meshes;
  std::vector<EvaluationRow> rows;  // surface-major, then triangulation, noise, estimator
};

EvaluationTable evaluate_curvature_estimators(const EvaluationOptions& options);

}  // namespace surfvol
