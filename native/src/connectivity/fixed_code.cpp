// FIXED: the fixed symbol table of thesis 4.3.2 / 4.3.3 for the node
// symbols 4 * length + (b_l b_r)_2.
//
// The length s is written in unary (s - 1 ones, then a zero: s bits, t bits
// for all strips), followed by the child bits that s leaves open. By
// Theorem 4.2 a strip of length 1 can be any of E, R, L, S (two bits), an
// even one only R or S, an odd one > 1 only L or S (one bit each: "S or
// not"); this is the parity observation behind 4.3.5 and the summary's
// Edgebreaker comparison. A tree with n nodes, t triangles and n_1 strips of
// length 1 costs t + n + n_1 <= t + 2n bits: for a planar mesh with v
// vertices (n = v - 2 by Theorem 4.1, t <= 2v - 5) less than 4 bits per
// vertex. Codes that break Theorem 4.2 (ii) cannot even be written.
#include "connectivity/bit_io.h"
#include "connectivity/node_coders.h"

namespace surfvol::detail {
namespace {

class FixedNodeReader final : public StripNodeReader {
 public:
  FixedNodeReader(std::span<const uint8_t> payload, StripTraversal order) : bits_(payload), order_(order) {}

  StripNodeSymbol next(std::size_t index, std::size_t max_length) override {
    const uint64_t ones = bits_.get_unary(max_length == 0 ? 0 : max_length - 1);
    if (ones + 1 > max_length)
      fail_node(order_, index, "strip length above " + std::to_string(max_length) + " (triangles left)");
    StripNodeSymbol s;
    s.length = uint32_t(ones + 1);
    if (s.length == 1)
      s.children = uint8_t(bits_.get(2));
    else if (bits_.get_bit())
      s.children = strip_children::S;
    else
      s.children = s.length % 2 == 0 ? strip_children::R : strip_children::L;
    if (bits_.exhausted()) fail_node(order_, index, "the FIXED payload ends inside this node");
    return s;
  }

 private:
  BitReader bits_;
  StripTraversal order_;
};

}  // namespace

CodedNodes encode_nodes_fixed(std::span<const uint32_t> lengths, std::span<const uint8_t> children) {
  BitWriter out;
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    out.put_ones(lengths[i] - 1);
    out.put_bit(false);
    if (lengths[i] == 1)
      out.put(children[i], 2);
    else
      out.put_bit(children[i] == strip_children::S);
  }
  CodedNodes coded;
  coded.payload_bits = out.bit_count();
  coded.bytes = out.finish();
  return coded;
}

std::unique_ptr<StripNodeReader> fixed_node_reader(std::span<const uint8_t> payload, StripTraversal order) {
  return std::make_unique<FixedNodeReader>(payload, order);
}

}  // namespace surfvol::detail
