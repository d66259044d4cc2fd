// The context-modelled coder (ConnectivityCoder::Context, beyond the
// thesis): round trips, its size against tree first and F&AC, the postorder
// restriction, and malicious headers. Fuzzing is in test_connectivity_stream.cpp.
#include <gtest/gtest.h>

#include "connectivity_support.h"
#include "surfvol/connectivity.h"
#include "surfvol/errors.h"

using namespace surfvol;

namespace {

constexpr ConnectivityStreamOptions kContext{ConnectivityCoder::Context, StripTraversal::Postorder};

std::size_t payload_bits(const StripTree& t, ConnectivityCoder coder) {
  ConnectivityStreamSizes sizes;
  write_connectivity_stream(t, {coder, StripTraversal::Postorder}, &sizes);
  return sizes.payload_bits;
}

}  // namespace

TEST(ContextStream, RoundTripOnEverySharedMeshAndSmallerThanTreeFirst) {
  const auto paths = test::shared_mesh_paths();
  ASSERT_EQ(paths.size(), 17u) << "shared meshes missing under " SURFVOL_SHARED_DATA;
  for (const std::string& path : paths) {
    const Mesh& m = test::mesh_at(path);
    const StripTreeEncoding e = encode_strip_tree(m.view());
    ConnectivityStreamSizes sizes;
    const std::vector<uint8_t> stream = write_connectivity_stream(e.tree, kContext, &sizes);
    EXPECT_TRUE(test::same_connectivity(m.view(), e, decode_connectivity_stream(stream))) << path;
    // Measured smaller than tree first (and so than F&AC) on every shared
    // mesh (docs/connectivity.md); asserted only as an ordering.
    EXPECT_LE(sizes.payload_bits, payload_bits(e.tree, ConnectivityCoder::TreeFirst)) << path;
    EXPECT_LE(sizes.payload_bits, payload_bits(e.tree, ConnectivityCoder::Arithmetic)) << path;
    // encode_connectivity writes the same stream.
    ConnectivityEncodeOptions options;
    options.stream = kContext;
    EXPECT_EQ(encode_connectivity(m.view(), options).stream, stream) << path;
  }
}

TEST(ContextStream, RoundTripOnRandomTreesAndSmallMeshes) {
  test::expect_random_trees_round_trip(ConnectivityCoder::Context, 11);
  for (const Mesh& m : {test::mesh_of({0, 1, 2, 0, 3, 1, 1, 3, 2, 0, 2, 3}), test::mesh_of({0, 1, 2}),
                        test::grid_disk(9, 5)}) {
    const StripTreeEncoding e = encode_strip_tree(m.view());
    EXPECT_TRUE(test::same_connectivity(m.view(), e, decode_connectivity_stream(write_connectivity_stream(e.tree, kContext))));
  }
}

TEST(ContextStream, NeedsPostorder) {
  const StripTree tree = encode_strip_tree(test::shared_mesh("eight").view()).tree;
  EXPECT_THROW(write_connectivity_stream(tree, {ConnectivityCoder::Context, StripTraversal::Preorder}), InvalidInput);
  std::vector<uint8_t> stream = write_connectivity_stream(tree, kContext);
  stream[2] = uint8_t(StripTraversal::Preorder);
  EXPECT_NE(test::parse_error(stream).find("context-modelled streams are in postorder"), std::string::npos) << test::parse_error(stream);
}

TEST(ContextStream, CorruptPayloadsAreRejectedAtANode) {
  // A changed byte in the last 200 of the payload: the contexts and the
  // range decoder drift from there, and the decoder names the node where a
  // check fails (a missing submesh, an illegal length, a failed zip, ...).
  const Mesh& m = test::shared_mesh("cow");
  const std::vector<uint8_t> stream = write_connectivity_stream(encode_strip_tree(m.view()).tree, kContext);
  std::size_t rejected = 0, at_node = 0;
  for (std::size_t i = stream.size() - 200; i < stream.size(); i += 7) {
    std::vector<uint8_t> bad = stream;
    bad[i] ^= 0x5a;
    const std::string e = test::parse_error(bad);
    if (e != "accepted") {
      ++rejected;
      at_node += e.find("at node") != std::string::npos;
    }
  }
  EXPECT_GT(rejected, 20u);
  EXPECT_GT(at_node, 15u);
}

TEST(ContextStream, ShortStreamsCannotClaimHugeMeshes) {
  std::vector<uint8_t> s{test::stream_format_version(), uint8_t(ConnectivityCoder::Context), 1};
  auto varint = [&](uint64_t x) {
    for (; x >= 0x80; x >>= 7) s.push_back(uint8_t(x | 0x80));
    s.push_back(uint8_t(x));
  };
  const uint64_t n = 100000000;
  for (uint64_t x : {n + 2, uint64_t(0), n, n, uint64_t(1), n << 1, uint64_t(0), uint64_t(16)}) varint(x);
  s.insert(s.end(), 16, 0);
  EXPECT_NE(test::parse_error(s).find("cannot fit 16 payload bytes"), std::string::npos) << test::parse_error(s);
}

TEST(ContextStream, SvcFileNamesTheCoder) {
  const Mesh& m = test::shared_mesh("turbine");  // genus 11: 22 splits
  SvcOptions options;
  options.stream = kContext;
  EncodedConnectivity e;
  const SvcContents c = read_svc(write_svc(m.view(), options, &e));
  EXPECT_EQ(c.coder, ConnectivityCoder::Context);
  EXPECT_TRUE(test::same_connectivity(m.view(), e.encoding, c.connectivity));
}
