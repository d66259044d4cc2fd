// Bindings of surfvol/connectivity.h: connectivity coding with zig-zag
// strips (thesis Chapter 4), the .svc file and stripification.
#include "bind_common.h"
#include "surfvol/connectivity.h"
#include "surfvol/errors.h"

namespace surfvol::bind {
namespace {

ConnectivityStreamOptions stream_options(const std::string& coder, const std::string& traversal,
                                         const std::string& tree_code, const std::string& length_order) {
  return {connectivity_coder_named(coder), strip_traversal_named(traversal), strip_tree_code_named(tree_code),
          strip_node_order_named(length_order)};
}

StripExtension parse_extension(const std::string& s) {
  if (s == "greedy") return StripExtension::Greedy;
  if (s == "optimal") return StripExtension::Optimal;
  throw InvalidInput("extension must be 'greedy' or 'optimal', got '" + s + "'");
}

std::vector<uint8_t> bytes_of(const py::bytes& b) {
  const std::string_view v = b;
  return {v.begin(), v.end()};
}

struct PyEncodedConnectivity {
  py::bytes stream;
  py::array vertex_order, face_order, face_rotation;
  std::size_t nodes, splits, components, header_bits, table_bits, payload_bits, vertices;
};

struct PyStripification {
  py::array indices, joined, face_strip, face_strip_index;
  std::size_t strips, swaps, cost, triangles;
};

PyEncodedConnectivity to_python(EncodedConnectivity&& e, std::size_t vertices) {
  const auto n = py::ssize_t(e.encoding.vertex_order.size()), m = py::ssize_t(e.encoding.face_order.size());
  return {py::bytes(reinterpret_cast<const char*>(e.stream.data()), e.stream.size()),
          to_numpy(std::move(e.encoding.vertex_order), {n}),
          to_numpy(std::move(e.encoding.face_order), {m}),
          to_numpy(std::move(e.encoding.face_rotation), {m}),
          e.encoding.tree.num_nodes(),
          e.encoding.tree.splits.size(),
          e.encoding.tree.components.size(),
          e.sizes.header_bits,
          e.sizes.table_bits,
          e.sizes.payload_bits,
          vertices};
}

py::tuple decoded_to_python(DecodedConnectivity&& d) {
  const auto m = py::ssize_t(d.triangles.size() / 3);
  return py::make_tuple(to_numpy(std::move(d.triangles), {m, 3}), d.num_vertices);
}

}  // namespace

void bind_connectivity(py::module_& m) {
  py::class_<PyEncodedConnectivity>(m, "EncodedConnectivity", "Result of surfvol.encode_connectivity.")
      .def_readonly("stream", &PyEncodedConnectivity::stream, "the connectivity stream (bytes)")
      .def_readonly("vertex_order", &PyEncodedConnectivity::vertex_order,
                    "(n,) int32: decoded vertex i is input vertex vertex_order[i]")
      .def_readonly("face_order", &PyEncodedConnectivity::face_order,
                    "(m,) int32: decoded triangle j is input triangle face_order[j]")
      .def_readonly("face_rotation", &PyEncodedConnectivity::face_rotation,
                    "(m,) uint8: decoded corner k of triangle j is input corner (k + face_rotation[j]) % 3")
      .def_readonly("nodes", &PyEncodedConnectivity::nodes, "strips (nodes of the binary tree)")
      .def_readonly("splits", &PyEncodedConnectivity::splits, "split symbols (handles and holes, 4.2.5)")
      .def_readonly("components", &PyEncodedConnectivity::components)
      .def_readonly("header_bits", &PyEncodedConnectivity::header_bits)
      .def_readonly("table_bits", &PyEncodedConnectivity::table_bits)
      .def_readonly("payload_bits", &PyEncodedConnectivity::payload_bits)
      .def_property_readonly("bits_per_vertex", [](const PyEncodedConnectivity& e) {
        return 8.0 * double(py::len(e.stream)) / double(std::max<std::size_t>(e.vertices, 1));
      }, "size of the whole stream in bits per vertex");

  py::class_<PyStripification>(m, "Stripification", "Result of surfvol.stripify.")
      .def_readonly("indices", &PyStripification::indices,
                    "(k,) int32: triangle strips (vertex indices), separated by -1 (primitive restart)")
      .def_readonly("joined", &PyStripification::joined,
                    "(k',) int32: the same strips joined into one by degenerate triangles")
      .def_readonly("face_strip", &PyStripification::face_strip, "(m,) int32: strip of each triangle")
      .def_readonly("face_strip_index", &PyStripification::face_strip_index,
                    "(m,) int32: position of each triangle in its strip")
      .def_readonly("strips", &PyStripification::strips)
      .def_readonly("swaps", &PyStripification::swaps)
      .def_readonly("cost", &PyStripification::cost, "vertices sent (thesis 4.4)")
      .def_property_readonly("saving", [](const PyStripification& s) {
        return 1.0 - double(s.cost) / double(3 * std::max<std::size_t>(s.triangles, 1));
      }, "1 - cost / (3 * triangles)");

  m.def(
      "encode_connectivity",
      [](const py::object& vertices, const py::object& triangles, const std::string& coder,
         const std::string& traversal, const std::string& tree_code, const std::string& length_order) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        ConnectivityEncodeOptions options;
        options.stream = stream_options(coder, traversal, tree_code, length_order);
        EncodedConnectivity e;
        {
          py::gil_scoped_release release;
          e = encode_connectivity(mesh.view(), options);
        }
        return to_python(std::move(e), mesh.view().num_vertices());
      },
      py::arg("vertices"), py::arg("triangles"), py::kw_only(), py::arg("coder") = "arithmetic",
      py::arg("traversal") = "postorder", py::arg("tree_code") = "letters", py::arg("length_order") = "postorder",
      R"(Lossless connectivity code with divide-and-conquer zig-zag strips (thesis 4).

coder: 'fixed', 'huffman', 'arithmetic', 'tree_first', 'context', 'separate' or 'tree_first_cleared'
('tree_first', 'context' and 'tree_first_cleared' postorder only; 'context' is the context-modelled
coder, the smallest streams; 'separate' sends the tree and the strip lengths as two streams, Table 4.2;
'tree_first_cleared' removes interior valence-3 vertices first, 4.3.6);
traversal: 'preorder' or 'postorder' (which decoder reads it);
tree_code ('letters' or 'zaks', preorder only) and length_order ('preorder', 'inorder', 'postorder',
'level_order'): the separate coder's streams. The mesh must be an oriented manifold
(any genus, holes, components). Positions are not coded; reorder them with
vertex_order to match decode_connectivity.)");

  m.def(
      "decode_connectivity",
      [](const py::bytes& stream, std::size_t max_triangles) {
        const std::vector<uint8_t> bytes = bytes_of(stream);
        ConnectivityDecodeOptions options;
        options.max_triangles = max_triangles;
        DecodedConnectivity d;
        {
          py::gil_scoped_release release;
          d = decode_connectivity_stream(bytes, options);
        }
        return decoded_to_python(std::move(d));
      },
      py::arg("stream"), py::kw_only(), py::arg("max_triangles") = std::size_t(1) << 28,
      "Decodes a connectivity stream: (triangles (m, 3) int32, number of vertices). Raises ParseError "
      "for corrupt input, naming the node or byte.");

  m.def(
      "stripify",
      [](const py::object& vertices, const py::object& triangles, const std::string& extension) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        const StripExtension x = parse_extension(extension);
        Stripification s;
        std::vector<int32_t> joined;
        {
          py::gil_scoped_release release;
          s = stripify(mesh.view(), x);
          joined = join_strips(s);
        }
        const auto k = py::ssize_t(s.indices.size()), j = py::ssize_t(joined.size()), t = py::ssize_t(s.face_strip.size());
        return PyStripification{to_numpy(std::move(s.indices), {k}), to_numpy(std::move(joined), {j}),
                                to_numpy(std::move(s.face_strip), {t}), to_numpy(std::move(s.face_strip_index), {t}),
                                s.strips, s.swaps, s.cost, std::size_t(t)};
      },
      py::arg("vertices"), py::arg("triangles"), py::kw_only(), py::arg("extension") = "optimal",
      "Triangle strips from the strip tree (thesis 4.4), extension 'greedy' (thesis) or 'optimal'.");

  m.def(
      "write_svc",
      [](const std::string& path, const py::object& vertices, const py::object& triangles, const std::string& coder,
         const std::string& traversal, int position_bits, const std::string& tree_code,
         const std::string& length_order) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        SvcOptions options;
        options.stream = stream_options(coder, traversal, tree_code, length_order);
        options.position_bits = position_bits;
        EncodedConnectivity e;
        {
          py::gil_scoped_release release;
          save_svc(path, write_svc(mesh.view(), options, &e));
        }
        return to_python(std::move(e), mesh.view().num_vertices());
      },
      py::arg("path"), py::arg("vertices"), py::arg("triangles"), py::kw_only(), py::arg("coder") = "arithmetic",
      py::arg("traversal") = "postorder", py::arg("position_bits") = 16, py::arg("tree_code") = "letters",
      py::arg("length_order") = "postorder",
      "Writes a .svc file (connectivity and positions quantized to position_bits, 0: none; coder and "
      "stream options as encode_connectivity); returns the "
      "EncodedConnectivity (its vertex_order maps file vertices to input vertices).");

  m.def(
      "read_svc",
      [](const std::string& path) {
        const std::vector<uint8_t> bytes = load_file(path);
        SvcContents c;
        {
          py::gil_scoped_release release;
          c = read_svc(bytes);
        }
        const auto n = py::ssize_t(c.connectivity.num_vertices);
        py::object vertices = py::none();
        if (!c.positions.empty()) vertices = to_numpy(std::move(c.positions), {n, 3});
        py::dict info;
        info["coder"] = connectivity_coder_name(c.coder);
        info["traversal"] = strip_traversal_name(c.traversal);
        info["position_bits"] = c.position_bits;
        info["num_vertices"] = c.connectivity.num_vertices;
        const auto m_ = py::ssize_t(c.connectivity.triangles.size() / 3);
        return py::make_tuple(vertices, to_numpy(std::move(c.connectivity.triangles), {m_, 3}), info);
      },
      py::arg("path"),
      "Reads a .svc file: (vertices (n, 3) float64 or None, triangles (m, 3) int32, info dict).");
}

}  // namespace surfvol::bind
