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

namespace surfvol {

// Tree-first transmission (thesis 4.3.4, Table 4.3): in postorder, each node
// sends its children code (b_l b_r) and then, instead of its strip length,
// the length's offset in the set of lengths Theorem 4.2 allows there given
// its subtrees: (i) s <= b_l + b_r - 3 (b = 2n - t + 2 - 2 splits of a
// subtree, b_r = 0 at a split; a closed component's root must leave exactly
// 3), (ii) L-nodes odd, R-nodes 1 or even. Leaves, L-nodes above a leaf and
// closed roots have one legal length and cost no length bits.
//
// Strip-lengths-first transmission (4.3.5: the length, then only the child
// bits its parity leaves open) is the FIXED code of connectivity.h, and F&AC
// is its arithmetic-coded form.
struct LegalLengths {
  std::vector<uint32_t> count;   // legal lengths at each node (preorder index), >= 1
  std::vector<uint32_t> offset;  // the node's length's place among them, < count
};

// Throws ParseError for invalid trees.
LegalLengths legal_lengths(const StripTree& tree);

struct TreeFirstSizes {
  std::size_t arithmetic = 0;  // "post": children bits and offsets (truncated unary) through the F&AC coder, bits
  std::size_t huffman = 0;     // "post,H": Huffman code of the pairs (offset, children), payload bits
  std::size_t huffman_table = 0;
  std::size_t one_choice = 0, two_choices = 0;  // nodes whose length costs nothing / one bit
  // "pre": the whole tree first (child bits in preorder), then every length
  // in preorder as its offset in the set known top-down (truncated unary),
  // all through one F&AC coder. With the shape known, every subtree's node
  // and split count is, and (i) at every ancestor y of a node bounds the
  // node's length: the lengths of y's subtree add up to at most
  // 2 n_y - 1 - 2 splits_y, the ones not yet sent are >= 1 each. Plus
  // (ii). The thesis does not say how it finds the sets in preorder; these
  // are the sets these facts give. They know the ancestors' lengths where
  // the postorder sets know the descendants', so neither contains the other.
  std::size_t preorder_arithmetic = 0;
  std::size_t preorder_one_choice = 0;  // nodes whose length costs nothing in "pre"
};

TreeFirstSizes tree_first_sizes(const StripTree& tree);

}  // namespace surfvol

namespace surfvol {

// Valence-3 clearance (thesis 4.3.6). A strip wraps around a vertex, and so
// gives an L-node a length above 1 or an R-node one above 2, only where an
// interior vertex has valence 3 (all its triangles in the strip). Removing
// such vertices first (their 3 triangles become one) lets a tree-first code
// shrink the legal sets to {1} for L-nodes and {1, 2} for R-nodes. The
// decoder then has to put the vertices back: their count, then the cheaper of
// one flag per triangle of the cleared mesh in decoded order (arithmetic
// coded, one adaptive model) and the numbers of the triangles that get a
// vertex (ceil(log2 t) bits each), and a bit for which. One pass: a vertex
// is removed only if its fan is untouched by the pass so far, its interior
// neighbours keep valence >= 3 (boundary ones >= 1) and no triangle on them
// exists yet. Vertices left with valence 3 (also new ones) count as `kept`.
struct ValenceThreeClearance {
  std::vector<int32_t> triangles;   // the cleared mesh, same vertices (removed ones become unused)
  std::size_t removed = 0;          // vertices removed
  std::size_t kept = 0;             // interior valence-3 vertices of the cleared mesh
  StripTreeEncoding encoding;       // of the cleared mesh (encode_strip_tree)
  std::size_t reinsertion_bits = 0; // count, choice and flags or numbers, in bits
};

// Same input requirements as encode_strip_tree.
ValenceThreeClearance clear_valence_three(MeshView mesh);

// tree_first_sizes(tree).arithmetic with the sets of a mesh without
// interior valence-3 vertices ({1} for L-nodes, {1, 2} for R-nodes); throws
// InvalidInput naming the node if the tree has a longer L- or R-node.
std::size_t tree_first_bits_without_valence_three(const StripTree& tree);

}  // namespace surfvol
