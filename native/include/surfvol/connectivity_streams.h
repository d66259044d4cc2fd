// The strip tree's shape and its strip lengths as separate streams (thesis
// 4.3.1, 4.3.3, Table 4.2), for comparison with the interwoven symbols of
// connectivity.h (Table 4.1).
//
// The tree is sent as a Zaks sequence (the "1-alphabet": preorder of the
// completed binary tree, 1 for a node, 0 for a missing child) or as the two
// child bits (b_l b_r) of every node (the "2-alphabet" L, R, S, E) in pre-
// or postorder. The strip lengths are sent in pre-, in-, post- or level
// order, each in unary (s − 1 ones and a zero) through the adaptive binary
// arithmetic coder of F&AC (the same range coder and 8-bit history
// contexts), or Huffman coded (preorder). Given the tree, any traversal of
// the lengths can be undone, which is why the inorder works here and not
// for the tree itself. Splits (handles and holes) travel in the stream
// header as in connectivity.h and are not counted.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "surfvol/connectivity.h"

namespace surfvol {

enum class StripNodeOrder : uint8_t { Preorder, Inorder, Postorder, LevelOrder };

// The nodes of `tree` (given in preorder) in `order`, as preorder indices,
// component after component (level order: breadth first, left child before
// right). Throws ParseError for invalid trees (validate_strip_tree).
std::vector<uint32_t> strip_node_order(const StripTree& tree, StripNodeOrder order);

// Sizes in bits of every separate stream of Table 4.2.
struct SeparateStreamSizes {
  // The tree. Raw: Zaks 2n + components bits, letters 2n bits.
  std::size_t tree_zaks_preorder = 0;       // t_pre,1 (arithmetic coded)
  std::size_t tree_letters_preorder = 0;    // t_pre,2
  std::size_t tree_letters_postorder = 0;   // t_post,2
  // The strip lengths. Raw unary: t bits (triangles of the tree).
  std::size_t lengths_huffman_preorder = 0;  // s_pre,H: the Huffman payload (table not counted, as in the thesis)
  std::size_t lengths_huffman_table = 0;     //          its code table
  std::size_t lengths_preorder = 0;          // s_pre (unary, arithmetic coded)
  std::size_t lengths_inorder = 0;           // s_in
  std::size_t lengths_postorder = 0;         // s_post
  std::size_t lengths_level_order = 0;       // s_level
  // Uncoded sizes, for reference.
  std::size_t raw_zaks = 0, raw_letters = 0, raw_unary_lengths = 0;
};

// Codes every stream (each one is a complete arithmetic-coded byte stream
// and measured as such, 8 bits per byte). Throws ParseError for invalid trees.
SeparateStreamSizes separate_stream_sizes(const StripTree& tree);

}  // namespace surfvol
