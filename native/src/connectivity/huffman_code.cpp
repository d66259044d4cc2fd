// HC: Huffman coding of the node symbols 4 * length + (b_l b_r)_2 (thesis
// 4.3.2, Table 4.1), one code for the whole stream.
//
// The code is canonical (codewords ordered by length, then symbol), so the
// table only carries the symbols and their code lengths: the number of
// symbols, the gaps between consecutive symbols and each length in 5 bits,
// gaps and count in Elias gamma code (most symbols are small and dense).
// Lengths are limited to 24 bits by halving the counts until the tree fits;
// the decoder resolves codes of up to 11 bits with one table lookup.
// Since FIXED is a prefix code of the same symbols, HC's payload is never
// longer than FIXED's.
#include <algorithm>
#include <queue>

#include "connectivity/bit_io.h"
#include "connectivity/node_coders.h"

namespace surfvol::detail {
namespace {

constexpr int kMaxCodeLength = 24, kFastBits = 11, kLengthBits = 5;

struct SymbolCount {
  uint32_t symbol;
  uint64_t count;
};

// Huffman code lengths for counts (all > 0), limited to kMaxCodeLength.
std::vector<int> code_lengths(std::vector<uint64_t> counts) {
  const std::size_t k = counts.size();
  std::vector<int> lengths(k, 1);
  if (k == 1) return lengths;
  for (;;) {
    // Nodes 0..k-1 are leaves; internal nodes follow. Depth by parent links.
    std::vector<std::size_t> parent(2 * k - 1, 0);
    using Item = std::pair<uint64_t, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    for (std::size_t i = 0; i < k; ++i) heap.push({counts[i], i});
    std::size_t next = k;
    while (heap.size() > 1) {
      const Item a = heap.top();
      heap.pop();
      const Item b = heap.top();
      heap.pop();
      parent[a.second] = parent[b.second] = next;
      heap.push({a.first + b.first, next++});
    }
    std::vector<int> depth(2 * k - 1, 0);
    for (std::size_t i = 2 * k - 2; i-- > 0;) depth[i] = depth[parent[i]] + 1;
    int longest = 0;
    for (std::size_t i = 0; i < k; ++i) longest = std::max(longest, lengths[i] = depth[i]);
    if (longest <= kMaxCodeLength) return lengths;
    for (uint64_t& c : counts) c = (c + 1) / 2;  // flatter distribution, shorter longest code
  }
}

// Canonical code: symbols sorted by (length, symbol) get consecutive codes.
struct CanonicalCode {
  std::vector<uint32_t> symbols;  // by (length, symbol)
  std::vector<int> lengths;       // of symbols[i]
  uint32_t first_code[kMaxCodeLength + 2] = {};
  uint32_t first_index[kMaxCodeLength + 2] = {};
  uint32_t count[kMaxCodeLength + 2] = {};

  // From symbols in increasing order and their lengths; false if the
  // lengths overfill the code space (Kraft sum > 1).
  bool build(const std::vector<uint32_t>& sorted_symbols, const std::vector<int>& sorted_lengths) {
    std::vector<std::size_t> idx(sorted_symbols.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return sorted_lengths[a] < sorted_lengths[b]; });
    for (std::size_t i : idx) {
      symbols.push_back(sorted_symbols[i]);
      lengths.push_back(sorted_lengths[i]);
      ++count[sorted_lengths[i]];
    }
    uint64_t code = 0;
    uint32_t index = 0;
    for (int len = 1; len <= kMaxCodeLength; ++len) {
      first_code[len] = uint32_t(code);
      first_index[len] = index;
      code += count[len];
      index += count[len];
      if (code > (uint64_t(1) << len)) return false;
      code <<= 1;
    }
    return true;
  }
};

class HuffmanNodeReader final : public StripNodeReader {
 public:
  HuffmanNodeReader(std::span<const uint8_t> payload, StripTraversal order) : bits_(payload), order_(order) {
    const uint64_t k = bits_.get_gamma(40);
    if (k == 0 || k > payload.size() * 8) table_error("symbol count");
    std::vector<uint32_t> symbols(k);
    std::vector<int> lengths(k);
    uint64_t symbol = 0;
    for (uint64_t i = 0; i < k; ++i) {
      const uint64_t gap = bits_.get_gamma(40);  // first: symbol + 1, then the gap (>= 1)
      symbol += gap - (i == 0 ? 1 : 0);
      if (gap == 0 || symbol > UINT32_MAX) table_error("symbol");
      symbols[i] = uint32_t(symbol);
      lengths[i] = int(bits_.get(kLengthBits));
      if (lengths[i] < 1 || lengths[i] > kMaxCodeLength) table_error("code length");
      if (bits_.exhausted()) table_error("the table ends early");
    }
    if (!code_.build(symbols, lengths)) table_error("code lengths (more codes than fit)");
    // Fast table: the next kFastBits bits -> symbol index + 1 and length (0: longer code or unused).
    fast_.assign(std::size_t(1) << kFastBits, {0, 0});
    for (std::size_t i = 0; i < code_.symbols.size(); ++i) {
      const int len = code_.lengths[i];
      if (len > kFastBits) break;
      const uint32_t c = code_.first_code[len] + uint32_t(i - code_.first_index[len]);
      const uint32_t lo = c << (kFastBits - len), hi = (c + 1) << (kFastBits - len);
      for (uint32_t x = lo; x < hi; ++x) fast_[x] = {uint32_t(i + 1), uint8_t(len)};
    }
  }

  StripNodeSymbol next(std::size_t index, std::size_t max_length) override {
    const uint32_t window = bits_.peek(kMaxCodeLength);
    const auto& entry = fast_[window >> (kMaxCodeLength - kFastBits)];
    std::size_t symbol_index = 0;
    if (entry.second) {
      symbol_index = entry.first - 1;
      bits_.skip(entry.second);
    } else {
      int len = kFastBits + 1;
      for (; len <= kMaxCodeLength; ++len) {
        const uint32_t c = window >> (kMaxCodeLength - len);
        if (c - code_.first_code[len] < code_.count[len]) {
          symbol_index = code_.first_index[len] + (c - code_.first_code[len]);
          break;
        }
      }
      if (len > kMaxCodeLength) fail_node(order_, index, "no Huffman codeword matches");
      bits_.skip(len);
    }
    if (bits_.exhausted()) fail_node(order_, index, "the Huffman payload ends inside this node");
    const uint32_t symbol = code_.symbols[symbol_index];
    StripNodeSymbol s{symbol >> 2, uint8_t(symbol & 3)};
    if (s.length == 0 || s.length > max_length)
      fail_node(order_, index, "strip length " + std::to_string(s.length) + " outside [1, " + std::to_string(max_length) + "]");
    return s;
  }

 private:
  BitReader bits_;
  StripTraversal order_;
  CanonicalCode code_;
  std::vector<std::pair<uint32_t, uint8_t>> fast_;

  [[noreturn]] void table_error(const char* what) const {
    throw ParseError(std::string("connectivity stream: corrupt Huffman table (") + what + ")");
  }
};

}  // namespace

CodedNodes encode_nodes_huffman(std::span<const uint32_t> lengths, std::span<const uint8_t> children) {
  std::vector<uint32_t> stream(lengths.size());
  for (std::size_t i = 0; i < lengths.size(); ++i) stream[i] = 4 * lengths[i] + children[i];
  std::vector<uint32_t> sorted = stream;
  std::sort(sorted.begin(), sorted.end());
  std::vector<uint32_t> symbols;
  std::vector<uint64_t> counts;
  for (uint32_t x : sorted) {
    if (symbols.empty() || symbols.back() != x) {
      symbols.push_back(x);
      counts.push_back(0);
    }
    ++counts.back();
  }
  const std::vector<int> lens = code_lengths(counts);
  CanonicalCode code;
  code.build(symbols, lens);
  // Codeword per symbol, looked up by binary search over the sorted symbols.
  std::vector<uint32_t> codeword(symbols.size());
  std::vector<int> codeword_length(symbols.size());
  for (std::size_t i = 0; i < code.symbols.size(); ++i) {
    const std::size_t j = std::size_t(std::lower_bound(symbols.begin(), symbols.end(), code.symbols[i]) - symbols.begin());
    codeword[j] = code.first_code[code.lengths[i]] + uint32_t(i - code.first_index[code.lengths[i]]);
    codeword_length[j] = code.lengths[i];
  }
  BitWriter out;
  out.put_gamma(symbols.size());
  for (std::size_t i = 0; i < symbols.size(); ++i) {
    out.put_gamma(i == 0 ? uint64_t(symbols[0]) + 1 : symbols[i] - symbols[i - 1]);
    out.put(uint32_t(lens[i]), kLengthBits);
  }
  CodedNodes coded;
  coded.table_bits = out.bit_count();
  for (uint32_t x : stream) {
    const std::size_t j = std::size_t(std::lower_bound(symbols.begin(), symbols.end(), x) - symbols.begin());
    out.put(codeword[j], codeword_length[j]);
  }
  coded.payload_bits = out.bit_count() - coded.table_bits;
  coded.bytes = out.finish();
  return coded;
}

std::unique_ptr<StripNodeReader> huffman_node_reader(std::span<const uint8_t> payload, StripTraversal order) {
  return std::make_unique<HuffmanNodeReader>(payload, order);
}

}  // namespace surfvol::detail
