// Tables 4.2 and 4.3 on the shared meshes (surfvol/connectivity_streams.h):
// the strip tree and the strip lengths coded as separate streams in every
// traversal, beside the interwoven F&AC symbols of Table 4.1; then
// tree-first transmission with offsets into the legal lengths against
// strip-lengths-first (FIXED / F&AC); then valence-3 clearance (4.3.6)
// before tree-first coding. Bits per vertex. Prints markdown
// tables for docs/connectivity.md. Sizes only (deterministic), no timing.
//
//   bench_separate_streams [MESH.off ...]   (default: ../shared/data/meshes/*.off)
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "surfvol/connectivity.h"
#include "surfvol/connectivity_streams.h"
#include "surfvol/errors.h"
#include "surfvol/mesh.h"

int main(int argc, char** argv) {
  using namespace surfvol;
  std::vector<std::string> paths(argv + 1, argv + argc);
  if (paths.empty()) {
    for (const auto& e : std::filesystem::directory_iterator(std::string(SURFVOL_SHARED_DATA) + "/meshes"))
      if (e.path().extension() == ".off") paths.push_back(e.path().string());
    std::sort(paths.begin(), paths.end());
  }
  std::vector<std::string> table_43, table_436;
  std::printf("| mesh | V | t_pre,1 | t_pre,2 | t_post,2 | s_pre,H | s_pre | s_post | s_in | s_level | best sum | "
              "F&AC interwoven |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& path : paths) {
    const Mesh mesh = read_mesh(path);
    const StripTreeEncoding e = encode_strip_tree(mesh.view());
    const SeparateStreamSizes s = separate_stream_sizes(e.tree);
    ConnectivityStreamSizes interwoven;
    write_connectivity_stream(e.tree, {ConnectivityCoder::Arithmetic, StripTraversal::Preorder}, &interwoven);
    const double v = double(e.tree.num_vertices);
    auto bpv = [&](std::size_t bits) { return double(bits) / v; };
    const std::size_t best_tree = std::min({s.tree_zaks_preorder, s.tree_letters_preorder, s.tree_letters_postorder});
    const std::size_t best_lengths = std::min({s.lengths_huffman_preorder, s.lengths_preorder, s.lengths_postorder,
                                               s.lengths_inorder, s.lengths_level_order});
    std::printf("| %s | %u | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n",
                std::filesystem::path(path).stem().c_str(), e.tree.num_vertices, bpv(s.tree_zaks_preorder),
                bpv(s.tree_letters_preorder), bpv(s.tree_letters_postorder), bpv(s.lengths_huffman_preorder),
                bpv(s.lengths_preorder), bpv(s.lengths_postorder), bpv(s.lengths_inorder), bpv(s.lengths_level_order),
                bpv(best_tree + best_lengths), bpv(interwoven.payload_bits));
    const TreeFirstSizes first = tree_first_sizes(e.tree);
    ConnectivityStreamSizes fixed, lengths_first;
    write_connectivity_stream(e.tree, {ConnectivityCoder::Fixed, StripTraversal::Postorder}, &fixed);
    write_connectivity_stream(e.tree, {ConnectivityCoder::Arithmetic, StripTraversal::Postorder}, &lengths_first);
    char row[512];
    std::snprintf(row, sizeof row, "| %s | %.1f%% | %.1f%% | %.2f | %.2f | %.1f%% | %.2f | %.2f | %.2f |\n",
                  std::filesystem::path(path).stem().c_str(), 100.0 * double(first.one_choice) / double(e.tree.num_nodes()),
                  100.0 * double(first.two_choices) / double(e.tree.num_nodes()), bpv(first.huffman),
                  bpv(first.arithmetic), 100.0 * double(first.preorder_one_choice) / double(e.tree.num_nodes()),
                  bpv(first.preorder_arithmetic), bpv(fixed.payload_bits), bpv(lengths_first.payload_bits));
    table_43.push_back(row);
    const ValenceThreeClearance cleared = clear_valence_three(mesh.view());
    std::string restricted = "n/a";
    try {
      const std::size_t bits = tree_first_bits_without_valence_three(cleared.encoding.tree);
      char cell[128];
      std::snprintf(cell, sizeof cell, "%.3f | %.3f | %.3f", bpv(bits), bpv(cleared.reinsertion_bits),
                    bpv(bits + cleared.reinsertion_bits));
      restricted = cell;
    } catch (const InvalidInput&) {
      restricted = "n/a (a valence-3 vertex is left) | | ";
    }
    std::snprintf(row, sizeof row, "| %s | %zu | %zu | %.3f | %s |\n", std::filesystem::path(path).stem().c_str(),
                  cleared.removed, cleared.kept, bpv(first.arithmetic), restricted.c_str());
    table_436.push_back(row);
  }
  std::printf("\n| mesh | nodes with 1 legal length | with 2 | tree first post,H | tree first post (AC) | "
              "pre: nodes with 1 | tree first pre (AC) | lengths first (FIXED) | lengths first (F&AC) |\n"
              "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& row : table_43) std::printf("%s", row.c_str());
  std::printf("\n| mesh | valence-3 removed | left | tree first | cleared: tree first, restricted sets | "
              "re-insertion | sum |\n|---|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& row : table_436) std::printf("%s", row.c_str());
  return 0;
}
