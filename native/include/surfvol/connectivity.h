// Lossless coding of triangle-mesh connectivity with divide-and-conquer
// zig-zag strips and the binary tree of strip lengths (thesis Chapter 4;
// Ivrissimtzis, Rössl, Seidel 2002 and 2003; Rössl et al. 2003).
//
// The encoder (Algorithm 4.1) grows a zig-zag strip from a gate until its
// leading vertex is already conquered; the strip splits what is left into a
// left and a right submesh, which are encoded the same way. The result is a
// binary tree with the strip lengths in its nodes (StripTree). Two decoders
// rebuild the mesh from it: preorder (Algorithm 4.2: create strips top-down,
// glue bottom-up) and postorder reverse decoding (Algorithm 4.3: one pass,
// a stack of gates). The tree is written as a byte stream with one of three
// coders of the interwoven symbols 4·length + (b_l b_r)₂ (Section 4.3.2).
//
// Meshes are flat arrays (mesh.h). The decoded mesh has the same
// connectivity as the input up to the permutations the encoder returns; see
// docs/connectivity.md for the stream layout and every choice made where the
// thesis is vague.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "surfvol/mesh.h"
#include "surfvol/progress.h"

namespace surfvol {

// Which submeshes of a strip are non-empty: the two-bit number (b_l b_r)₂ of
// thesis 4.3.2, i.e. the node's children in the tree. The letters are the
// thesis' (4.2.4): E none, R right only, L left only, S both.
namespace strip_children {
inline constexpr uint8_t E = 0, R = 1, L = 2, S = 3;
inline constexpr uint8_t left_bit = 2, right_bit = 1;
}  // namespace strip_children

// The binary tree of strip lengths of a whole mesh, in preorder (node, left
// subtree, right subtree), one tree per connected component.
struct StripTree {
  struct Component {
    uint32_t nodes = 0;   // consecutive nodes of this component's tree
    bool closed = false;  // no boundary: one triangle was removed before encoding and is restored after decoding
  };
  // A handle or hole (thesis 4.2.5): the right submesh of S-node `node` is
  // the same as its left submesh, so no right subtree follows. Instead the
  // right leading edge of `node` is glued to an empty leading edge of node
  // `target` in the left subtree (`side` 0: its left leading edge, 1: its right).
  struct Split {
    uint32_t node = 0;
    uint32_t target = 0;
    uint8_t side = 0;
  };

  std::vector<uint32_t> lengths;   // strip length (>= 1) of every node
  std::vector<uint8_t> children;   // strip_children value of every node
  std::vector<Component> components;
  std::vector<Split> splits;       // sorted by node
  uint32_t num_vertices = 0;       // including isolated vertices
  uint32_t isolated_vertices = 0;  // vertices no triangle uses; they are numbered last

  std::size_t num_nodes() const { return lengths.size(); }
  std::size_t num_triangles() const;  // sum of the lengths plus one per closed component
};

// The encoder's output: the tree and where every decoded element comes from.
// Decoded vertex i is input vertex vertex_order[i]; decoded triangle j is
// input triangle face_order[j], and its corner k is that triangle's corner
// (k + face_rotation[j]) % 3 (same orientation, possibly rotated), so
// positions, per-vertex, per-face and per-corner attributes can be reordered
// to match the decoded connectivity.
struct StripTreeEncoding {
  StripTree tree;
  std::vector<int32_t> vertex_order;
  std::vector<int32_t> face_order;
  std::vector<uint8_t> face_rotation;
};

// Algorithm 4.1 on every connected component. Requires an oriented manifold
// (every edge used by at most two triangles, in opposite directions; a single
// fan of triangles around every vertex; no triangle with a repeated vertex);
// any genus, any number of holes and components. Throws InvalidInput naming
// the offending edge, vertex or triangle otherwise. Positions are not used
// (but must be valid, see validate_mesh). The traversal is iterative: no
// recursion whose depth grows with the mesh.
StripTreeEncoding encode_strip_tree(MeshView mesh, const ProgressCallback& progress = {});

// The order of the nodes in a stream, and with it the decoder: preorder
// (Algorithm 4.2) or postorder reverse decoding (Algorithm 4.3).
enum class StripTraversal : uint8_t { Preorder = 0, Postorder = 1 };

// A decoded connectivity: triangles (3 per triangle) over num_vertices vertices.
struct DecodedConnectivity {
  std::vector<int32_t> triangles;
  std::size_t num_vertices = 0;
};

// Theorem 4.2 and Section 4.3.4 on a whole tree: every component is one
// binary tree; (i) length sum + 1 <= 2 * nodes for every subtree (with two
// less boundary edges per split inside it); (ii) nodes with only a left child
// have odd lengths, nodes with only a right child length 1 or even; splits
// sit at S-nodes and name an empty leading edge in the left subtree; a
// closed component's tree leaves exactly the 3 edges of the removed
// triangle. Throws
// ParseError naming the first offending node (preorder index). Decoding
// checks all of this too, and more (it builds the mesh).
void validate_strip_tree(const StripTree& tree);

// Rebuilds the mesh from a tree with the decoder of `traversal` (the tree is
// fed to it in that order). Throws ParseError for invalid trees.
DecodedConnectivity decode_strip_tree(const StripTree& tree, StripTraversal traversal);

// Entropy coders of the node symbols 4·length + (b_l b_r)₂ (thesis 4.3.2,
// Table 4.1): Fixed (FIXED: length in unary, then the child bits that its
// parity leaves open; < 4 bits per vertex for planar meshes), Huffman (HC) and
// Arithmetic (F&AC: the FIXED bits through an adaptive binary range coder).
// TreeFirst (4.3.4, Table 4.3; postorder only): the child bits, then the
// length's offset among the lengths Theorem 4.2 allows given the subtrees,
// through the same range coder (connectivity_streams.h).
// Context (beyond the thesis; postorder only): what TreeFirst sends, with
// contexts from what the decoder knows at each node (waiting subtrees, their
// roots' types and lengths, the legal set) and the length predicted by the
// child subtree's root; the smallest streams (docs/connectivity.md).
// Separate (4.3.1, 4.3.3, Table 4.2): the tree alone, in the traversal's
// order, then the strip lengths alone in any order (`length_order`), each
// stream through its own F&AC coder (connectivity_streams.h).
// TreeFirstCleared (4.3.6, valence-3 clearance; postorder only; needs the
// mesh, so encode_connectivity only): interior valence-3 vertices removed
// first (their 3 triangles become one), the cleared mesh sent tree first
// with the smaller legal sets this allows (L-nodes 1, R-nodes 1 or 2), then
// which decoded triangles get a vertex back (connectivity_streams.h).
enum class ConnectivityCoder : uint8_t {
  Fixed = 0, Huffman = 1, Arithmetic = 2, TreeFirst = 3, Context = 4, Separate = 5, TreeFirstCleared = 6
};

// "fixed", "huffman", "arithmetic", "tree_first", "context", "separate",
// "tree_first_cleared" (the names of the Python module and the CLI).
const char* connectivity_coder_name(ConnectivityCoder coder);
// The coder of that name; throws InvalidInput listing the names otherwise.
ConnectivityCoder connectivity_coder_named(const std::string& name);

// Orders of the nodes of a strip tree (level order: breadth first, left
// child before right).
enum class StripNodeOrder : uint8_t { Preorder = 0, Inorder = 1, Postorder = 2, LevelOrder = 3 };

// How the Separate coder sends the tree's shape (Table 4.2): the two child
// bits (b_l b_r) of every node ("2-alphabet", in the stream's traversal), or
// the Zaks sequence ("1-alphabet": the preorder of the completed tree, 1 per
// node and 0 per missing child; preorder traversal only).
enum class StripTreeCode : uint8_t { Letters = 0, Zaks = 1 };

// "preorder", "postorder"; "letters", "zaks"; and "preorder", "inorder",
// "postorder", "level_order"; the parsers throw InvalidInput listing the names.
const char* strip_traversal_name(StripTraversal traversal);
StripTraversal strip_traversal_named(const std::string& name);
const char* strip_tree_code_name(StripTreeCode code);
StripTreeCode strip_tree_code_named(const std::string& name);
const char* strip_node_order_name(StripNodeOrder order);
StripNodeOrder strip_node_order_named(const std::string& name);

struct ConnectivityStreamOptions {
  ConnectivityCoder coder = ConnectivityCoder::Arithmetic;
  StripTraversal traversal = StripTraversal::Postorder;
  // Separate coder only.
  StripTreeCode tree_code = StripTreeCode::Letters;
  StripNodeOrder length_order = StripNodeOrder::Postorder;
};

// Sizes of the parts of a stream (bits).
struct ConnectivityStreamSizes {
  std::size_t header_bits = 0;   // version, coder, counts, components, splits
  std::size_t table_bits = 0;    // the Huffman code table (Huffman only)
  std::size_t payload_bits = 0;  // the coded node symbols
  std::size_t total_bits() const { return header_bits + table_bits + payload_bits; }
};

// Writes a validated tree as a self-contained byte stream (layout in
// docs/connectivity.md). `sizes`, if given, receives the size of each part.
std::vector<uint8_t> write_connectivity_stream(const StripTree& tree, const ConnectivityStreamOptions& options = {},
                                               ConnectivityStreamSizes* sizes = nullptr);

struct ConnectivityDecodeOptions {
  // Streams claiming more triangles are rejected before anything is
  // allocated; memory use is bounded by this (about 60 bytes per triangle).
  std::size_t max_triangles = std::size_t(1) << 28;
  ProgressCallback progress;
};

// Decodes a stream with the decoder its traversal calls for. Corrupt or
// malicious input throws ParseError saying which node or byte is wrong; it
// never crashes, never loops, and every accepted stream yields an oriented
// manifold (no repeated vertex in a triangle, no edge used twice in one
// direction, one fan per vertex).
DecodedConnectivity decode_connectivity_stream(std::span<const uint8_t> stream,
                                               const ConnectivityDecodeOptions& options = {});

// Everything at once: encode_strip_tree and write_connectivity_stream.
struct ConnectivityEncodeOptions {
  ConnectivityStreamOptions stream;
  ProgressCallback progress;
};

struct EncodedConnectivity {
  std::vector<uint8_t> stream;
  StripTreeEncoding encoding;  // the tree and the permutations
  ConnectivityStreamSizes sizes;
};

EncodedConnectivity encode_connectivity(MeshView mesh, const ConnectivityEncodeOptions& options = {});

// The .svc file: a connectivity stream with optional quantized positions
// and a checksum (layout in docs/connectivity.md).
struct SvcOptions {
  ConnectivityStreamOptions stream;
  // Bits per coordinate (1..31) of positions quantized on a uniform grid
  // over the bounding box (max error per axis: extent / (2 (2^bits - 1)));
  // 0 stores no positions.
  int position_bits = 16;
  ProgressCallback progress;
};

struct SvcContents {
  DecodedConnectivity connectivity;
  std::vector<double> positions;  // 3 per vertex, decoded vertex order; empty if the file has none
  int position_bits = 0;
  ConnectivityCoder coder = ConnectivityCoder::Arithmetic;
  StripTraversal traversal = StripTraversal::Postorder;
};

// Encodes `mesh` into .svc bytes; `encoded`, if given, receives the
// encoding (permutations, stream sizes).
std::vector<uint8_t> write_svc(MeshView mesh, const SvcOptions& options = {}, EncodedConnectivity* encoded = nullptr);
// Throws ParseError for anything but an intact .svc file (magic, version,
// checksum, sizes), naming what is wrong.
SvcContents read_svc(std::span<const uint8_t> bytes, const ConnectivityDecodeOptions& options = {});
// Files: throw ParseError if the file cannot be read or written.
void save_svc(const std::string& path, std::span<const uint8_t> bytes);
std::vector<uint8_t> load_file(const std::string& path);

// Stripification (thesis 4.4): the strips of the encoding, each extended
// through one child in the tree, as OpenGL triangle strips. A strip lists
// vertices; triangle k of a strip is (s_k, s_k+1, s_k+2), with the first two
// swapped for odd k, so the input's orientation is kept. Where the strip must
// turn the same way twice (a "swap"), the second-to-last vertex is sent
// again, which costs one vertex and adds a triangle with a repeated vertex.
struct Stripification {
  static constexpr int32_t restart_index = -1;
  // All strips, input vertex numbers, separated by restart_index (for
  // primitive restart; none after the last).
  std::vector<int32_t> indices;
  // Per input triangle: its strip, and its place among the strip's
  // triangles (degenerate ones not counted).
  std::vector<int32_t> face_strip, face_strip_index;
  std::size_t strips = 0;
  std::size_t swaps = 0;
  // Vertices sent (the thesis' cost): indices without the restarts,
  // triangles + 2 * strips + swaps. Against 3 per triangle: 1 - cost / 3t saved.
  std::size_t cost = 0;
};

enum class StripExtension {
  // Section 4.4: in preorder, every strip continues into the child that
  // costs fewer swaps (the thesis' "natural" child: for even lengths the
  // right one, free; for odd lengths both cost one swap, the left is taken),
  // the other child starts a new strip.
  Greedy,
  // The cheapest choice at every node (continue into the left child, the
  // right one or neither) over the whole tree, by dynamic programming over
  // the turn each node is entered with; then strips whose end faces share
  // an edge are joined where that saves vertices, and every strip is sent
  // from its cheaper end. Beyond the thesis; never worse than Greedy on the
  // shared meshes (tested).
  Optimal,
};

// A closed component's removed triangle leads its root's strip. Same input
// requirements as encode_strip_tree.
Stripification stripify(MeshView mesh, StripExtension extension = StripExtension::Optimal,
                        const ProgressCallback& progress = {});
// The same from an existing encoding of `mesh`.
Stripification stripify(MeshView mesh, const StripTreeEncoding& encoding,
                        StripExtension extension = StripExtension::Optimal);

// The strips joined into one strip by degenerate triangles (for drawing
// without primitive restart): between two strips the last vertex and the
// next strip's first vertex are repeated, plus one more where the next
// strip would otherwise start at an odd triangle and flip its orientation.
std::vector<int32_t> join_strips(const Stripification& strips);

}  // namespace surfvol
