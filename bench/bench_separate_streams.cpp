// Table 4.2 on the shared meshes: the strip tree and the strip lengths coded
// as separate streams in every traversal (surfvol/connectivity_streams.h),
// beside the interwoven F&AC symbols of Table 4.1. Bits per vertex. Prints a
// markdown table for docs/connectivity.md. Sizes only (deterministic), no timing.
//
//   bench_separate_streams [MESH.off ...]   (default: ../shared/data/meshes/*.off)
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "surfvol/connectivity.h"
#include "surfvol/connectivity_streams.h"
#include "surfvol/mesh.h"

int main(int argc, char** argv) {
  using namespace surfvol;
  std::vector<std::string> paths(argv + 1, argv + argc);
  if (paths.empty()) {
    for (const auto& e : std::filesystem::directory_iterator(std::string(SURFVOL_SHARED_DATA) + "/meshes"))
      if (e.path().extension() == ".off") paths.push_back(e.path().string());
    std::sort(paths.begin(), paths.end());
  }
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
  }
  return 0;
}
