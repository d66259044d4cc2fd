// F&AC: the FIXED code (fixed_code.cpp) with adaptive binary arithmetic
// coding of its bits (thesis 4.3.2, Table 4.1: "arithmetic coding ... bit
// model", after Moffat, Neal, Witten 1998).
//
// The thesis does not say which context its bit model uses. Each bit of the
// FIXED bit stream is coded here with an adaptive probability chosen by the
// 8 bits before it (256 models, 11-bit probabilities adapting by 1/32, see
// range_coder.h). Measured on the 17 shared meshes, an 8-bit history gives
// the lowest mean bits per vertex of the histories of 4 to 12 bits, and it
// reproduces the thesis' F&AC value for fandisk (1.98 against 1.95; the
// mesh is the same), where one model per position in the codeword (the
// other natural reading) gives 2.55: the gain of F&AC over HC comes from
// the correlation between consecutive nodes, which the history sees.
#include "connectivity/node_coders.h"
#include "connectivity/range_coder.h"

namespace surfvol::detail {
namespace {

class ArithmeticNodeReader final : public StripNodeReader {
 public:
  ArithmeticNodeReader(std::span<const uint8_t> payload, StripTraversal order) : bits_(payload), order_(order) {}

  StripNodeSymbol next(std::size_t index, std::size_t max_length) override {
    StripNodeSymbol s;
    s.length = 1;
    while (s.length <= max_length && bits_.get()) ++s.length;
    if (s.length > max_length)
      fail_node(order_, index, "strip length above " + std::to_string(max_length) + " (triangles left)");
    if (s.length == 1) {
      const bool left = bits_.get();
      const bool right = bits_.get();
      s.children = uint8_t((left ? strip_children::left_bit : 0) | (right ? strip_children::right_bit : 0));
    } else if (bits_.get()) {
      s.children = strip_children::S;
    } else {
      s.children = s.length % 2 == 0 ? strip_children::R : strip_children::L;
    }
    if (bits_.exhausted()) fail_node(order_, index, "the arithmetic-coded payload ends inside this node");
    return s;
  }

 private:
  HistoryBitReader bits_;
  StripTraversal order_;

};

}  // namespace

CodedNodes encode_nodes_arithmetic(std::span<const uint32_t> lengths, std::span<const uint8_t> children) {
  HistoryBitWriter bits;
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    const uint32_t s = lengths[i];
    for (uint32_t k = 0; k < s; ++k) bits.put(k + 1 < s);  // unary length, as FIXED
    const uint8_t c = children[i];
    if (s == 1) {
      bits.put(c & strip_children::left_bit);
      bits.put(c & strip_children::right_bit);
    } else {
      bits.put(c == strip_children::S);
    }
  }
  return payload_only(bits.finish());
}

std::unique_ptr<StripNodeReader> arithmetic_node_reader(std::span<const uint8_t> payload, StripTraversal order) {
  return std::make_unique<ArithmeticNodeReader>(payload, order);
}

}  // namespace surfvol::detail
