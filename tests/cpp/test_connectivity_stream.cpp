// The connectivity stream: coders FIXED, HC, F&AC (thesis 4.3.2, Table
// 4.1) with both traversals, their size claims, and decoding of corrupt
// and malicious streams (fuzz loop).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "connectivity_support.h"
#include "surfvol/connectivity.h"
#include "surfvol/errors.h"

using namespace surfvol;
using test::parse_error;
using test::same_connectivity;

namespace {

constexpr ConnectivityCoder kCoders[] = {ConnectivityCoder::Fixed, ConnectivityCoder::Huffman,
                                         ConnectivityCoder::Arithmetic};
constexpr StripTraversal kTraversals[] = {StripTraversal::Preorder, StripTraversal::Postorder};

std::size_t payload_bits(const StripTree& t, ConnectivityCoder coder, StripTraversal order = StripTraversal::Preorder) {
  ConnectivityStreamSizes sizes;
  write_connectivity_stream(t, {coder, order}, &sizes);
  return sizes.payload_bits;
}

}  // namespace

TEST(ConnectivityStream, RoundTripOnEverySharedMeshForEveryCoderAndDecoder) {
  const auto paths = test::shared_mesh_paths();
  ASSERT_EQ(paths.size(), 17u) << "shared meshes missing: " << SURFVOL_SHARED_DATA;
  for (const std::string& path : paths) {
    const Mesh& m = test::mesh_at(path);
    const StripTreeEncoding e = encode_strip_tree(m.view());
    for (ConnectivityCoder coder : kCoders)
      for (StripTraversal order : kTraversals) {
        const std::vector<uint8_t> stream = write_connectivity_stream(e.tree, {coder, order});
        EXPECT_TRUE(same_connectivity(m.view(), e, decode_connectivity_stream(stream)))
            << path << " " << connectivity_coder_name(coder) << " " << strip_traversal_name(order);
      }
  }
}

TEST(ConnectivityStream, EncodeConnectivityMatchesItsParts) {
  const Mesh& m = test::shared_mesh("eight");
  ConnectivityEncodeOptions options;
  options.stream = {ConnectivityCoder::Huffman, StripTraversal::Preorder};
  const EncodedConnectivity e = encode_connectivity(m.view(), options);
  EXPECT_EQ(e.stream, write_connectivity_stream(e.encoding.tree, options.stream));
  EXPECT_EQ(e.sizes.total_bits(), e.sizes.header_bits + e.sizes.table_bits + e.sizes.payload_bits);
  EXPECT_GT(e.sizes.table_bits, 0u);
  // Header and payload are whole bytes, the table and codes share the payload bytes.
  EXPECT_EQ(e.stream.size(), e.sizes.header_bits / 8 + (e.sizes.table_bits + e.sizes.payload_bits + 7) / 8);
  EXPECT_TRUE(same_connectivity(m.view(), e.encoding, decode_connectivity_stream(e.stream)));
}

TEST(ConnectivityStream, FixedCodeCostsTrianglesPlusNodesPlusUnitStrips) {
  // Section 4.3.3: unary lengths (t bits in all) and the child bits the
  // parity leaves open: 2 for length 1, else 1.
  for (const std::string& path : test::shared_mesh_paths()) {
    const StripTree t = encode_strip_tree(test::mesh_at(path).view()).tree;
    std::size_t expected = 0;
    for (uint32_t s : t.lengths) expected += s + (s == 1 ? 2 : 1);
    for (StripTraversal order : kTraversals) EXPECT_EQ(payload_bits(t, ConnectivityCoder::Fixed, order), expected) << path;
  }
}

TEST(ConnectivityStream, FixedIsBelowFourBitsPerVertexOnPlanarMeshes) {
  // t + n + n_1 <= t + 2n with n = v - 2 and t <= 2v - 5: below 4v - 8.
  int planar = 0;
  for (const std::string& path : test::shared_mesh_paths()) {
    const Mesh& m = test::mesh_at(path);
    const StripTree t = encode_strip_tree(m.view()).tree;
    if (!t.splits.empty() || t.components.size() != 1) continue;
    ++planar;
    EXPECT_LT(payload_bits(t, ConnectivityCoder::Fixed), 4 * m.view().num_vertices() - 8) << path;
  }
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const StripTree t = test::random_planar_tree(rng, 1 + uint32_t(rng() % 500), trial % 2 == 0);
    EXPECT_LT(payload_bits(t, ConnectivityCoder::Fixed), 4 * std::size_t(t.num_vertices) - 8);
  }
  EXPECT_EQ(planar, 7);  // bunny00 camel cow fandisk fandisk_large lion-head mannequin-devil
}

TEST(ConnectivityStream, HuffmanPayloadIsNeverLongerThanFixed) {
  // FIXED is a prefix code of the same symbols, and Huffman's is optimal.
  for (const std::string& path : test::shared_mesh_paths()) {
    const StripTree t = encode_strip_tree(test::mesh_at(path).view()).tree;
    EXPECT_LE(payload_bits(t, ConnectivityCoder::Huffman), payload_bits(t, ConnectivityCoder::Fixed)) << path;
  }
  std::mt19937 rng(4);
  for (int trial = 0; trial < 200; ++trial) {
    const StripTree t = test::random_planar_tree(rng, 1 + uint32_t(rng() % 300), trial % 2 == 0);
    EXPECT_LE(payload_bits(t, ConnectivityCoder::Huffman), payload_bits(t, ConnectivityCoder::Fixed));
  }
}

TEST(ConnectivityStream, ArithmeticBeatsFixedOnEverySharedMesh) {
  // Measured claim of docs/connectivity.md (F&AC < FIXED, and < HC on the
  // larger regular meshes, where consecutive nodes repeat patterns).
  for (const std::string& path : test::shared_mesh_paths()) {
    const StripTree t = encode_strip_tree(test::mesh_at(path).view()).tree;
    EXPECT_LT(payload_bits(t, ConnectivityCoder::Arithmetic), payload_bits(t, ConnectivityCoder::Fixed)) << path;
  }
  for (const char* regular : {"fandisk", "mannequin-devil", "refined_elephant", "camel"}) {
    const StripTree t = encode_strip_tree(test::shared_mesh(regular).view()).tree;
    EXPECT_LT(payload_bits(t, ConnectivityCoder::Arithmetic), payload_bits(t, ConnectivityCoder::Huffman)) << regular;
  }
}

TEST(ConnectivityStream, CorruptHeadersAreReportedWithTheByte) {
  const Mesh& m = test::shared_mesh("cow");
  const std::vector<uint8_t> s = encode_connectivity(m.view()).stream;
  std::vector<uint8_t> bad = s;
  bad[0] = 9;
  EXPECT_NE(parse_error(bad).find("byte 0 (format version): version 9"), std::string::npos) << parse_error(bad);
  bad = s;
  bad[1] = 7;
  EXPECT_NE(parse_error(bad).find("unknown coder 7"), std::string::npos);
  EXPECT_NE(parse_error(std::span(s).first(5)).find("the stream ends"), std::string::npos);
  EXPECT_NE(parse_error(std::span(s).first(s.size() - 1)).find("payload bytes announced"), std::string::npos);
  bad = s;
  bad.push_back(0);
  EXPECT_NE(parse_error(bad).find("payload bytes announced"), std::string::npos);
  EXPECT_EQ(parse_error({}).find("connectivity stream, byte 0"), 0u);
  // The size limit applies before anything is allocated.
  ConnectivityDecodeOptions small;
  small.max_triangles = 1000;
  EXPECT_NE(parse_error(s, small).find("more than the limit of 1000"), std::string::npos);
}

TEST(ConnectivityStream, ShortStreamsCannotClaimHugeMeshes) {
  // Hand-made header: 10^8 nodes and triangles in 16 payload bytes, for
  // every coder: rejected from the header, for F&AC by the decision bound.
  for (ConnectivityCoder coder : {ConnectivityCoder::Fixed, ConnectivityCoder::Huffman, ConnectivityCoder::Arithmetic,
                                  ConnectivityCoder::Separate}) {
    std::vector<uint8_t> s{test::stream_format_version(), uint8_t(coder), 1};
    auto varint = [&](uint64_t x) {
      for (; x >= 0x80; x >>= 7) s.push_back(uint8_t(x | 0x80));
      s.push_back(uint8_t(x));
    };
    const uint64_t n = 100000000;
    varint(n + 2);  // vertices
    varint(0);
    varint(n);      // triangles
    varint(n);      // nodes
    varint(1);
    varint(n << 1);
    varint(0);      // splits
    varint(16);
    s.insert(s.end(), 16, 0);
    EXPECT_NE(parse_error(s).find("cannot fit 16 payload bytes"), std::string::npos) << connectivity_coder_name(coder) << ": " << parse_error(s);
  }
}

TEST(ConnectivityStream, FuzzedStreamsAreRejectedOrDecodeToManifolds) {
  // Mutated streams (bit flips, byte changes, truncation, insertion,
  // deletion) of small meshes of every kind, every coder and traversal:
  // the decoder either throws ParseError or returns an oriented manifold
  // with valid vertex indices. Iterations: SURFVOL_FUZZ_ITERATIONS (default
  // 50000, about a second; a million take about half a minute), seed:
  // SURFVOL_FUZZ_SEED.
  const char* env = std::getenv("SURFVOL_FUZZ_ITERATIONS");
  const long iterations = env ? std::atol(env) : 50000;
  const char* seed_env = std::getenv("SURFVOL_FUZZ_SEED");  // vary for new mutations; fixed by default
  const unsigned seed = seed_env ? unsigned(std::atol(seed_env)) : 12345u;
  std::vector<Mesh> meshes{test::shared_mesh("eight"), test::grid_disk(6, 7), test::shared_mesh("rotor"),
                           test::mesh_of({0, 1, 2, 0, 3, 1, 1, 3, 2, 0, 2, 3})};
  std::vector<std::vector<uint8_t>> streams;
  for (const Mesh& m : meshes) {
    for (ConnectivityCoder coder : kCoders)
      for (StripTraversal order : kTraversals)
        streams.push_back(write_connectivity_stream(encode_strip_tree(m.view()).tree, {coder, order}));
    for (ConnectivityCoder coder : {ConnectivityCoder::TreeFirst, ConnectivityCoder::Context})
      streams.push_back(write_connectivity_stream(encode_strip_tree(m.view()).tree, {coder, StripTraversal::Postorder}));
    streams.push_back(write_connectivity_stream(encode_strip_tree(m.view()).tree,
                                                {ConnectivityCoder::TreeFirst, StripTraversal::Preorder}));
    streams.push_back(write_connectivity_stream(encode_strip_tree(m.view()).tree,
                                                {ConnectivityCoder::Separate, StripTraversal::Preorder,
                                                 StripTreeCode::Zaks, StripNodeOrder::Inorder}));
    streams.push_back(write_connectivity_stream(encode_strip_tree(m.view()).tree,
                                                {ConnectivityCoder::Separate, StripTraversal::Postorder,
                                                 StripTreeCode::Letters, StripNodeOrder::LevelOrder}));
  }
  streams.push_back(encode_connectivity(test::grid_with_inserted_vertices().view(),
                                        {{ConnectivityCoder::TreeFirstCleared, StripTraversal::Postorder}, {}})
                        .stream);
  std::mt19937 rng(seed);
  long rejected = 0, accepted = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < iterations; ++i) {
    std::vector<uint8_t> s = streams[std::size_t(i) % streams.size()];
    const int mutations = 1 + int(rng() % 3);
    for (int k = 0; k < mutations && !s.empty(); ++k) {
      const std::size_t at = rng() % s.size();
      switch (rng() % 6) {
        case 0: case 1: s[at] ^= uint8_t(1u << (rng() % 8)); break;
        case 2: s[at] = uint8_t(rng()); break;
        case 3: s.resize(at); break;
        case 4: s.insert(s.begin() + std::ptrdiff_t(at), uint8_t(rng())); break;
        case 5: s.erase(s.begin() + std::ptrdiff_t(at)); break;
      }
    }
    try {
      const DecodedConnectivity d = decode_connectivity_stream(s);
      ++accepted;
      const test::Topology top = test::topology(d.triangles, d.num_vertices);
      ASSERT_TRUE(top.manifold) << "iteration " << i;
      for (int32_t v : d.triangles) ASSERT_TRUE(v >= 0 && std::size_t(v) < d.num_vertices);
    } catch (const ParseError&) {
      ++rejected;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("[ fuzz     ] %ld streams: %ld rejected, %ld decoded to manifolds, %.1f s\n", iterations, rejected, accepted, seconds);
  EXPECT_GT(rejected, iterations / 2);
}

TEST(SvcFile, RoundTripWithQuantizedPositions) {
  const Mesh& m = test::shared_mesh("elk");  // coordinates span about -100 .. 100
  for (int bits : {8, 16, 24}) {
    SvcOptions options;
    options.position_bits = bits;
    EncodedConnectivity e;
    const std::vector<uint8_t> file = write_svc(m.view(), options, &e);
    const SvcContents c = read_svc(file);
    EXPECT_TRUE(same_connectivity(m.view(), e.encoding, c.connectivity));
    EXPECT_EQ(c.position_bits, bits);
    ASSERT_EQ(c.positions.size(), m.positions.size());
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      lo[i % 3] = std::min(lo[i % 3], m.positions[i]);
      hi[i % 3] = std::max(hi[i % 3], m.positions[i]);
    }
    for (std::size_t i = 0; i < e.encoding.vertex_order.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        const double bound = (hi[k] - lo[k]) / (2.0 * double((1u << bits) - 1)) * (1 + 1e-9);
        ASSERT_NEAR(c.positions[3 * i + k], m.positions[3 * std::size_t(e.encoding.vertex_order[i]) + k], bound);
      }
  }
}

TEST(SvcFile, ConnectivityOnlyAndEveryCoder) {
  const Mesh& m = test::shared_mesh("eight");
  for (ConnectivityCoder coder : kCoders) {
    SvcOptions options;
    options.position_bits = 0;
    options.stream.coder = coder;
    EncodedConnectivity e;
    const SvcContents c = read_svc(write_svc(m.view(), options, &e));
    EXPECT_TRUE(c.positions.empty());
    EXPECT_EQ(c.coder, coder);
    EXPECT_TRUE(same_connectivity(m.view(), e.encoding, c.connectivity));
  }
}

TEST(SvcFile, DamageIsDetected) {
  const std::vector<uint8_t> file = write_svc(test::shared_mesh("rotor").view());
  auto error = [](const std::vector<uint8_t>& bytes) {
    try {
      read_svc(bytes);
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  for (std::size_t at : {std::size_t(5), file.size() / 2, file.size() - 1}) {
    std::vector<uint8_t> bad = file;
    bad[at] ^= 0x10;
    EXPECT_NE(error(bad).find("checksum mismatch"), std::string::npos) << at;
  }
  EXPECT_NE(error(std::vector<uint8_t>(file.begin(), file.end() - 7)).find("checksum mismatch"), std::string::npos);
  std::vector<uint8_t> text(file);
  text[0] = 'O';
  EXPECT_NE(error(text).find("not a .svc file"), std::string::npos);
  EXPECT_NE(error({}).find("not a .svc file"), std::string::npos);
}

TEST(SvcFile, FilesOnDisk) {
  const std::string path = ::testing::TempDir() + "surfvol_test.svc";
  const std::vector<uint8_t> file = write_svc(test::shared_mesh("cow").view());
  save_svc(path, file);
  EXPECT_EQ(load_file(path), file);
  EXPECT_THROW(load_file(path + ".missing"), ParseError);
  EXPECT_THROW(save_svc("/nonexistent-dir/x.svc", file), ParseError);
}

TEST(ConnectivityStream, ProgressAndCancellation) {
  const Mesh big = test::grid_disk(300, 300);  // 180,000 triangles, about 90,000 nodes
  std::vector<double> seen;
  ConnectivityEncodeOptions options;
  options.progress = [&](double f) {
    seen.push_back(f);
    return true;
  };
  const EncodedConnectivity e = encode_connectivity(big.view(), options);
  ASSERT_GE(seen.size(), 2u);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_GT(seen.front(), 0.0);
  EXPECT_EQ(seen.back(), 1.0);
  options.progress = [](double) { return false; };
  EXPECT_THROW(encode_connectivity(big.view(), options), Cancelled);
  for (StripTraversal order : kTraversals) {
    const std::vector<uint8_t> stream = write_connectivity_stream(e.encoding.tree, {ConnectivityCoder::Fixed, order});
    ConnectivityDecodeOptions decode;
    int calls = 0;
    decode.progress = [&](double f) {
      EXPECT_TRUE(f > 0 && f <= 1);
      ++calls;
      return true;
    };
    EXPECT_TRUE(same_connectivity(big.view(), e.encoding, decode_connectivity_stream(stream, decode)));
    EXPECT_GE(calls, 1);
    decode.progress = [](double) { return false; };
    EXPECT_THROW(decode_connectivity_stream(stream, decode), Cancelled);
  }
}

TEST(ConnectivityStream, InvalidTreesAndOptionsAreRefusedWhenWriting) {
  StripTree t = encode_strip_tree(test::shared_mesh("cow").view()).tree;
  t.lengths[0] += 1000;  // far beyond Theorem 4.2 (i)
  try {
    write_connectivity_stream(t);
    ADD_FAILURE() << "written";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("node 0 (preorder)"), std::string::npos) << e.what();
  }
  SvcOptions bad;
  bad.position_bits = 32;
  EXPECT_THROW(write_svc(test::shared_mesh("cow").view(), bad), InvalidInput);
}

TEST(ConnectivityStream, ConcurrentCallsAreIndependent) {
  // No shared state: encoding and decoding on several threads at once give
  // the single-threaded results.
  std::vector<const Mesh*> meshes{&test::shared_mesh("cow"), &test::shared_mesh("eight"), &test::shared_mesh("knot2"),
                                  &test::shared_mesh("fandisk")};
  std::vector<std::vector<uint8_t>> expected;
  for (const Mesh* m : meshes) expected.push_back(encode_connectivity(m->view()).stream);
  std::vector<std::thread> threads;
  std::vector<int> ok(meshes.size() * 4, 0);
  for (std::size_t i = 0; i < ok.size(); ++i)
    threads.emplace_back([&, i] {
      const std::size_t k = i % meshes.size();
      const EncodedConnectivity e = encode_connectivity(meshes[k]->view());
      const DecodedConnectivity d = decode_connectivity_stream(e.stream);
      ok[i] = e.stream == expected[k] && d.triangles.size() == meshes[k]->triangles.size();
    });
  for (std::thread& t : threads) t.join();
  for (int v : ok) EXPECT_TRUE(v);
}
