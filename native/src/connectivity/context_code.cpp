// The context-modelled arithmetic coder (beyond the thesis; coder byte 4,
// postorder only). Like tree first (tree_first_code.cpp) it sends, per node
// in postorder, the child bits and then the length as its offset among the
// lengths Theorem 4.2 leaves legal, but every decision is coded with an
// adaptive model chosen by what the decoder already knows at that node,
// instead of by the last 8 bits:
//
// - Child bits. Nothing is sent where the decoder can tell: a split node
//   (the header lists them) is an S-node; with no finished subtree waiting,
//   the node is a leaf; with one waiting, the node cannot be a non-split
//   S-node. Otherwise the contexts are the number of waiting subtrees and
//   the type and length class of the last two (the top one is the node just
//   before this one).
// - Length. A set with one legal length costs nothing (leaves, L-nodes above
//   a leaf, closed roots). Otherwise the length is predicted by the root of
//   the child subtree (the strips of one zig-zag region have similar
//   lengths), and the coder sends whether the offset is the prediction's,
//   then the direction, then the distance in unary, with contexts from the
//   node type, the predictor's length class, the size of the legal set, and
//   the position in the unary code.
//
// Encoder and decoder run the same code (NodeCoder below, templated on the
// bit source), so their contexts cannot drift apart. The decoder checks
// what it relies on (a subtree for every child, a non-empty set, the length
// within the triangles left, a payload that does not end early) and names
// the node otherwise; the postorder decoder then checks the rest as for
// every coder.
#include "connectivity/legal_sets.h"
#include "connectivity/node_coders.h"
#include "connectivity/range_coder.h"
#include "connectivity/strip_assembler.h"
#include "connectivity/strip_traversal.h"
#include "surfvol/errors.h"

namespace surfvol::detail {
namespace {

constexpr StripTraversal kOrder = StripTraversal::Postorder;

inline uint32_t length_class(uint32_t s) { return s >= 4 ? 3 : s - 1; }  // 1, 2, 3, 4+
inline uint32_t depth_class(std::size_t d) { return d >= 3 ? 2 : uint32_t(d - 1); }  // 1, 2, 3+
inline uint32_t set_class(uint32_t count) { return count == 2 ? 0 : count <= 4 ? 1 : 2; }

// Logistic mixing in integers (as in PAQ-family coders), so that every
// build decodes every stream: probabilities have 12 bits, the logistic
// domain ("stretch") 8 fractional bits in [-2047, 2047].
int squash(int d) {
  static constexpr int t[33] = {1,    2,    3,    6,    10,   16,   27,   45,   73,   120,  194,
                                310,  488,  747,  1101, 1546, 2047, 2549, 2994, 3348, 3607, 3785,
                                3901, 3975, 4022, 4050, 4068, 4079, 4085, 4089, 4092, 4093, 4094};
  if (d > 2047) return 4095;
  if (d < -2047) return 1;
  const int w = d & 127, i = (d >> 7) + 16;
  return (t[i] * (128 - w) + t[i + 1] * w + 64) >> 7;
}

struct StretchTable {
  int16_t v[4096];
  StretchTable() {
    int next = 0;
    for (int x = -2047; x <= 2047; ++x)
      for (const int p = squash(x); next <= p; ++next) v[next] = int16_t(x);
    for (; next < 4096; ++next) v[next] = 2047;
  }
};
const StretchTable kStretch;

// An adaptive P(1) that learns fast at first (rate 1/(n + 1.5)) and then
// at 1/kLimit.
struct Counter {
  uint16_t p = 1u << 15;
  uint8_t n = 0;
  int stretch() const { return kStretch.v[p >> 4]; }
  void update(bool bit) {
    static constexpr int kLimit = 250;
    const int target = bit ? 65535 : 0;
    p = uint16_t(p + (target - int(p)) * 2 / (2 * n + 3));
    if (n < kLimit) ++n;
  }
};

// The models of one kind of decision: inputs from three contexts (the
// last 8 decisions with the structural context, the structural context
// alone, the structural context with the previous node's offset), mixed
// with weights learnt per structural context.
template <int N>
struct Mixer {
  int weights[N];  // 16 fractional bits
  Mixer() { std::fill(weights, weights + N, 65536 / N + 8000); }
};

constexpr int kHistory = 8;
constexpr uint32_t kRunCap = 7;

// Everything adaptive; all start at P = 1/2.
struct ContextModels {
  // Child bits: 0..2 left (depth class), 3 right after a left one, 4..6 right alone (depth class).
  Counter child_history[7][1 << kHistory], child_tree[7][4][4][4], child_prev[7][8],
      child_runs[7][kRunCap + 1][kRunCap + 1], child_fans[7][4][4][4][4];
  Mixer<5> child_mix[7];
  // Unary offset bits: type, set class, position (capped at 3), then the
  // mesh runs (see NodeCoder::runs).
  Counter unary_history[4][3][4][1 << kHistory], unary_tree[4][3][4][4], unary_fit[4][4][5][5],
      unary_runs[4][3][kRunCap + 1][kRunCap + 1], unary_stop[4][4][5][5], unary_stop2[4][5][5][5][5];
  Mixer<6> unary_mix[4][3][4];
  uint32_t history = 0;
};

// Codes one node at a time. Bits: `bool code(BitModel&, bool bit)` returns
// the bit (the encoder's, or the decoded one); `bool failed()` is true once
// a decoder's input ran out.
template <class Bits>
class NodeCoder {
 public:
  NodeCoder(Bits& bits, const std::vector<StripTree::Component>& components, const std::vector<StripTree::Split>& splits)
      : bits_(bits), layout_(components, splits) {}
  void watch(const StripAssembler& mesh, const std::vector<uint32_t>& node_first) {
    mesh_ = &mesh;
    first_ = &node_first;
  }

  // Node `index` in postorder. The encoder passes the true symbol; the
  // decoder passes anything and gets the decoded one (or a ParseError).
  StripNodeSymbol code(std::size_t index, StripNodeSymbol s, std::size_t max_length) {
    if (layout_.starts_component(index)) subtrees_.new_component();
    const bool split = layout_.is_split(index);
    const std::size_t depth = subtrees_.depth();
    uint8_t c = strip_children::S;
    if (!split) {
      c = strip_children::E;
      if (depth > 0) {
        const uint32_t dc = depth_class(depth);
        const bool left = child_bit(dc, depth, s.children & strip_children::left_bit);
        // A non-split S-node needs two waiting subtrees.
        const bool right = !(left && depth == 1) && child_bit(left ? 3 : 4 + dc, depth, s.children & strip_children::right_bit);
        c = uint8_t((left ? strip_children::left_bit : 0) | (right ? strip_children::right_bit : 0));
      }
    }
    LegalSet set;
    if (!subtrees_.open(c, split, layout_.closed_root(index), set))
      fail_node(kOrder, index, "a child bit names a submesh that was not decoded");
    const uint32_t count = set.count();
    if (count == 0) fail_node(kOrder, index, "no strip length is legal here (Theorem 4.2 (i))");
    // The offset in truncated unary (no end mark after the last legal length).
    const uint32_t target = count > 1 ? set.offset(s.length) : 0;  // the encoder's; ignored when decoding
    uint32_t offset = 0;
    if (count > 1) runs();
    while (offset + 1 < count && unary_bit(set, set_class(count), offset, offset < target)) {
      ++offset;
      if (bits_.failed()) break;  // a run past the input: bounded by the payload
    }
    const uint32_t length = set.length(offset);
    if (bits_.failed()) fail_node(kOrder, index, "the context-coded payload ends inside this node");
    if (length > max_length)
      fail_node(kOrder, index, "strip length " + std::to_string(length) + " above " + std::to_string(max_length) +
                                   " (triangles left)");
    subtrees_.close(length, uint32_t(index));
    previous_offset_ = std::min<uint32_t>(offset, 7);
    return {length, c};
  }

 private:
  Bits& bits_;
  PostorderLayout layout_;
  SubtreeStack subtrees_;
  std::unique_ptr<ContextModels> models_storage_ = std::make_unique<ContextModels>();  // large: on the heap
  ContextModels& models_ = *models_storage_;
  uint32_t previous_offset_ = 0;
  const StripAssembler* mesh_ = nullptr;
  const std::vector<uint32_t>* first_ = nullptr;
  uint32_t run_a_ = 0, run_b_ = 0;
  static constexpr uint32_t kFanCap = 12;
  uint8_t fans_a_[kFanCap] = {}, fans_b_[kFanCap] = {};

  bool child_bit(uint32_t k, std::size_t depth, bool value) {
    const SubtreeEntry& top = subtrees_.top(0);
    const uint8_t second = depth > 1 ? subtrees_.top(1).root_children : 0;
    uint32_t ra = 0, rb = 0;
    runs_at(top.root, top.root, ra, rb);
    uint8_t f[4] = {0, 0, 0, 0};
    if (mesh_) {
      const int32_t gate = strip_gate((*first_)[top.root]);
      if (mesh_->is_boundary(gate)) {
        const int32_t after = mesh_->next_boundary(gate), before = mesh_->prev_boundary(gate);
        f[0] = fan(gate);
        f[1] = fan(after);
        f[2] = fan(before);
        f[3] = fan(mesh_->next_boundary(after));
      }
    }
    Counter* const in[5] = {&models_.child_history[k][models_.history],
                            &models_.child_tree[k][top.root_children][length_class(top.root_length)][second],
                            &models_.child_prev[k][previous_offset_], &models_.child_runs[k][ra][rb],
                            &models_.child_fans[k][f[0]][f[1]][f[2]][f[3]]};
    return mix(in, models_.child_mix[k], value);
  }
  // Unary bit `offset` (is the offset larger?) of a node with legal set `set`.
  bool unary_bit(const LegalSet& set, uint32_t sc, uint32_t offset, bool value) {
    const uint8_t type = set.children;
    const uint32_t position = std::min<uint32_t>(offset, 3);
    const SubtreeEntry& ref = type == strip_children::R ? subtrees_.right() : subtrees_.left();
    const uint32_t rl = ref.nodes ? length_class(ref.root_length) : 0;
    // How the runs fit a strip of this offset's length: its left side
    // closes ceil(s/2) - 1 vertices, its right side floor(s/2).
    const uint32_t s = set.length(offset);
    const auto fit = [](int64_t d) { return uint32_t(std::clamp<int64_t>(d, -2, 2) + 2); };
    Counter* const in[6] = {&models_.unary_history[type][sc][position][models_.history],
                            &models_.unary_tree[type][sc][position][rl],
                            &models_.unary_fit[type][position][fit(int64_t(run_a_) - (s + 1) / 2 + 1)]
                                              [fit(int64_t(run_b_) - s / 2)],
                            &models_.unary_runs[type][sc][run_a_][run_b_],
                            &models_.unary_stop[type][position][fan_class(fans_a_, (s + 1) / 2 - 1)]
                                               [fan_class(fans_b_, s / 2)],
                            &models_.unary_stop2[type][fan_class(fans_a_, (s + 1) / 2 - 2)][fan_class(fans_a_, (s + 1) / 2 - 1)]
                                                [fan_class(fans_b_, s / 2 - 1)][fan_class(fans_b_, s / 2)]};
    return mix(in, models_.unary_mix[type][sc][position], value);
  }

  // The mesh context (the decoder's partly assembled mesh, as Draco's
  // valence coder uses the valences): the strip's two sides will be zipped
  // to the boundaries of its submeshes, the side after the gate of the left
  // one (A) and the side before the gate of the right one (B; for one
  // submesh both sides lie on it). A vertex the zipping closes ends with its
  // triangles in the submesh plus about 3 of the strip, so on a regular
  // mesh the strip runs along boundary vertices that already have >= 3
  // triangles and stops before one with fewer. run_a_, run_b_: how many
  // boundary vertices in a row have >= 3 triangles (capped), from the gates.
  void runs() {
    run_a_ = run_b_ = 0;
    std::fill(fans_a_, fans_a_ + kFanCap, uint8_t(4));
    std::fill(fans_b_, fans_b_ + kFanCap, uint8_t(4));
    const SubtreeEntry& l = subtrees_.left();
    const SubtreeEntry& r = subtrees_.right();
    if (!l.nodes && !r.nodes) return;
    const uint32_t a = l.nodes ? l.root : r.root, b = r.nodes ? r.root : l.root;
    runs_at(a, b, run_a_, run_b_);
    const int32_t gate_a = strip_gate((*first_)[a]), gate_b = strip_gate((*first_)[b]);
    if (mesh_->is_boundary(gate_a)) {
      int32_t h = mesh_->next_boundary(gate_a);
      for (uint32_t i = 0; i < kFanCap; ++i, h = mesh_->next_boundary(h)) fans_a_[i] = fan(h);
    }
    if (mesh_->is_boundary(gate_b)) {
      int32_t h = gate_b;
      for (uint32_t i = 0; i < kFanCap; ++i, h = mesh_->prev_boundary(h)) fans_b_[i] = fan(h);
    }
  }
  static uint32_t fan_class(const uint8_t* fans, uint32_t i) { return i < kFanCap ? fans[i] : 4; }
  // Triangles at the start vertex of boundary half-edge h, 0..3 for 1, 2, 3, 4+.
  uint8_t fan(int32_t h) const {
    const std::span<const int32_t> twin = mesh_->twins();
    auto before = [](int32_t c) { return c % 3 == 0 ? c + 2 : c - 1; };
    uint8_t n = 0;
    for (int32_t c = twin[std::size_t(before(h))]; c >= 0 && n < 3; c = twin[std::size_t(before(c))]) ++n;
    return n;
  }
  void runs_at(uint32_t a, uint32_t b, uint32_t& run_a, uint32_t& run_b) const {
    run_a = run_b = 0;
    if (!mesh_) return;
    const int32_t gate_a = strip_gate((*first_)[a]), gate_b = strip_gate((*first_)[b]);
    // A waiting subtree's gate is on the boundary in every valid stream;
    // the check keeps corrupt ones away from stale loop links.
    if (mesh_->is_boundary(gate_a))
      for (int32_t h = mesh_->next_boundary(gate_a); run_a < kRunCap && three_triangles(h); h = mesh_->next_boundary(h))
        ++run_a;
    if (mesh_->is_boundary(gate_b))
      for (int32_t h = gate_b; run_b < kRunCap && three_triangles(h); h = mesh_->prev_boundary(h)) ++run_b;
  }
  // Whether the start vertex of boundary half-edge h has >= 3 triangles:
  // turn twice around it (corner after c: twin of the edge before c).
  bool three_triangles(int32_t h) const {
    const std::span<const int32_t> twin = mesh_->twins();
    auto before = [](int32_t c) { return c % 3 == 0 ? c + 2 : c - 1; };
    const int32_t c = twin[std::size_t(before(h))];
    return c >= 0 && twin[std::size_t(before(c))] >= 0;
  }

  // One decision from N counters and their mixer.
  template <int N>
  bool mix(Counter* const (&in)[N], Mixer<N>& m, bool value) {
    int st[N];
    int64_t dot = 0;
    for (int i = 0; i < N; ++i) {
      st[i] = in[i]->stretch();
      dot += int64_t(m.weights[i]) * st[i];
    }
    const int p1 = squash(int(std::clamp<int64_t>(dot >> 16, -2047, 2047)));
    const auto p0 = std::clamp<uint32_t>(uint32_t((4096 - p1) >> 1), kMinP0, kMaxP0);
    const bool b = bits_.code(p0, value);
    const int err = (b ? 4096 : 0) - p1;
    for (int i = 0; i < N; ++i) {
      m.weights[i] += (st[i] * err) >> 10;
      in[i]->update(b);
    }
    models_.history = ((models_.history << 1) | (b ? 1u : 0u)) & ((1u << kHistory) - 1);
    return b;
  }
};

struct EncoderBits {
  RangeEncoder rc;
  bool code(uint32_t p0, bool bit) {
    rc.encode_with(p0, bit);
    return bit;
  }
  bool failed() const { return false; }
};

struct DecoderBits {
  RangeDecoder rc;
  bool code(uint32_t p0, bool) { return rc.decode_with(p0); }
  bool failed() const { return rc.exhausted(); }
};

class ContextNodeReader final : public StripNodeReader {
 public:
  ContextNodeReader(std::span<const uint8_t> payload, const StripStreamLayout& layout)
      : bits_{RangeDecoder(payload)}, coder_(bits_, layout.components, layout.splits) {}

  StripNodeSymbol next(std::size_t index, std::size_t max_length) override { return coder_.code(index, {}, max_length); }
  void watch(const StripAssembler& mesh, const std::vector<uint32_t>& node_first) override {
    coder_.watch(mesh, node_first);
  }

 private:
  DecoderBits bits_;
  NodeCoder<DecoderBits> coder_;
};

// The encoder's side: hands the postorder decoder the true symbols and codes
// them, so that the contexts see the same partly assembled mesh.
class ContextNodeWriter final : public StripNodeReader {
 public:
  ContextNodeWriter(const StripSequence& post, const StripStreamLayout& layout)
      : post_(post), coder_(bits_, layout.components, layout.splits) {}

  StripNodeSymbol next(std::size_t index, std::size_t max_length) override {
    ++coded_;
    return coder_.code(index, {post_.lengths[index], post_.children[index]}, max_length);
  }
  std::size_t coded() const { return coded_; }
  void watch(const StripAssembler& mesh, const std::vector<uint32_t>& node_first) override {
    coder_.watch(mesh, node_first);
  }
  std::vector<uint8_t> finish() { return bits_.rc.finish(); }

 private:
  const StripSequence& post_;
  std::size_t coded_ = 0;
  EncoderBits bits_;
  NodeCoder<EncoderBits> coder_;
};

}  // namespace

CodedNodes encode_nodes_context(const StripSequence& post, const StripTree& tree) {
  StripStreamLayout layout;
  layout.traversal = StripTraversal::Postorder;
  layout.components = tree.components;
  layout.splits = post.splits;
  layout.num_nodes = tree.num_nodes();
  layout.num_triangles = tree.num_triangles();
  layout.num_vertices = tree.num_vertices;
  layout.isolated_vertices = tree.isolated_vertices;
  ContextNodeWriter writer(post, layout);
  try {
    decode_postorder(layout, writer, {});  // the mesh the decoder will see; the result is not needed
  } catch (const ParseError& e) {
    // Theorem 4.2 admits trees with double edges (docs/connectivity.md),
    // found only once all nodes are assembled: the stream is complete, and
    // its decoder refuses it exactly as every other coder's.
    if (writer.coded() != post.lengths.size())
      throw InvalidInput(std::string("cannot code this strip tree with contexts: ") + e.what());
  }
  CodedNodes coded;
  coded.bytes = writer.finish();
  coded.payload_bits = 8 * coded.bytes.size();
  return coded;
}

std::unique_ptr<StripNodeReader> context_node_reader(std::span<const uint8_t> payload, const StripStreamLayout& layout) {
  return std::make_unique<ContextNodeReader>(payload, layout);
}

}  // namespace surfvol::detail
