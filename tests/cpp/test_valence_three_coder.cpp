// The coder TreeFirstCleared (valence-3 clearance, thesis 4.3.6): round
// trips with the permutations, its size against the measured parts, and
// damaged re-insertion codes.
#include <gtest/gtest.h>

#include "connectivity_support.h"
#include "surfvol/connectivity.h"
#include "surfvol/connectivity_streams.h"
#include "surfvol/errors.h"

using namespace surfvol;

namespace {

const ConnectivityEncodeOptions kCleared{{ConnectivityCoder::TreeFirstCleared, StripTraversal::Postorder}, {}};

}  // namespace

TEST(ValenceThreeCoder, RoundTripOnEverySharedMesh) {
  const auto paths = test::shared_mesh_paths();
  ASSERT_EQ(paths.size(), 17u) << "shared meshes missing: " << SURFVOL_SHARED_DATA;
  for (const std::string& path : paths) {
    const Mesh& m = test::mesh_at(path);
    const EncodedConnectivity e = encode_connectivity(m.view(), kCleared);
    EXPECT_TRUE(test::same_connectivity(m.view(), e.encoding, decode_connectivity_stream(e.stream))) << path;
    // The payload is the measured parts: the restricted tree-first bits of
    // the cleared mesh, their size, and the re-insertion code.
    const ValenceThreeClearance c = clear_valence_three(m.view());
    const std::size_t tree_bits = tree_first_bits_without_valence_three(c.encoding.tree);
    EXPECT_EQ(e.sizes.payload_bits, 8 * test::varint_bytes(tree_bits / 8) + tree_bits + c.reinsertion_bits) << path;
  }
}

TEST(ValenceThreeCoder, InsertedVerticesComeBack) {
  std::size_t inserted = 0;
  const Mesh m = test::grid_with_inserted_vertices(&inserted);
  const EncodedConnectivity e = encode_connectivity(m.view(), kCleared);
  EXPECT_EQ(e.encoding.tree.isolated_vertices, inserted);  // the cleared mesh's
  const DecodedConnectivity d = decode_connectivity_stream(e.stream);
  EXPECT_EQ(d.triangles.size(), m.triangles.size());
  EXPECT_TRUE(test::same_connectivity(m.view(), e.encoding, d));
}

TEST(ValenceThreeCoder, RefusedOptions) {
  const Mesh m = test::grid_with_inserted_vertices();
  EXPECT_THROW(encode_connectivity(m.view(), {{ConnectivityCoder::TreeFirstCleared, StripTraversal::Preorder}, {}}),
               InvalidInput);
  // It changes the mesh, so it cannot code a given tree.
  EXPECT_THROW(write_connectivity_stream(encode_strip_tree(m.view()).tree, {ConnectivityCoder::TreeFirstCleared}),
               InvalidInput);
  EXPECT_EQ(connectivity_coder_named("tree_first_cleared"), ConnectivityCoder::TreeFirstCleared);
  std::vector<uint8_t> stream = encode_connectivity(m.view(), kCleared).stream;
  stream[2] = uint8_t(StripTraversal::Preorder);
  EXPECT_NE(test::parse_error(stream).find("valence-3 cleared streams are in postorder"), std::string::npos)
      << test::parse_error(stream);
}

TEST(ValenceThreeCoder, DamagedReinsertionCodesAreNamed) {
  const Mesh m = test::grid_with_inserted_vertices();
  const std::vector<uint8_t> good = encode_connectivity(m.view(), kCleared).stream;
  ASSERT_EQ(test::parse_error(good), "accepted");
  // Every flipped bit is refused or still decodes to a manifold.
  std::size_t named = 0;
  test::expect_bit_flips_refused_or_manifold(good, 0, [&](const std::string& e) {
    named += e.find("valence-3 re-insertion") != std::string::npos;
  });
  EXPECT_GT(named, 0u);  // some flips land in the re-insertion code and are reported there
  // Truncated: the re-insertion code ends early.
  const std::vector<uint8_t> cut(good.begin(), good.end() - 1);
  EXPECT_NE(test::parse_error(cut), "accepted");
}
