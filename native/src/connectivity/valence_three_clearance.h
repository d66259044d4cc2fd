// Internal: the coder TreeFirstCleared (valence-3 clearance, thesis 4.3.6):
// tree first with the sets of a mesh without interior valence-3 vertices,
// on the cleared mesh, followed by the code that puts the removed vertices
// back (valence_three_clearance.cpp).
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "surfvol/connectivity.h"

namespace surfvol::detail {

struct ClearedMeshCode {
  // encoding.tree: the cleared mesh's tree (the removed vertices are among
  // its isolated ones); the permutations are those of the decoded mesh after
  // re-insertion, against the input mesh.
  StripTreeEncoding encoding;
  std::vector<uint8_t> reinsertion;  // which decoded triangles get a vertex back
};

ClearedMeshCode encode_with_valence_three_clearance(MeshView mesh, const ProgressCallback& progress);

// Splits every triangle of `d` the re-insertion code flags into 3 around the
// next unused vertex (the first of the `isolated_vertices` numbered last).
// Throws ParseError naming what is wrong.
void reinsert_valence_three(DecodedConnectivity& d, std::span<const uint8_t> bytes, uint32_t isolated_vertices);

}  // namespace surfvol::detail
