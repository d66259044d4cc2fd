// Internal: the three coders of the node symbols 4 * length + (b_l b_r)_2
// (thesis 4.3.2, Table 4.1). Each writes a payload for the nodes in stream
// order and reads it back as a StripNodeReader.
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "connectivity/strip_decoders.h"

namespace surfvol::detail {

struct CodedNodes {
  std::vector<uint8_t> bytes;
  std::size_t table_bits = 0;    // code table inside `bytes` (Huffman)
  std::size_t payload_bits = 0;  // the coded symbols
};

// The output of a table-less byte-oriented coder (the range coders): every
// byte is payload.
inline CodedNodes payload_only(std::vector<uint8_t> bytes) {
  CodedNodes coded;
  coded.payload_bits = 8 * bytes.size();
  coded.bytes = std::move(bytes);
  return coded;
}

CodedNodes encode_nodes_fixed(std::span<const uint32_t> lengths, std::span<const uint8_t> children);
CodedNodes encode_nodes_huffman(std::span<const uint32_t> lengths, std::span<const uint8_t> children);
CodedNodes encode_nodes_arithmetic(std::span<const uint32_t> lengths, std::span<const uint8_t> children);
// Tree first (tree_first_code.cpp): needs the postorder sequence (strip_traversal.h) and the components.
struct StripSequence;
// `no_valence_three`: the sets of valence-3 clearance (4.3.6); throws InvalidInput for a node outside them.
CodedNodes encode_nodes_tree_first(const StripSequence& postorder, const std::vector<StripTree::Component>& components,
                                   bool no_valence_three = false);

// Tree first in preorder (tree_first_code.cpp): the child bits, then the
// offsets in the sets known top-down. `one_choice`: nodes whose length costs nothing.
CodedNodes encode_nodes_tree_first_preorder(const StripSequence& preorder,
                                            const std::vector<StripTree::Component>& components,
                                            std::size_t* one_choice = nullptr);

// Context-modelled (context_code.cpp): the same inputs as tree first.
CodedNodes encode_nodes_context(const StripSequence& postorder, const StripTree& tree);

// Separate tree and length streams (separate_streams.cpp, Table 4.2): the
// sequence in options.traversal, with options.tree_code and length_order.
CodedNodes encode_nodes_separate(const StripSequence& s, const std::vector<StripTree::Component>& components,
                                 const ConnectivityStreamOptions& options);

// Readers over a payload; they throw ParseError naming the node (in
// `order`) when the payload ends early or holds an impossible symbol. The
// payload must outlive the reader.
std::unique_ptr<StripNodeReader> fixed_node_reader(std::span<const uint8_t> payload, StripTraversal order);
std::unique_ptr<StripNodeReader> huffman_node_reader(std::span<const uint8_t> payload, StripTraversal order);
std::unique_ptr<StripNodeReader> arithmetic_node_reader(std::span<const uint8_t> payload, StripTraversal order);
// Postorder only; `layout` (components, splits) must outlive the reader.
// `no_valence_three`: the sets of valence-3 clearance, as the encoder's.
std::unique_ptr<StripNodeReader> tree_first_node_reader(std::span<const uint8_t> payload, const StripStreamLayout& layout,
                                                        bool no_valence_three = false);
std::unique_ptr<StripNodeReader> context_node_reader(std::span<const uint8_t> payload, const StripStreamLayout& layout);
// Preorder; reads and checks the tree when it is made.
std::unique_ptr<StripNodeReader> tree_first_preorder_node_reader(std::span<const uint8_t> payload,
                                                                 const StripStreamLayout& layout);
// Either traversal; reads and checks both streams when it is made.
std::unique_ptr<StripNodeReader> separate_node_reader(std::span<const uint8_t> payload, const StripStreamLayout& layout);

}  // namespace surfvol::detail
