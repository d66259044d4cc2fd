// Mesh files through OpenMesh's readers (OFF, OBJ, PLY, STL, OM).
//
// ASCII OFF, the format of most test data, has a strict reader of its own:
// OpenMesh's OFF reader reads past the end of truncated files into
// uninitialised values, where a clear error with a line number is wanted.
//
// OpenMesh normally feeds its readers into a half-edge mesh, which drops
// non-manifold faces with only a console warning. We plug in our own
// BaseImporter instead, so every face reaches the flat arrays exactly as
// written, and the readers' messages become the text of a ParseError.
#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/Mesh/ArrayKernel.hh>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "surfvol/errors.h"
#include "surfvol/mesh.h"

namespace surfvol {
namespace {

using namespace OpenMesh;

class FlatImporter : public IO::BaseImporter {
 public:
  Mesh mesh;
  std::string error;  // first structural problem seen, if any

  VertexHandle add_vertex(const Vec3f& p) override { return add_vertex(Vec3d(p)); }
  VertexHandle add_vertex(const Vec3d& p) override {
    mesh.positions.insert(mesh.positions.end(), {p[0], p[1], p[2]});
    property_sink_.new_vertex();
    return VertexHandle(int(n_vertices()) - 1);
  }
  VertexHandle add_vertex() override { return add_vertex(Vec3d(0, 0, 0)); }
  void set_point(VertexHandle vh, const Vec3f& p) override {
    if (!vh.is_valid() || std::size_t(vh.idx()) >= n_vertices()) return;
    for (int k = 0; k < 3; ++k) mesh.positions[3 * std::size_t(vh.idx()) + k] = p[k];
  }
  FaceHandle add_face(const VHandles& corners) override {
    const std::size_t face = faces_++;
    if (corners.size() < 3) return fail("face " + std::to_string(face) + " has fewer than 3 vertices");
    for (const VertexHandle& vh : corners)
      if (!vh.is_valid() || std::size_t(vh.idx()) >= n_vertices())
        return fail("face " + std::to_string(face) + " references vertex " + std::to_string(vh.idx()) +
                    ", but only " + std::to_string(n_vertices()) + " vertices are defined");
    if (corners.size() > 3) ++mesh.polygons_triangulated;
    property_sink_.new_face();
    for (std::size_t k = 1; k + 1 < corners.size(); ++k)  // fan, keeps the face's orientation
      mesh.triangles.insert(mesh.triangles.end(), {corners[0].idx(), corners[k].idx(), corners[k + 1].idx()});
    return FaceHandle(int(face));
  }
  // Readers store custom properties (e.g. PLY's curv_mean) in kernel()
  // without checking for null (OpenMesh 11); give them a kernel with one
  // vertex and face per element read, whose properties we ignore.
  BaseKernel* kernel() override { return &property_sink_; }
  std::size_t n_vertices() const override { return mesh.positions.size() / 3; }
  std::size_t n_faces() const override { return faces_; }
  std::size_t n_edges() const override { return 0; }

  // Everything else a reader may offer (colours, texture coordinates, status,
  // half-edge structure from .om files) is not part of a surfvol mesh.
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(HalfedgeHandle) override { return fail("half-edge face records are not supported"); }
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_normal(VertexHandle, const Vec3f&) override {}
  void set_normal(VertexHandle, const Vec3d&) override {}
  void set_color(VertexHandle, const Vec3uc&) override {}
  void set_color(VertexHandle, const Vec4uc&) override {}
  void set_color(VertexHandle, const Vec3f&) override {}
  void set_color(VertexHandle, const Vec4f&) override {}
  void set_texcoord(VertexHandle, const Vec2f&) override {}
  void set_status(VertexHandle, const Attributes::StatusInfo&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const Vec2f&) override {}
  void set_texcoord(VertexHandle, const Vec3f&) override {}
  void set_texcoord(HalfedgeHandle, const Vec3f&) override {}
  void set_status(HalfedgeHandle, const Attributes::StatusInfo&) override {}
  void set_color(EdgeHandle, const Vec3uc&) override {}
  void set_color(EdgeHandle, const Vec4uc&) override {}
  void set_color(EdgeHandle, const Vec3f&) override {}
  void set_color(EdgeHandle, const Vec4f&) override {}
  void set_status(EdgeHandle, const Attributes::StatusInfo&) override {}
  void set_normal(FaceHandle, const Vec3f&) override {}
  void set_normal(FaceHandle, const Vec3d&) override {}
  void set_color(FaceHandle, const Vec3uc&) override {}
  void set_color(FaceHandle, const Vec4uc&) override {}
  void set_color(FaceHandle, const Vec3f&) override {}
  void set_color(FaceHandle, const Vec4f&) override {}
  void set_status(FaceHandle, const Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}

 private:
  std::size_t faces_ = 0;
  ArrayKernel property_sink_;
  FaceHandle fail(const std::string& message) {
    if (error.empty()) error = message;
    return FaceHandle();
  }
};

// Strict ASCII OFF: "OFF" (or COFF, NOFF, ... variants carrying extra
// per-vertex values, which are skipped), counts "nV nF nE", nV vertex lines
// whose first three numbers are x y z, nF face lines "k i1 ... ik [colour]".
// '#' starts a comment. Every error names the line.
class OffParser {
 public:
  explicit OffParser(const std::string& path) : in_(path), path_(path) {}

  Mesh parse() {
    Mesh mesh;
    std::string magic = next_line();
    std::istringstream magic_line(magic);
    magic_line >> magic;
    if (magic.size() < 3 || magic.compare(magic.size() - 3, 3, "OFF") != 0)
      fail("expected the keyword OFF, found '" + magic + "'");
    std::string rest;
    std::getline(magic_line, rest);
    if (rest.find("BINARY") != std::string::npos) fail("binary OFF is not supported");
    std::istringstream counts(rest.find_first_not_of(" \t\r") == std::string::npos ? next_line() : rest);
    long long nv = -1, nf = -1;
    if (!(counts >> nv >> nf) || nv < 0 || nf < 0) fail("expected the counts 'vertices faces edges'");
    mesh.positions.reserve(std::size_t(3 * nv));
    for (long long v = 0; v < nv; ++v) {
      std::istringstream line(next_line("vertex " + std::to_string(v)));
      double x, y, z;
      if (!(line >> x >> y >> z)) fail("vertex " + std::to_string(v) + ": expected three coordinates");
      mesh.positions.insert(mesh.positions.end(), {x, y, z});
    }
    mesh.triangles.reserve(std::size_t(3 * nf));
    std::vector<int32_t> corners;
    for (long long f = 0; f < nf; ++f) {
      std::istringstream line(next_line("face " + std::to_string(f)));
      long long k;
      if (!(line >> k) || k < 3) fail("face " + std::to_string(f) + ": expected a corner count of at least 3");
      corners.clear();
      for (long long i = 0; i < k; ++i) {
        long long index;
        if (!(line >> index)) fail("face " + std::to_string(f) + ": expected " + std::to_string(k) + " vertex indices");
        if (index < 0 || index >= nv)
          fail("face " + std::to_string(f) + " references vertex " + std::to_string(index) + ", but the file has " +
               std::to_string(nv) + " vertices");
        corners.push_back(int32_t(index));
      }
      if (k > 3) ++mesh.polygons_triangulated;
      for (std::size_t i = 1; i + 1 < corners.size(); ++i)
        mesh.triangles.insert(mesh.triangles.end(), {corners[0], corners[i], corners[i + 1]});
    }
    return mesh;
  }

 private:
  std::ifstream in_;
  std::string path_;
  std::size_t line_number_ = 0;

  [[noreturn]] void fail(const std::string& what) const {
    throw ParseError("cannot read '" + path_ + "' (line " + std::to_string(line_number_) + "): " + what);
  }
  // Next line with content, comments removed; at the end of the file, fail
  // saying what was still expected.
  std::string next_line(const std::string& expected = "the header") {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_number_;
      if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
      if (line.find_first_not_of(" \t\r") != std::string::npos) return line;
    }
    fail("unexpected end of file, expected " + expected + " (truncated file?)");
  }
};

// OpenMesh reports through the process-wide omerr()/omlog() streams; capture
// them for the duration of one read (serialised, since they are global).
std::mutex openmesh_stream_mutex;

Mesh read_with_openmesh(const std::string& path) {
  FlatImporter importer;
  std::ostringstream messages;
  bool ok;
  {
    std::lock_guard lock(openmesh_stream_mutex);
    omerr().connect(messages);
    omlog().disable();
    IO::Options options;
    ok = IO::IOManager().read(path, importer, options);
    omerr().disconnect(messages);
  }
  std::string detail = messages.str();
  while (!detail.empty() && (detail.back() == '\n' || detail.back() == ' ')) detail.pop_back();
  if (!ok) throw ParseError("cannot read '" + path + "': corrupt or unsupported file" + (detail.empty() ? "" : ": " + detail));
  if (!importer.error.empty()) throw ParseError("cannot read '" + path + "': " + importer.error);
  return std::move(importer.mesh);
}

}  // namespace

Mesh read_mesh(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw ParseError("cannot read '" + path + "': no such file");
  // The readers choose by extension; name the supported ones up front
  // (IOManager::can_read() answers false for all of them in OpenMesh 9).
  std::string extension = fs::path(path).extension().string();
  for (char& ch : extension) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  static const char* known[] = {".off", ".obj", ".ply", ".stl", ".stla", ".stlb", ".om"};
  if (std::find(std::begin(known), std::end(known), extension) == std::end(known))
    throw ParseError("cannot read '" + path + "': unknown format '" + extension +
                     "' (supported: .off .obj .ply .stl .om)");
  Mesh mesh = extension == ".off" ? OffParser(path).parse() : read_with_openmesh(path);
  try {
    validate_mesh(mesh.view());  // finite coordinates, at least one triangle
  } catch (const InvalidInput& e) {
    throw ParseError("cannot read '" + path + "': " + e.what());
  }
  return mesh;
}

}  // namespace surfvol
