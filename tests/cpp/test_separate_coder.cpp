// The Separate coder (Table 4.2 as a stream): the tree alone (child letters
// in either traversal, or the Zaks sequence in preorder), then the strip
// lengths alone in any of the four orders. Round trips, the sizes against
// separate_stream_sizes, and what it refuses.
#include <gtest/gtest.h>

#include <random>

#include "connectivity_support.h"
#include "surfvol/connectivity.h"
#include "surfvol/connectivity_streams.h"
#include "surfvol/errors.h"

using namespace surfvol;

namespace {

constexpr StripNodeOrder kOrders[] = {StripNodeOrder::Preorder, StripNodeOrder::Inorder, StripNodeOrder::Postorder,
                                      StripNodeOrder::LevelOrder};

struct Variant {
  StripTreeCode tree_code;
  StripTraversal traversal;
};
constexpr Variant kVariants[] = {{StripTreeCode::Letters, StripTraversal::Preorder},
                                 {StripTreeCode::Letters, StripTraversal::Postorder},
                                 {StripTreeCode::Zaks, StripTraversal::Preorder}};

ConnectivityStreamOptions separate(Variant v, StripNodeOrder order) {
  return {ConnectivityCoder::Separate, v.traversal, v.tree_code, order};
}

std::string describe(Variant v, StripNodeOrder order) {
  return std::string(strip_tree_code_name(v.tree_code)) + " " + strip_traversal_name(v.traversal) + ", lengths " +
         strip_node_order_name(order);
}

}  // namespace

TEST(SeparateCoder, RoundTripOnEverySharedMeshInEveryVariantAndOrder) {
  const auto paths = test::shared_mesh_paths();
  ASSERT_EQ(paths.size(), 17u) << "shared meshes missing: " << SURFVOL_SHARED_DATA;
  for (const std::string& path : paths) {
    const Mesh& m = test::mesh_at(path);
    const StripTreeEncoding e = encode_strip_tree(m.view());
    for (Variant v : kVariants)
      for (StripNodeOrder order : kOrders) {
        const std::vector<uint8_t> stream = write_connectivity_stream(e.tree, separate(v, order));
        EXPECT_TRUE(test::same_connectivity(m.view(), e, decode_connectivity_stream(stream)))
            << path << " " << describe(v, order);
      }
  }
}

TEST(SeparateCoder, PayloadIsTheMeasuredStreamsOfTable42) {
  // The payload is a byte of codes, the tree stream's size and the two
  // streams that separate_stream_sizes measures for Table 4.2.
  for (const char* name : {"fandisk", "eight", "rotor"}) {
    const StripTree tree = encode_strip_tree(test::shared_mesh(name).view()).tree;
    const SeparateStreamSizes s = separate_stream_sizes(tree);
    const auto payload = [&](Variant v, StripNodeOrder order) {
      ConnectivityStreamSizes sizes;
      write_connectivity_stream(tree, separate(v, order), &sizes);
      return sizes.payload_bits;
    };
    const auto expected = [](std::size_t tree_bits, std::size_t length_bits) {
      return 8 * (1 + test::varint_bytes(tree_bits / 8)) + tree_bits + length_bits;
    };
    EXPECT_EQ(payload(kVariants[0], StripNodeOrder::Inorder), expected(s.tree_letters_preorder, s.lengths_inorder)) << name;
    EXPECT_EQ(payload(kVariants[1], StripNodeOrder::Postorder), expected(s.tree_letters_postorder, s.lengths_postorder))
        << name;
    EXPECT_EQ(payload(kVariants[2], StripNodeOrder::LevelOrder), expected(s.tree_zaks_preorder, s.lengths_level_order))
        << name;
    EXPECT_EQ(payload(kVariants[2], StripNodeOrder::Preorder), expected(s.tree_zaks_preorder, s.lengths_preorder)) << name;
  }
}

TEST(SeparateCoder, RandomTreesRoundTripInEveryVariantAndOrder) {
  std::mt19937 rng(29);
  for (int i = 0; i < 200; ++i) {
    const StripTree tree = test::random_planar_tree(rng, 1 + rng() % 60, i % 2 == 0);
    std::vector<int32_t> expected;
    try {
      expected = decode_strip_tree(tree, StripTraversal::Postorder).triangles;
    } catch (const ParseError&) {
      continue;  // a double edge: refused by every decoder (expect_random_trees_round_trip)
    }
    for (Variant v : kVariants)
      for (StripNodeOrder order : kOrders) {
        const DecodedConnectivity d = decode_connectivity_stream(write_connectivity_stream(tree, separate(v, order)));
        // Both decoders number vertices and triangles the same way.
        EXPECT_EQ(d.triangles, expected) << "random tree " << i << " " << describe(v, order);
      }
  }
}

TEST(SeparateCoder, RefusedOptions) {
  const StripTree tree = encode_strip_tree(test::shared_mesh("eight").view()).tree;
  // A Zaks sequence is a preorder.
  EXPECT_THROW(write_connectivity_stream(tree, {ConnectivityCoder::Separate, StripTraversal::Postorder,
                                                StripTreeCode::Zaks, StripNodeOrder::Inorder}),
               InvalidInput);
  EXPECT_THROW(connectivity_coder_named("seperate"), InvalidInput);
  EXPECT_THROW(strip_node_order_named("level"), InvalidInput);
  EXPECT_EQ(connectivity_coder_named("separate"), ConnectivityCoder::Separate);
  EXPECT_EQ(strip_tree_code_named("zaks"), StripTreeCode::Zaks);
  EXPECT_EQ(strip_node_order_named("level_order"), StripNodeOrder::LevelOrder);
}

TEST(SeparateCoder, DamagedStreamsNameWhatIsWrong) {
  const StripTree tree = encode_strip_tree(test::shared_mesh("eight").view()).tree;
  const std::vector<uint8_t> good = write_connectivity_stream(
      tree, {ConnectivityCoder::Separate, StripTraversal::Postorder, StripTreeCode::Letters, StripNodeOrder::Inorder});
  ASSERT_EQ(test::parse_error(good), "accepted");
  // The payload starts after its size varint; eight has a short header, so
  // find the codes byte from the end: payload = codes, varint, tree, lengths.
  ConnectivityStreamSizes sizes;
  write_connectivity_stream(tree, {ConnectivityCoder::Separate, StripTraversal::Postorder, StripTreeCode::Letters,
                                   StripNodeOrder::Inorder},
                            &sizes);
  const std::size_t codes_at = good.size() - sizes.payload_bits / 8;
  std::vector<uint8_t> bad = good;
  bad[codes_at] = 0x24;  // tree code 2 does not exist
  EXPECT_NE(test::parse_error(bad).find("unknown tree code or length order"), std::string::npos) << test::parse_error(bad);
  bad = good;
  bad[codes_at] = 0x12;  // Zaks in a postorder stream
  EXPECT_NE(test::parse_error(bad).find("Zaks sequence is in preorder"), std::string::npos) << test::parse_error(bad);
  bad = good;
  bad[codes_at + 1] = 0xff;  // a tree stream of 16383 bytes, longer than the payload
  bad[codes_at + 2] = 0x7f;
  EXPECT_NE(test::parse_error(bad).find("tree stream size"), std::string::npos) << test::parse_error(bad);
  // Every flipped bit of the two streams (after the size varint) is refused
  // at a node or still decodes to a manifold.
  std::size_t streams_at = codes_at + 1;
  while (good[streams_at] & 0x80) ++streams_at;
  test::expect_bit_flips_refused_or_manifold(good, streams_at + 1, [](const std::string& e) {
    EXPECT_NE(e.find("invalid connectivity code at node"), std::string::npos) << e;
  });
}
