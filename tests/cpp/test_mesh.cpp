#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "surfvol/errors.h"
#include "surfvol/mesh.h"

using namespace surfvol;
namespace fs = std::filesystem;

namespace {

std::string write_temp(const std::string& name, const std::string& content) {
  const fs::path p = fs::temp_directory_path() / ("surfvol_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p, std::ios::binary) << content;
  return p.string();
}

const char* kQuadOff = "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n9 9 9\n4 0 1 2 3\n3 0 2 4\n";

}  // namespace

TEST(ReadMesh, OffWithPolygonIsFanTriangulated) {
  const auto m = read_mesh(write_temp("quad.off", kQuadOff));
  EXPECT_EQ(m.positions.size(), 15u);
  EXPECT_EQ(m.triangles, (std::vector<int32_t>{0, 1, 2, 0, 2, 3, 0, 2, 4}));
  EXPECT_EQ(m.polygons_triangulated, 1u);
}

TEST(ReadMesh, ObjPlyStlRoundTrip) {
  const auto obj = read_mesh(write_temp("t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\n"));
  EXPECT_EQ(obj.triangles, (std::vector<int32_t>{0, 1, 2, 0, 2, 3}));
  // Our own PLY writer, read back by OpenMesh.
  const std::string ply = write_temp("t.ply", "");
  const std::vector<double> values = {1, 2, 3, 4};
  write_ply(ply, obj.view(), {{"curv_mean", values, 1}});
  const auto back = read_mesh(ply);
  EXPECT_EQ(back.triangles, obj.triangles);
  for (std::size_t i = 0; i < obj.positions.size(); ++i) EXPECT_FLOAT_EQ(float(back.positions[i]), float(obj.positions[i]));
  const auto stl = read_mesh(write_temp("t.stl",
                                        "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                                        "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\n"
                                        "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n"));
  EXPECT_EQ(stl.triangles.size(), 6u);
  EXPECT_EQ(stl.positions.size(), 12u);  // shared corners are merged
}

TEST(ReadMesh, NonManifoldFacesAreKept) {
  // Three triangles on edge (0, 1): OpenMesh's half-edge mesh would drop one.
  const auto m = read_mesh(write_temp("nm.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n"));
  EXPECT_EQ(m.triangles.size(), 9u);
}

TEST(ReadMesh, ErrorsSayWhatIsWrong) {
  auto message = [](const std::string& path) {
    try {
      read_mesh(path);
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("/nonexistent/x.off").find("no such file"), std::string::npos);
  EXPECT_NE(message(write_temp("x.xyz", "1 2 3\n")).find("unknown format"), std::string::npos);
  EXPECT_NE(message(write_temp("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")).find("vertex 7"),
            std::string::npos);
  EXPECT_NE(message(write_temp("empty.off", "")).find("cannot read"), std::string::npos);
  // OpenMesh's OBJ reader drops the unparsable vertex; the face then points past the end.
  EXPECT_NE(message(write_temp("nan.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")).find("face 0 references vertex 2"),
            std::string::npos);
  EXPECT_NE(message(write_temp("trunc.off", "OFF\n3 1 0\n0 0 0\n1 0\n")).find("cannot read"), std::string::npos);
}

TEST(ReadMesh, SharedDataMeshes) {
  const fs::path dir = fs::path(SURFVOL_SHARED_DATA) / "meshes";
  ASSERT_TRUE(fs::is_directory(dir)) << "test data missing: " << dir;
  const auto m = read_mesh((dir / "fandisk.off").string());
  EXPECT_EQ(m.positions.size(), 3u * 6475);
  EXPECT_EQ(m.triangles.size(), 3u * 12946);
}

TEST(VertexNormals, AreaAndAngleWeights) {
  // A corner of a cube: three faces of different sizes meeting at vertex 0.
  Mesh m;
  m.positions = {0, 0, 0, 2, 0, 0, 0, 1, 0, 0, 0, 1};
  m.triangles = {0, 2, 1, 0, 1, 3, 0, 3, 2};  // normals -z (area 1), -y (area 1), -x (area 0.5)
  const auto area = vertex_normals(m.view(), NormalWeighting::Area);
  const double len = std::sqrt(1 + 1 + 0.25);
  EXPECT_NEAR(area[0], -0.5 / len, 1e-12);
  EXPECT_NEAR(area[1], -1 / len, 1e-12);
  EXPECT_NEAR(area[2], -1 / len, 1e-12);
  const auto angle = vertex_normals(m.view(), NormalWeighting::Angle);  // all corner angles are 90°
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(angle[k], -1 / std::sqrt(3.0), 1e-12);
}

TEST(VertexNormals, FromCorners) {
  Mesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  m.triangles = {0, 1, 2};
  const std::vector<double> corners = {0, 0, 2, 1, 0, 0, 0, 0, 1};
  const auto n = vertex_normals_from_corners(m.view(), corners);
  EXPECT_EQ(n, (std::vector<double>{0, 0, 1, 1, 0, 0, 0, 0, 1}));
  EXPECT_THROW(vertex_normals_from_corners(m.view(), std::vector<double>{0, 0, 1}), InvalidInput);
}

TEST(Colormap, DivergingAndRange) {
  const std::vector<double> v = {-1, 0, 1, NAN, 100};
  const double r = symmetric_range(v, 75);
  EXPECT_EQ(r, 1.0);
  const auto c = diverging_colors(v, -r, r);
  EXPECT_GT(c[2], c[0]);          // -1: blue
  EXPECT_NEAR(c[4], c[5], 1e-6);  // 0: grey/white
  EXPECT_GT(c[8], c[10]);         // +1: red
  EXPECT_FLOAT_EQ(c[12], 0.25f);  // NaN: dark grey
  EXPECT_EQ(c[16], c[8]);         // clamped
}
