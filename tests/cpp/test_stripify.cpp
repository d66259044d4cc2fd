// Stripification (thesis 4.4): the strips draw exactly the mesh's triangles
// with their orientation, and cost what they say.
#include <gtest/gtest.h>

#include "connectivity_support.h"
#include "surfvol/connectivity.h"
#include "surfvol/errors.h"

using namespace surfvol;

namespace {

using Triangle = std::array<int32_t, 3>;

// The same oriented triangle starts at its smallest vertex.
Triangle canonical(int32_t a, int32_t b, int32_t c) {
  if (b < a && b < c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}

std::vector<Triangle> mesh_triangles(const std::vector<int32_t>& T) {
  std::vector<Triangle> out;
  for (std::size_t f = 0; f < T.size() / 3; ++f) out.push_back(canonical(T[3 * f], T[3 * f + 1], T[3 * f + 2]));
  std::sort(out.begin(), out.end());
  return out;
}

// What OpenGL draws from triangle strips separated by the restart index:
// triangle k of a strip is (s_k, s_k+1, s_k+2), the first two swapped for
// odd k; triangles with a repeated vertex draw nothing.
std::vector<Triangle> drawn_triangles(const std::vector<int32_t>& indices) {
  std::vector<Triangle> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= indices.size(); ++i) {
    if (i < indices.size() && indices[i] != Stripification::restart_index) continue;
    for (std::size_t k = start; k + 2 < i; ++k) {
      int32_t a = indices[k], b = indices[k + 1];
      const int32_t c = indices[k + 2];
      if ((k - start) % 2 == 1) std::swap(a, b);
      if (a != b && b != c && a != c) out.push_back(canonical(a, b, c));
    }
    start = i + 1;
  }
  std::sort(out.begin(), out.end());
  return out;
}

void expect_valid_strips(const Mesh& m, const Stripification& s, const std::string& what) {
  const std::vector<Triangle> expected = mesh_triangles(m.triangles);
  EXPECT_EQ(drawn_triangles(s.indices), expected) << what;
  EXPECT_EQ(drawn_triangles(join_strips(s)), expected) << what << " (joined)";
  const std::size_t restarts = std::size_t(std::count(s.indices.begin(), s.indices.end(), Stripification::restart_index));
  EXPECT_EQ(s.strips, restarts + 1) << what;
  EXPECT_EQ(s.cost, s.indices.size() - restarts) << what;
  EXPECT_EQ(s.cost, m.view().num_triangles() + 2 * s.strips + s.swaps) << what;
  // Every strip numbers its triangles 0, 1, 2, ... once each.
  std::vector<std::vector<int32_t>> places(s.strips);
  for (std::size_t f = 0; f < s.face_strip.size(); ++f) {
    ASSERT_TRUE(s.face_strip[f] >= 0 && std::size_t(s.face_strip[f]) < s.strips) << what;
    places[std::size_t(s.face_strip[f])].push_back(s.face_strip_index[f]);
  }
  for (auto& p : places) {
    std::sort(p.begin(), p.end());
    for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(p[i], int32_t(i)) << what;
  }
}

}  // namespace

TEST(Stripify, SingleTriangleAndTetrahedron) {
  const Mesh one = test::mesh_of({4, 7, 2});
  const Stripification s = stripify(one.view());
  EXPECT_EQ(s.indices, (std::vector<int32_t>{4, 7, 2}));
  EXPECT_EQ(s.cost, 3u);
  const Mesh tet = test::mesh_of({0, 1, 2, 0, 3, 1, 1, 3, 2, 0, 2, 3});
  for (StripExtension x : {StripExtension::Greedy, StripExtension::Optimal}) expect_valid_strips(tet, stripify(tet.view(), x), "tetrahedron");
}

TEST(Stripify, StripsDrawEveryTriangleOnceWithItsOrientation) {
  for (const std::string& path : test::shared_mesh_paths()) {
    const Mesh& m = test::mesh_at(path);
    const StripTreeEncoding e = encode_strip_tree(m.view());
    for (StripExtension x : {StripExtension::Greedy, StripExtension::Optimal})
      expect_valid_strips(m, stripify(m.view(), e, x), path + (x == StripExtension::Greedy ? " greedy" : " optimal"));
  }
  std::mt19937 rng(8);
  for (int trial = 0; trial < 100; ++trial) {
    const StripTree t = test::random_planar_tree(rng, 1 + uint32_t(rng() % 300), trial % 2 == 0);
    DecodedConnectivity d;
    try {
      d = decode_strip_tree(t, StripTraversal::Preorder);
    } catch (const ParseError&) {
      continue;  // a double edge (see Theorem42AdmitsADoubleEdge)
    }
    const Mesh m = test::mesh_of(d.triangles, int32_t(d.num_vertices));
    for (StripExtension x : {StripExtension::Greedy, StripExtension::Optimal})
      expect_valid_strips(m, stripify(m.view(), x), "random tree " + std::to_string(trial));
  }
}

TEST(Stripify, OptimalIsNeverWorseThanGreedyAndBothBeatThePlainStrips) {
  // The dynamic programme minimises over a family that contains the greedy
  // choice; its cost model must match the strips actually built for this to
  // hold. The plain strips of the tree cost t + 2n (+3 per removed triangle).
  for (const std::string& path : test::shared_mesh_paths()) {
    const Mesh& m = test::mesh_at(path);
    const StripTreeEncoding e = encode_strip_tree(m.view());
    const Stripification greedy = stripify(m.view(), e, StripExtension::Greedy);
    const Stripification optimal = stripify(m.view(), e, StripExtension::Optimal);
    EXPECT_LE(optimal.cost, greedy.cost) << path;
    std::size_t plain = 0;
    for (uint32_t s : e.tree.lengths) plain += s + 2;
    for (const StripTree::Component& c : e.tree.components) plain += c.closed ? 3 : 0;
    EXPECT_LT(greedy.cost, plain) << path;
  }
  std::mt19937 rng(9);
  for (int trial = 0; trial < 200; ++trial) {
    const StripTree t = test::random_planar_tree(rng, 1 + uint32_t(rng() % 400), trial % 2 == 0);
    DecodedConnectivity d;
    try {
      d = decode_strip_tree(t, StripTraversal::Preorder);
    } catch (const ParseError&) {
      continue;
    }
    const Mesh m = test::mesh_of(d.triangles, int32_t(d.num_vertices));
    EXPECT_LE(stripify(m.view(), StripExtension::Optimal).cost, stripify(m.view(), StripExtension::Greedy).cost);
  }
}

TEST(Stripify, ThesisBoundAndSavingsOnTheSharedMeshes) {
  // Section 4.4: c_max = t + v - 1 vertices for a planar mesh (about 3/2 t,
  // a saving of 1/2), 56-59% saved in the thesis' experiments; the issue
  // asks for 56% on every mesh. Measured here (docs/connectivity.md): 56.5%
  // (elk) to 65.7% (blade) with the optimal extension and joined ends; the
  // thesis' greedy rule alone gets 54.9-65.4%.
  for (const std::string& path : test::shared_mesh_paths()) {
    const Mesh& m = test::mesh_at(path);
    const StripTreeEncoding e = encode_strip_tree(m.view());
    const Stripification s = stripify(m.view(), e);
    const std::size_t t = m.view().num_triangles(), v = m.view().num_vertices();
    if (e.tree.splits.empty() && e.tree.components.size() == 1) {
      EXPECT_LE(s.cost, t + v - 1) << path;
    }
    EXPECT_GE(1.0 - double(s.cost) / double(3 * t), 0.56) << path;
  }
}

TEST(Stripify, RejectsAnEncodingOfAnotherMesh) {
  const Mesh& cow = test::shared_mesh("cow");
  const StripTreeEncoding e = encode_strip_tree(test::shared_mesh("eight").view());
  EXPECT_THROW(stripify(cow.view(), e), InvalidInput);
}
