// The context-modelled arithmetic coder (beyond the thesis; coder byte 4,
// postorder only). Like tree first (tree_first_code.cpp) it sends, per node
// in postorder, the child bits and then the length as its offset among the
// lengths Theorem 4.2 leaves legal (truncated unary). But every binary
// decision is coded with a probability mixed from 3 or 4 adaptive models,
// each chosen by something the decoder already knows at that node: the last
// 8 decisions, the waiting subtrees (their number, the length of the child
// subtree's root), the legal set, and above all the partly assembled mesh
// around the gates the strip will be glued to (how many triangles its
// boundary vertices have: where a strip of each candidate length would stop
// zipping). Once the main (mesh) model of a decision has warmed up it codes
// the bit alone (NodeCoder::direct); the mixer only carries the decisions
// of contexts still too young to trust. See docs/connectivity.md, "The
// context-modelled coder".
//
// Nothing is sent where the decoder can tell: a split node (the header
// lists them) is an S-node; with no finished subtree waiting, the node is a
// leaf; with one waiting, it cannot be a non-split S-node; a set with one
// legal length costs nothing.
//
// Encoder and decoder run the same code (NodeCoder below, templated on the
// bit source), and the encoder assembles the mesh as the decoder does
// (ContextNodeWriter), so their contexts cannot drift apart. The decoder
// checks what it relies on (a subtree for every child, a non-empty set, the
// length within the triangles left, a payload that does not end early, a
// gate on the boundary before walking its loop) and names the node
// otherwise; the postorder decoder then checks the rest as for every coder.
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

struct SquashTable {
  int16_t v[4095];  // squash(d) for d in [-2047, 2047]
  SquashTable() {
    for (int d = -2047; d <= 2047; ++d) v[d + 2047] = int16_t(squash(d));
  }
};
const SquashTable kSquash;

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
constexpr int kCounterLimit = 250;
struct RateTable {
  int32_t v[kCounterLimit + 1];  // 2^16 / (n + 1.5)
  RateTable() {
    for (int n = 0; n <= kCounterLimit; ++n) v[n] = (2 << 16) / (2 * n + 3);
  }
};
const RateTable kRate;

struct Counter {
  uint16_t p = 1u << 15;
  uint8_t n = 0;
  int stretch() const { return kStretch.v[p >> 4]; }
  void update(bool bit) {
    const int target = bit ? 65535 : 0;
    p = uint16_t(int(p) + (((target - int(p)) * kRate.v[n]) >> 16));
    n = uint8_t(n + (n < kCounterLimit));  // no branch: young counters in sparse contexts make it unpredictable
  }
};

// The weights that mix the models of one kind of decision (learnt per
// structural context: see ContextModels).
template <int N>
struct Mixer {
  int weights[N];  // 16 fractional bits
  Mixer() { std::fill(weights, weights + N, 65536 / N + 8000); }
};

constexpr int kHistory = 8;
constexpr uint32_t kRunCap = 7, kChildRunCap = 3;

// Everything adaptive; all start at P = 1/2.
struct ContextModels {
  // Child bits: 0..2 left (depth class), 3 right after a left one, 4..6 right alone (depth class).
  // (The runs and triangle counts flattened: run after * 4 + run before;
  // counts before 0, after 0, before 1, after 1 as base-4 digits.)
  Counter child_history[7][1 << kHistory], child_runs[7][(kChildRunCap + 1) * (kChildRunCap + 1)], child_fans[7][256];
  Mixer<3> child_mix[7];
  // Unary offset bits: type, set class, position (capped at 3), then the
  // mesh contexts (see NodeCoder::unary_bit).
  Counter unary_tree[4][3][4][4], unary_fit[4][4][5][5], unary_stop[4][4][5][5], unary_stop2[4][5][5][5][5];
  Mixer<4> unary_mix[4][3][4];
  uint32_t history = 0;
};
// Every coder starts from a copy of this (one memcpy of 29 KiB instead of
// setting 7,188 counters and 55 mixers: a tenth of decoding a 600-triangle mesh).
const ContextModels kInitialModels;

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
    node_ = index;
    if (layout_.starts_component(index)) subtrees_.new_component();
    const bool split = layout_.is_split(index);
    const std::size_t depth = subtrees_.depth();
    uint8_t c = strip_children::S;
    if (!split) {
      c = strip_children::E;
      if (depth > 0) {
        const uint32_t dc = depth_class(depth);
        ChildContext cx(*this);
        const bool left = child_bit(cx, dc, s.children & strip_children::left_bit);
        // A non-split S-node needs two waiting subtrees.
        const bool right = !(left && depth == 1) && child_bit(cx, left ? 3 : 4 + dc, s.children & strip_children::right_bit);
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
    if (count > 1) {
      const UnaryContext u = unary_context(set, set_class(count));
      while (offset + 1 < count && unary_bit(u, set, offset, offset < target)) {
        ++offset;
        if (bits_.failed()) break;  // a run past the input: bounded by the payload
      }
    }
    const uint32_t length = set.length(offset);
    if (bits_.failed()) fail_node(kOrder, index, "the context-coded payload ends inside this node");
    if (length > max_length)
      fail_node(kOrder, index, "strip length " + std::to_string(length) + " above " + std::to_string(max_length) +
                                   " (triangles left)");
    subtrees_.close(length, uint32_t(index));
    return {length, c};
  }

 private:
  Bits& bits_;
  PostorderLayout layout_;
  SubtreeStack subtrees_;
  std::unique_ptr<ContextModels> models_storage_ = std::make_unique<ContextModels>(kInitialModels);  // large: on the heap
  ContextModels& models_ = *models_storage_;
  const StripAssembler* mesh_ = nullptr;
  const std::vector<uint32_t>* first_ = nullptr;

  // The boundary of a waiting subtree on one side of its gate: "after" runs
  // from the gate's end vertex forwards along the loop, "before" from its
  // start vertex backwards. Triangle counts are found lazily, as far as a
  // context asks.
  static constexpr uint32_t kFanCap = 12;
  struct Side {
    int32_t h;            // the next boundary half-edge to look at, -1: none
    const int32_t* link;  // the loop links to follow (forwards or backwards)
    uint32_t known;
    int32_t run;  // run(), once asked (-1: not yet), up to run_cap
    uint32_t run_cap;
    uint8_t fans[kFanCap];  // the first `known` are set
    void start(int32_t first, const int32_t* links) {
      h = first;
      link = links;
      known = 0;
      run = -1;
      run_cap = 0;
    }
  };
  struct GateSides {
    uint32_t root = UINT32_MAX;
    std::size_t node = SIZE_MAX;  // the node being coded when these were made
    Side after, before;
  };
  GateSides cache_[2] = {};
  std::size_t node_ = 0;

  // The sides of the gate of waiting subtree `root`, made once per node.
  GateSides& sides(uint32_t root) {
    for (GateSides& g : cache_)
      if (g.root == root && g.node == node_) return g;
    GateSides& g = cache_[0].node == node_ ? cache_[1] : cache_[0];
    g.root = root;
    g.node = node_;
    const int32_t gate = strip_gate((*first_)[root]);
    // A waiting subtree's gate is on the boundary in every valid stream;
    // the check keeps corrupt ones away from stale loop links.
    const bool valid = mesh_ && mesh_->is_boundary(gate);
    g.after.start(valid ? mesh_->next_boundary(gate) : -1, mesh_ ? mesh_->loop_links(true) : nullptr);
    g.before.start(valid ? gate : -1, mesh_ ? mesh_->loop_links(false) : nullptr);
    return g;
  }
  // Triangles at the i-th vertex of a side: 0..3 for 1, 2, 3, 4+; 4 if unknown.
  uint8_t fan_at(Side& side, uint32_t i) {
    if (i < side.known) return side.fans[i];
    if (i >= kFanCap || side.h < 0) return 4;
    for (; side.known <= i; ++side.known) {
      side.fans[side.known] = fan(side.h);
      side.h = side.link[std::size_t(side.h)];
    }
    return side.fans[i];
  }
  // How many vertices in a row from the gate have >= 3 triangles (capped).
  // (Capped at `cap`; asking again with a larger cap walks on.)
  uint32_t run(Side& side, uint32_t cap = kRunCap) {
    if (side.run < 0 || (uint32_t(side.run) == side.run_cap && side.run_cap < cap)) {
      uint32_t r = side.run < 0 ? 0 : uint32_t(side.run);
      for (uint8_t f; r < cap && (f = fan_at(side, r)) >= 2 && f < 4;) ++r;
      side.run = int32_t(r);
      side.run_cap = cap;
    }
    return std::min<uint32_t>(uint32_t(side.run), cap);
  }
  // Triangles at the start vertex of boundary half-edge h (classes as fan_at).
  uint8_t fan(int32_t h) const { return uint8_t(std::min<uint32_t>(mesh_->fan_size(h) - 1, 3)); }

  // What both child bits of a node ask about the mesh around the gate of
  // the subtree the node would take first (the top one): found once per
  // node, the runs only if a bit is mixed.
  struct ChildContext {
    GateSides& g;
    uint32_t fans;
    int32_t runs = -1;
    explicit ChildContext(NodeCoder& coder) : g(coder.sides(coder.subtrees_.top(0).root)) {
      const auto f = [&](Side& side, uint32_t i) { return uint32_t(std::min<uint8_t>(coder.fan_at(side, i), 3)); };
      fans = f(g.before, 0) << 6 | f(g.after, 0) << 4 | f(g.before, 1) << 2 | f(g.after, 1);
    }
  };
  bool child_bit(ChildContext& cx, uint32_t k, bool value) {
    Counter& fans = models_.child_fans[k][cx.fans];
    if (confident(fans)) return direct(fans, value);
    if (cx.runs < 0)
      cx.runs = int32_t(std::min<uint32_t>(run(cx.g.after, kChildRunCap), kChildRunCap) * (kChildRunCap + 1) +
                        std::min<uint32_t>(run(cx.g.before, kChildRunCap), kChildRunCap));
    Counter* const in[3] = {&models_.child_history[k][models_.history], &models_.child_runs[k][cx.runs], &fans};
    return mix(in, models_.child_mix[k], value);
  }
  // The mesh context of a length, from the decoder's partly assembled mesh
  // (as Draco's valence coder uses the valences): the strip's left side
  // will be zipped to the boundary after the gate of the left submesh (A),
  // its right side to the boundary before the gate of the right one (B; with
  // one submesh both sides lie on it). A vertex the zipping closes ends with
  // its triangles in the submesh plus about 3 of the strip, so on a regular
  // mesh the strip runs along vertices with >= 3 triangles and stops before
  // one with fewer. A strip of length s closes ceil(s/2) - 1 vertices on
  // side A and floor(s/2) on side B; the next vertex on each side is where
  // it stops. Unary bit `offset` (is the offset larger?) asks about the
  // length of that offset: the contexts are the runs of vertices with >= 3
  // triangles against those counts, and the triangle counts at the stop
  // vertices and the ones before them.
  // What the unary bits of one node share: found once per node.
  struct UnaryContext {
    uint8_t type;
    uint32_t sc, rl;
    Side *a, *b;
  };
  UnaryContext unary_context(const LegalSet& set, uint32_t sc) {
    const uint8_t type = set.children;
    const SubtreeEntry& ref = type == strip_children::R ? subtrees_.right() : subtrees_.left();
    const SubtreeEntry& l = subtrees_.left();
    const SubtreeEntry& r = subtrees_.right();
    // (At most two gates per node, so the second call cannot evict the first.)
    Side* const a = &sides(l.nodes ? l.root : r.root).after;
    Side* const b = &sides(r.nodes ? r.root : l.root).before;
    return {type, sc, ref.nodes ? length_class(ref.root_length) : 0, a, b};
  }
  bool unary_bit(const UnaryContext& u, const LegalSet& set, uint32_t offset, bool value) {
    const uint8_t type = u.type;
    const uint32_t position = std::min<uint32_t>(offset, 3), sc = u.sc, rl = u.rl;
    Side& a = *u.a;
    Side& b = *u.b;
    const uint32_t s = set.length(offset), stop_a = (s + 1) / 2 - 1, stop_b = s / 2;
    Counter& stop = models_.unary_stop[type][position][fan_at(a, stop_a)][fan_at(b, stop_b)];
    if (confident(stop)) return direct(stop, value);
    // The fit context only tells runs apart up to 2 beyond the stop vertex:
    // walk no further.
    const uint32_t run_a = run(a, std::min(kRunCap, stop_a + 2)), run_b = run(b, std::min(kRunCap, stop_b + 2));
    const auto fit = [](int64_t d) { return uint32_t(std::clamp<int64_t>(d, -2, 2) + 2); };
    // The vertex before a stop vertex; none (4) for the first one.
    const auto before_stop = [&](Side& side, uint32_t stop) { return stop == 0 ? uint8_t(4) : fan_at(side, stop - 1); };
    Counter* const in[4] = {&models_.unary_tree[type][sc][position][rl],
                            &models_.unary_fit[type][position][fit(int64_t(run_a) - stop_a)][fit(int64_t(run_b) - stop_b)],
                            &stop,
                            &models_.unary_stop2[type][before_stop(a, stop_a)][fan_at(a, stop_a)][before_stop(b, stop_b)]
                                                [fan_at(b, stop_b)]};
    return mix(in, models_.unary_mix[type][sc][position], value);
  }

  // The fast path: once the main model of a decision (triangle counts at
  // the gate for child bits, at the stop vertices for offset bits) has seen
  // kConfidentAfter decisions, it codes the bit alone; the other models are
  // neither looked up nor updated (so their mesh contexts are not walked).
  // Format 1 also required P >= 85 % either way; dropping that (format 2)
  // takes the mixer out of all but the warm-up decisions: decode -14 %
  // instructions on bunny00 for +0.005 bpv (mean payload 1.5449 -> 1.5501).
  // Format 3 trusts the main model after 5 decisions instead of 20: -7.5 %
  // decode instructions on lion-head for +0.011 bpv (1.5502 -> 1.5613).
  static constexpr uint8_t kConfidentAfter = 5;
  static bool confident(const Counter& c) { return c.n >= kConfidentAfter; }
  // Codes with one counter's P(1) (16 bits) as the P(0) of the range coder (11 bits).
  bool direct(Counter& c, bool value) {
    const auto p0 = std::clamp<uint32_t>(uint32_t((65536 - c.p) >> 5), kMinP0, kMaxP0);
    const bool b = bits_.code(p0, value);
    c.update(b);
    models_.history = ((models_.history << 1) | (b ? 1u : 0u)) & ((1u << kHistory) - 1);
    return b;
  }
  // One decision from N counters and their mixer.
  static constexpr int kWeightSkip = 40;  // of 4096
  template <int N>
  bool mix(Counter* const (&in)[N], Mixer<N>& m, bool value) {
    int st[N];
    int64_t dot = 0;
    for (int i = 0; i < N; ++i) {
      st[i] = in[i]->stretch();
      dot += int64_t(m.weights[i]) * st[i];
    }
    const int p1 = kSquash.v[std::clamp<int64_t>(dot >> 16, -2047, 2047) + 2047];
    const auto p0 = std::clamp<uint32_t>(uint32_t((4096 - p1) >> 1), kMinP0, kMaxP0);
    const bool b = bits_.code(p0, value);
    const int err = (b ? 4096 : 0) - p1;
    // A decision predicted within 1 % teaches the weights next to nothing:
    // skip their update.
    if (err > kWeightSkip || err < -kWeightSkip)
      for (int i = 0; i < N; ++i) m.weights[i] += (st[i] * err) >> 10;
    for (int i = 0; i < N; ++i) in[i]->update(b);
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
    return coder_.code(index, {post_.lengths[index], post_.children[index]}, max_length);
  }

  void watch(const StripAssembler& mesh, const std::vector<uint32_t>& node_first) override {
    coder_.watch(mesh, node_first);
  }
  std::vector<uint8_t> finish() { return bits_.rc.finish(); }

 private:
  const StripSequence& post_;
  EncoderBits bits_;
  NodeCoder<EncoderBits> coder_;
};

}  // namespace

CodedNodes encode_nodes_context(const StripSequence& post, const StripTree& tree) {
  const StripStreamLayout layout = stream_layout(tree, post, StripTraversal::Postorder);
  ContextNodeWriter writer(post, layout);
  // The mesh the decoder will see, without its final numbering (a tree with
  // a double edge, which Theorem 4.2 admits, is coded and then refused by
  // the decoder, exactly as with every other coder).
  decode_postorder(layout, writer, {}, false);
  return payload_only(writer.finish());
}

std::unique_ptr<StripNodeReader> context_node_reader(std::span<const uint8_t> payload, const StripStreamLayout& layout) {
  return std::make_unique<ContextNodeReader>(payload, layout);
}

}  // namespace surfvol::detail
