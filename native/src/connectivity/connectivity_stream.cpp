// The connectivity stream: a header with the counts, the components and the
// splits (4.2.5), then the node symbols in preorder or postorder coded with
// FIXED, HC or F&AC (4.3.2). Layout (varints are LEB128):
//
//   byte    format version (2)
//   byte    coder: 0 FIXED, 1 HC, 2 F&AC, 3 tree first, 4 context-modelled
//           (4 postorder only), 5 separate tree and length streams,
//           6 tree first after valence-3 clearance (postorder only)
//   byte    traversal: 0 preorder (Algorithm 4.2), 1 postorder (4.3)
//   varint  vertices, isolated vertices, triangles, nodes
//   varint  components, then per component (nodes << 1 | closed)
//   varint  splits, then per split: node (as the gap to the previous
//           split's node), ((distance to the target - 1) << 1 | side);
//           the target lies after the node in preorder, before it in postorder
//   varint  payload bytes, then the payload (to the end of the stream)
//
// The splits are kept out of the symbol stream: there are 2g + h - 1 of
// them (a handful), and marking right children in-band would cost every
// S-node a bit. Before anything is allocated the header must be consistent:
// the vertex count is what the tree implies (n + 2 - 2 splits per
// component), the triangles fit the nodes (Theorem 4.2 (i) at the roots),
// and the nodes fit the payload (range_coder.h: max_decisions); so a short
// stream cannot make the decoder allocate much.
#include <algorithm>
#include <string>

#include "connectivity/bit_io.h"
#include "connectivity/node_coders.h"
#include "connectivity/range_coder.h"
#include "connectivity/strip_decoders.h"
#include "connectivity/strip_traversal.h"
#include "connectivity/valence_three_clearance.h"

namespace surfvol {
namespace {

// 2: the context coder codes with its main model alone once warmed up; 3: after 5 decisions, not 20.
constexpr uint8_t kFormatVersion = 3;

// `reinsertion`: TreeFirstCleared's re-insertion code, after the tree-first
// payload and its size.
detail::CodedNodes code_nodes(const ConnectivityStreamOptions& options, const detail::StripSequence& s,
                              const StripTree& tree, std::span<const uint8_t> reinsertion) {
  switch (options.coder) {
    case ConnectivityCoder::Fixed: return detail::encode_nodes_fixed(s.lengths, s.children);
    case ConnectivityCoder::Huffman: return detail::encode_nodes_huffman(s.lengths, s.children);
    case ConnectivityCoder::Arithmetic: return detail::encode_nodes_arithmetic(s.lengths, s.children);
    case ConnectivityCoder::TreeFirst:
      return options.traversal == StripTraversal::Preorder ? detail::encode_nodes_tree_first_preorder(s, tree.components)
                                                           : detail::encode_nodes_tree_first(s, tree.components);
    case ConnectivityCoder::Context: return detail::encode_nodes_context(s, tree);
    case ConnectivityCoder::Separate: return detail::encode_nodes_separate(s, tree.components, options);
    case ConnectivityCoder::TreeFirstCleared: {
      const detail::CodedNodes coded = detail::encode_nodes_tree_first(s, tree.components, true);
      detail::ByteWriter w;
      w.varint(coded.bytes.size());
      w.append(coded.bytes);
      w.append(reinsertion);
      return detail::payload_only(std::move(w.bytes));
    }
  }
  throw InvalidInput("unknown connectivity coder " + std::to_string(int(options.coder)));
}

// A tree known to be valid (validate_strip_tree) as a stream.
std::vector<uint8_t> write_valid_tree(const StripTree& tree, const ConnectivityStreamOptions& options,
                                      ConnectivityStreamSizes* sizes, std::span<const uint8_t> reinsertion = {}) {
  if (options.traversal != StripTraversal::Preorder && options.traversal != StripTraversal::Postorder)
    throw InvalidInput("unknown strip traversal " + std::to_string(int(options.traversal)));
  if ((options.coder == ConnectivityCoder::Context || options.coder == ConnectivityCoder::TreeFirstCleared) &&
      options.traversal != StripTraversal::Postorder)
    throw InvalidInput(std::string("the ") +
                       (options.coder == ConnectivityCoder::Context ? "context-modelled" : "valence-3 cleared tree-first") +
                       " coder needs the postorder traversal (its contexts and sets come from the subtrees)");
  const detail::StripSequence sequence = detail::strip_sequence(tree, options.traversal);
  const detail::CodedNodes coded = code_nodes(options, sequence, tree, reinsertion);

  detail::ByteWriter w;
  w.byte(kFormatVersion);
  w.byte(uint8_t(options.coder));
  w.byte(uint8_t(options.traversal));
  w.varint(tree.num_vertices);
  w.varint(tree.isolated_vertices);
  w.varint(tree.num_triangles());
  w.varint(tree.num_nodes());
  w.varint(tree.components.size());
  for (const StripTree::Component& c : tree.components) w.varint(uint64_t(c.nodes) << 1 | (c.closed ? 1 : 0));
  w.varint(sequence.splits.size());
  uint32_t previous = 0;
  for (const StripTree::Split& s : sequence.splits) {
    const uint32_t distance = s.target > s.node ? s.target - s.node : s.node - s.target;
    w.varint(s.node - previous);
    w.varint(uint64_t(distance - 1) << 1 | s.side);
    previous = s.node;
  }
  w.varint(coded.bytes.size());
  const std::size_t header_bytes = w.bytes.size();
  w.append(coded.bytes);
  if (sizes) {
    sizes->header_bits = 8 * header_bytes;
    sizes->table_bits = coded.table_bits;
    sizes->payload_bits = coded.payload_bits;
  }
  return std::move(w.bytes);
}


}  // namespace

namespace {

constexpr const char* kCoderNames[] = {"fixed",   "huffman",  "arithmetic",        "tree_first",
                                       "context", "separate", "tree_first_cleared"};
constexpr const char* kTraversalNames[] = {"preorder", "postorder"};
constexpr const char* kTreeCodeNames[] = {"letters", "zaks"};
constexpr const char* kNodeOrderNames[] = {"preorder", "inorder", "postorder", "level_order"};

template <class Enum, std::size_t N>
const char* name_of(Enum e, const char* const (&names)[N]) {
  return std::size_t(e) < N ? names[std::size_t(e)] : "unknown";
}

template <class Enum, std::size_t N>
Enum named(const std::string& name, const char* const (&names)[N], const char* what) {
  std::string choices;
  for (std::size_t i = 0; i < N; ++i) {
    if (name == names[i]) return Enum(i);
    choices += std::string(i == 0 ? "'" : i + 1 == N ? " or '" : ", '") + names[i] + "'";
  }
  throw InvalidInput(std::string(what) + " must be " + choices + ", got '" + name + "'");
}

}  // namespace

const char* connectivity_coder_name(ConnectivityCoder coder) { return name_of(coder, kCoderNames); }
ConnectivityCoder connectivity_coder_named(const std::string& name) {
  return named<ConnectivityCoder>(name, kCoderNames, "coder");
}
const char* strip_traversal_name(StripTraversal traversal) { return name_of(traversal, kTraversalNames); }
StripTraversal strip_traversal_named(const std::string& name) {
  return named<StripTraversal>(name, kTraversalNames, "traversal");
}
const char* strip_tree_code_name(StripTreeCode code) { return name_of(code, kTreeCodeNames); }
StripTreeCode strip_tree_code_named(const std::string& name) {
  return named<StripTreeCode>(name, kTreeCodeNames, "tree code");
}
const char* strip_node_order_name(StripNodeOrder order) { return name_of(order, kNodeOrderNames); }
StripNodeOrder strip_node_order_named(const std::string& name) {
  return named<StripNodeOrder>(name, kNodeOrderNames, "length order");
}

std::vector<uint8_t> write_connectivity_stream(const StripTree& tree, const ConnectivityStreamOptions& options,
                                               ConnectivityStreamSizes* sizes) {
  try {
    validate_strip_tree(tree);
  } catch (const ParseError& e) {
    throw InvalidInput(std::string("cannot write an invalid strip tree: ") + e.what());
  }
  if (options.coder == ConnectivityCoder::TreeFirstCleared)
    throw InvalidInput("the valence-3 clearance coder changes the mesh before coding it: use encode_connectivity");
  return write_valid_tree(tree, options, sizes);
}


DecodedConnectivity decode_connectivity_stream(std::span<const uint8_t> stream, const ConnectivityDecodeOptions& options) {
  detail::ByteReader r(stream);
  const uint8_t version = r.byte("format version");
  if (version != kFormatVersion)
    r.fail("format version", "version " + std::to_string(version) + ", this decoder reads " + std::to_string(kFormatVersion));
  const uint8_t coder = r.byte("coder");
  if (coder > uint8_t(ConnectivityCoder::TreeFirstCleared)) r.fail("coder", "unknown coder " + std::to_string(coder));
  const uint8_t traversal = r.byte("traversal");
  if (traversal > uint8_t(StripTraversal::Postorder)) r.fail("traversal", "unknown traversal " + std::to_string(traversal));
  const bool cleared = coder == uint8_t(ConnectivityCoder::TreeFirstCleared);
  const bool tree_first = coder == uint8_t(ConnectivityCoder::TreeFirst) || cleared;
  const bool context = coder == uint8_t(ConnectivityCoder::Context);
  if ((cleared || context) && traversal != uint8_t(StripTraversal::Postorder))
    r.fail("traversal", std::string(cleared ? "valence-3 cleared" : "context-modelled") + " streams are in postorder");
  detail::StripStreamLayout layout;
  layout.traversal = StripTraversal(traversal);
  const uint64_t vertices = r.varint("vertex count"), isolated = r.varint("isolated vertex count");
  const uint64_t triangles = r.varint("triangle count"), nodes = r.varint("node count");
  if (triangles > options.max_triangles || 3 * triangles > uint64_t(INT32_MAX))
    r.fail("triangle count", std::to_string(triangles) + " triangles, more than the limit of " +
                                 std::to_string(std::min<uint64_t>(options.max_triangles, INT32_MAX / 3)));
  if (nodes == 0 || nodes > triangles) r.fail("node count", std::to_string(nodes) + " nodes for " + std::to_string(triangles) + " triangles");
  const uint64_t components = r.varint("component count");
  if (isolated > vertices) r.fail("isolated vertex count", "more isolated vertices than vertices");
  if (components == 0 || components > nodes) r.fail("component count", std::to_string(components) + " components");
  uint64_t node_sum = 0, closed = 0;
  for (uint64_t i = 0; i < components; ++i) {
    const uint64_t code = r.varint("component");
    if ((code >> 1) == 0 || (code >> 1) > nodes - node_sum)
      r.fail("component", "node counts do not add up to " + std::to_string(nodes));
    layout.components.push_back({uint32_t(code >> 1), (code & 1) != 0});
    node_sum += code >> 1;
    closed += code & 1;
  }
  if (node_sum != nodes) r.fail("component", "node counts add up to " + std::to_string(node_sum) + ", not " + std::to_string(nodes));
  const uint64_t splits = r.varint("split count");
  if (splits > nodes) r.fail("split count", std::to_string(splits) + " splits for " + std::to_string(nodes) + " nodes");
  uint64_t node = 0;
  for (uint64_t i = 0; i < splits; ++i) {
    node += r.varint("split node");
    const uint64_t target = r.varint("split target");
    const uint64_t distance = (target >> 1) + 1;
    if ((i > 0 && layout.splits.back().node >= node) || node >= nodes)
      r.fail("split node", "split nodes must increase and exist");
    const bool pre = layout.traversal == StripTraversal::Preorder;
    if (pre ? distance >= nodes - node : distance > node) r.fail("split target", "names a node outside the tree");
    layout.splits.push_back({uint32_t(node), uint32_t(pre ? node + distance : node - distance), uint8_t(target & 1)});
  }
  // The tree implies the vertex count, and Theorem 4.2 (i) at the roots
  // (t + 1 <= 2n - 2 splits) bounds the triangles.
  const auto n = int64_t(nodes), c = int64_t(components), sp = int64_t(splits);  // all < 2^31
  if (int64_t(vertices) != n + 2 * c - 2 * sp + int64_t(isolated) || vertices > uint64_t(INT32_MAX))
    r.fail("vertex count", std::to_string(vertices) + " vertices do not fit " + std::to_string(nodes) + " nodes, " +
                               std::to_string(components) + " components and " + std::to_string(splits) + " splits");
  if (int64_t(triangles) > 2 * n - c - 2 * sp + int64_t(closed) || triangles < nodes + closed)
    r.fail("triangle count", std::to_string(triangles) + " triangles do not fit " + std::to_string(nodes) + " nodes");
  const uint64_t payload_size = r.varint("payload size");
  if (payload_size != r.remaining())
    r.fail("payload size", std::to_string(payload_size) + " payload bytes announced, " + std::to_string(r.remaining()) + " follow");
  const std::span<const uint8_t> payload = r.bytes(std::size_t(payload_size), "payload");
  // Every node needs payload: at least 1 bit in FIXED and HC (and FIXED a bit
  // per triangle), 3 binary decisions in F&AC (one per triangle and 2 more),
  // 2 in tree first (the child bits; lengths may cost nothing). The
  // context-modelled coder sends nothing for a component's first node (a
  // leaf) and for a split node with one legal length, and at least the left
  // child bit for every other node. The separate streams spend 2 decisions
  // per node on the tree and one per triangle on the lengths, in two range
  // coders whose bounds add up to less than one over the whole payload.
  const bool separate = coder == uint8_t(ConnectivityCoder::Separate);
  const bool arithmetic = coder == uint8_t(ConnectivityCoder::Arithmetic) || tree_first || context || separate;
  const uint64_t symbol_budget = arithmetic ? detail::max_decisions(payload_size) : 8 * payload_size;
  const uint64_t free_nodes = context ? components + splits : 0;
  if ((tree_first ? 2 : arithmetic && !context ? 3 : 1) * (nodes - std::min(nodes, free_nodes)) > symbol_budget ||
      (coder != uint8_t(ConnectivityCoder::Huffman) && !tree_first && !context && triangles - closed > symbol_budget))
    r.fail("node count", std::to_string(nodes) + " nodes and " + std::to_string(triangles) +
                             " triangles cannot fit " + std::to_string(payload_size) + " payload bytes");
  layout.num_nodes = std::size_t(nodes);
  layout.num_triangles = std::size_t(triangles);
  layout.num_vertices = uint32_t(vertices);
  layout.isolated_vertices = uint32_t(isolated);

  // TreeFirstCleared: the tree-first payload's size, the payload, then the re-insertion code.
  std::span<const uint8_t> nodes_payload = payload, reinsertion;
  if (cleared) {
    detail::ByteReader p(payload);
    const uint64_t size = p.varint("tree-first payload size");
    if (size > p.remaining()) p.fail("tree-first payload size", std::to_string(size) + " bytes, " +
                                                                    std::to_string(p.remaining()) + " follow");
    nodes_payload = p.bytes(std::size_t(size), "tree-first payload");
    reinsertion = p.bytes(p.remaining(), "valence-3 re-insertion");
  }
  std::unique_ptr<detail::StripNodeReader> reader;
  switch (ConnectivityCoder(coder)) {
    case ConnectivityCoder::Fixed: reader = detail::fixed_node_reader(payload, layout.traversal); break;
    case ConnectivityCoder::Huffman: reader = detail::huffman_node_reader(payload, layout.traversal); break;
    case ConnectivityCoder::Arithmetic: reader = detail::arithmetic_node_reader(payload, layout.traversal); break;
    case ConnectivityCoder::TreeFirst:
      reader = layout.traversal == StripTraversal::Preorder ? detail::tree_first_preorder_node_reader(payload, layout)
                                                            : detail::tree_first_node_reader(payload, layout);
      break;
    case ConnectivityCoder::Context: reader = detail::context_node_reader(payload, layout); break;
    case ConnectivityCoder::Separate: reader = detail::separate_node_reader(payload, layout); break;
    case ConnectivityCoder::TreeFirstCleared: reader = detail::tree_first_node_reader(nodes_payload, layout, true); break;
  }
  DecodedConnectivity decoded = layout.traversal == StripTraversal::Preorder
                                    ? detail::decode_preorder(layout, *reader, options.progress)
                                    : detail::decode_postorder(layout, *reader, options.progress);
  if (cleared) detail::reinsert_valence_three(decoded, reinsertion, layout.isolated_vertices);
  return decoded;
}

EncodedConnectivity encode_connectivity(MeshView mesh, const ConnectivityEncodeOptions& options) {
  EncodedConnectivity out;
  // The encoder's trees are valid (Theorem 4.2 holds for every mesh it accepts).
  if (options.stream.coder == ConnectivityCoder::TreeFirstCleared) {
    detail::ClearedMeshCode cleared = detail::encode_with_valence_three_clearance(mesh, options.progress);
    out.encoding = std::move(cleared.encoding);
    out.stream = write_valid_tree(out.encoding.tree, options.stream, &out.sizes, cleared.reinsertion);
    return out;
  }
  out.encoding = encode_strip_tree(mesh, options.progress);
  out.stream = write_valid_tree(out.encoding.tree, options.stream, &out.sizes);
  return out;
}

}  // namespace surfvol
