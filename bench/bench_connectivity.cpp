// Connectivity coding and stripification (thesis Chapter 4) beside Google
// Draco 1.5.5 (Edgebreaker, valence traversal, connectivity bytes only) and
// meshoptimizer 0.18 (index codec, stripify), on the shared meshes, in one
// run. Prints markdown tables for docs/connectivity.md. Not a test.
//
//   bench_connectivity [--repeat N] [--context-only] [MESH.off ...]   (default: ../shared/data/meshes/*.off)
//
// --context-only: only the context-modelled coder (payload bpv, encode and
// decode speed, and a hash of the stream, to see that a faster build writes
// the same bytes); for profiling and for comparing builds.
//
// Times are CPU time of this process (the machine is shared), best of N runs.
#include <draco/compression/config/compression_shared.h>
#include <draco/compression/config/encoder_options.h>
#include <draco/compression/decode.h>
#include <draco/compression/mesh/mesh_edgebreaker_encoder.h>
#include <draco/core/encoder_buffer.h>
#include <draco/mesh/mesh.h>
#include <meshoptimizer.h>
#include <sys/utsname.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "surfvol/connectivity.h"
#include "surfvol/errors.h"

namespace {

using namespace surfvol;

double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

template <class F>
double best_of(int repeat, F&& f) {
  double best = 1e300;
  for (int i = 0; i < repeat; ++i) {
    const double t0 = cpu_seconds();
    f();
    best = std::min(best, cpu_seconds() - t0);
  }
  return best;
}

// Draco's Edgebreaker with the byte count of its connectivity section: the
// encoder writes header, connectivity, then attributes into one buffer.
class ConnectivityCountingEncoder : public draco::MeshEdgebreakerEncoder {
 public:
  std::size_t connectivity_bytes = 0;

 protected:
  draco::Status EncodeConnectivity() override {
    const std::size_t before = buffer()->size();
    draco::Status s = draco::MeshEdgebreakerEncoder::EncodeConnectivity();
    connectivity_bytes = buffer()->size() - before;
    return s;
  }
};

std::unique_ptr<draco::Mesh> draco_mesh(const Mesh& m) {
  auto mesh = std::make_unique<draco::Mesh>();
  const std::size_t n = m.positions.size() / 3, t = m.triangles.size() / 3;
  mesh->set_num_points(uint32_t(n));
  draco::GeometryAttribute position;
  position.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, sizeof(float) * 3, 0);
  const int id = mesh->AddAttribute(position, true, uint32_t(n));
  for (std::size_t v = 0; v < n; ++v) {
    const float p[3] = {float(m.positions[3 * v]), float(m.positions[3 * v + 1]), float(m.positions[3 * v + 2])};
    mesh->attribute(id)->SetAttributeValue(draco::AttributeValueIndex(uint32_t(v)), p);
  }
  for (std::size_t f = 0; f < t; ++f)
    mesh->AddFace({draco::PointIndex(uint32_t(m.triangles[3 * f])), draco::PointIndex(uint32_t(m.triangles[3 * f + 1])),
                   draco::PointIndex(uint32_t(m.triangles[3 * f + 2]))});
  return mesh;
}

struct DracoResult {
  std::size_t connectivity_bytes = 0, total_bytes = 0;
  double encode_s = 0, decode_s = 0;
};

DracoResult run_draco(const Mesh& m, int repeat) {
  const auto mesh = draco_mesh(m);
  draco::EncoderOptions options = draco::EncoderOptions::CreateDefaultOptions();
  options.SetGlobalInt("edgebreaker_method", draco::MESH_EDGEBREAKER_VALENCE_ENCODING);
  options.SetSpeed(0, 0);
  options.SetAttributeInt(0, "quantization_bits", 14);
  DracoResult r;
  draco::EncoderBuffer buffer;
  r.encode_s = best_of(repeat, [&] {
    ConnectivityCountingEncoder encoder;
    encoder.SetMesh(*mesh);
    buffer.Clear();
    if (!encoder.Encode(options, &buffer).ok()) throw std::runtime_error("draco encode failed");
    r.connectivity_bytes = encoder.connectivity_bytes;
  });
  r.total_bytes = buffer.size();
  r.decode_s = best_of(repeat, [&] {
    draco::DecoderBuffer in;
    in.Init(buffer.data(), buffer.size());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&in);
    if (!decoded.ok() || decoded.value()->num_faces() != mesh->num_faces()) throw std::runtime_error("draco decode failed");
  });
  return r;
}

struct MeshoptResult {
  std::size_t index_codec_bytes = 0, strip_restart = 0, strip_degenerate = 0;
};

MeshoptResult run_meshopt(const Mesh& m) {
  const std::size_t n = m.positions.size() / 3, count = m.triangles.size();
  std::vector<unsigned int> indices(m.triangles.begin(), m.triangles.end()), cache(count);
  MeshoptResult r;
  // The index codec, after its recommended vertex cache optimisation.
  meshopt_optimizeVertexCache(cache.data(), indices.data(), count, n);
  meshopt_encodeIndexVersion(1);
  std::vector<unsigned char> codec(meshopt_encodeIndexBufferBound(count, n));
  r.index_codec_bytes = meshopt_encodeIndexBuffer(codec.data(), codec.size(), cache.data(), count);
  // Stripify after the strip-oriented cache optimisation, as documented.
  meshopt_optimizeVertexCacheStrip(cache.data(), indices.data(), count, n);
  std::vector<unsigned int> strip(meshopt_stripifyBound(count));
  r.strip_restart = meshopt_stripify(strip.data(), cache.data(), count, n, ~0u);
  std::size_t restarts = 0;
  for (std::size_t i = 0; i < r.strip_restart; ++i) restarts += strip[i] == ~0u;
  r.strip_restart -= restarts;  // vertices sent, as counted for our strips
  r.strip_degenerate = meshopt_stripify(strip.data(), cache.data(), count, n, 0);
  return r;
}

std::string machine() {
  utsname u{};
  uname(&u);
  std::string cpu = "unknown CPU";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d", std::localtime(&now));
  return std::string(date) + ", " + cpu + " (" + std::to_string(std::thread::hardware_concurrency()) + " cores), " +
         u.sysname + " " + u.release;
}

// FNV-1a of a stream: equal hashes across builds mean the same bytes.
uint64_t stream_hash(const std::vector<uint8_t>& bytes) {
  uint64_t h = 14695981039346656037ull;
  for (const uint8_t b : bytes) h = (h ^ b) * 1099511628211ull;
  return h;
}

int run_context_only(const std::vector<std::string>& paths, int repeat) {
  std::printf("| mesh | T | context payload bpv | enc M tri/s | dec M tri/s | stream hash |\n|---|---:|---:|---:|---:|---|\n");
  ConnectivityEncodeOptions options;
  options.stream = {ConnectivityCoder::Context, StripTraversal::Postorder};
  double slowest = 1e300;
  for (const std::string& path : paths) {
    const Mesh m = read_mesh(path);
    const MeshView view = m.view();
    const double v = double(view.num_vertices()), t = double(view.num_triangles());
    EncodedConnectivity context;
    const double encode_s = best_of(repeat, [&] { context = encode_connectivity(view, options); });
    ConnectivityStreamSizes sizes;
    write_connectivity_stream(context.encoding.tree, options.stream, &sizes);
    DecodedConnectivity d;
    const double decode_s = best_of(repeat, [&] { d = decode_connectivity_stream(context.stream); });
    if (d.triangles.size() != view.triangles.size()) throw Error("context round trip failed: " + path);
    slowest = std::min(slowest, t / decode_s / 1e6);
    std::printf("| %s | %zu | %.4f | %.1f | %.1f | %016llx |\n", std::filesystem::path(path).stem().string().c_str(),
                view.num_triangles(), double(sizes.payload_bits) / v, t / encode_s / 1e6, t / decode_s / 1e6,
                (unsigned long long)stream_hash(context.stream));
  }
  std::printf("\nSlowest context decode: %.1f M tri/s.\n", slowest);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 5;
  bool context_only = false;
  std::vector<std::string> paths;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--context-only") context_only = true;
    else paths.push_back(a);
  }
  if (paths.empty()) {
    for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(SURFVOL_SHARED_DATA) / "meshes"))
      if (e.path().extension() == ".off") paths.push_back(e.path().string());
    std::sort(paths.begin(), paths.end());
  }
  std::printf("Measured %s, best of %d runs (CPU time).\n\n", machine().c_str(), repeat);
  if (context_only) return run_context_only(paths, repeat);
  std::printf("| mesh | V | T | splits | FIXED | HC | F&AC | tree first | context | best stream | Draco valence | "
              "meshopt codec | encode M tri/s | decode M tri/s | context enc / dec M tri/s | Draco enc / dec M tri/s |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  int payload_wins = 0, stream_wins = 0, meshes = 0;
  struct StripRow {
    std::string name;
    std::size_t t, ours_greedy, ours_optimal, strips, swaps, meshopt_restart, meshopt_degenerate, ours_joined;
    double greedy_ms, optimal_ms;
  };
  std::vector<StripRow> strip_rows;
  for (const std::string& path : paths) {
    const Mesh m = read_mesh(path);
    const MeshView view = m.view();
    const double v = double(view.num_vertices()), t = double(view.num_triangles());
    // Encoding as a caller does it: encode_connectivity, F&AC, postorder.
    EncodedConnectivity encoded;
    const double encode_s = best_of(repeat, [&] { encoded = encode_connectivity(view); });
    const StripTreeEncoding& e = encoded.encoding;
    const std::vector<uint8_t>& stream = encoded.stream;
    double payload[5], best_stream = 1e300;
    for (int c = 0; c < 5; ++c) {
      ConnectivityStreamSizes sizes;
      const std::vector<uint8_t> s = write_connectivity_stream(e.tree, {ConnectivityCoder(c), StripTraversal::Postorder}, &sizes);
      payload[c] = double(sizes.payload_bits) / v;
      best_stream = std::min(best_stream, 8.0 * double(s.size()) / v);
    }
    DecodedConnectivity d;
    const double decode_s = best_of(repeat, [&] { d = decode_connectivity_stream(stream); });
    if (d.triangles.size() != view.triangles.size()) throw Error("round trip failed: " + path);
    // The context-modelled coder, the same way (it assembles the mesh while encoding).
    ConnectivityEncodeOptions context_options;
    context_options.stream = {ConnectivityCoder::Context, StripTraversal::Postorder};
    EncodedConnectivity context;
    const double context_encode_s = best_of(repeat, [&] { context = encode_connectivity(view, context_options); });
    DecodedConnectivity dc;
    const double context_decode_s = best_of(repeat, [&] { dc = decode_connectivity_stream(context.stream); });
    if (dc.triangles != d.triangles) throw Error("context round trip failed: " + path);
    const DracoResult draco = run_draco(m, repeat);
    const MeshoptResult meshopt = run_meshopt(m);
    const std::string name = std::filesystem::path(path).stem().string();
    const double draco_bpv = 8.0 * double(draco.connectivity_bytes) / v;
    ++meshes;
    payload_wins += *std::min_element(payload, payload + 5) <= draco_bpv;
    stream_wins += best_stream <= draco_bpv;
    std::printf("| %s | %zu | %zu | %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.1f | %.1f | %.1f / %.1f | "
                "%.1f / %.1f |\n",
                name.c_str(), view.num_vertices(), view.num_triangles(), e.tree.splits.size(), payload[0], payload[1],
                payload[2], payload[3], payload[4], best_stream, draco_bpv, 8.0 * double(meshopt.index_codec_bytes) / v,
                t / encode_s / 1e6, t / decode_s / 1e6, t / context_encode_s / 1e6, t / context_decode_s / 1e6,
                t / draco.encode_s / 1e6, t / draco.decode_s / 1e6);
    Stripification greedy, optimal;
    const double greedy_s = best_of(repeat, [&] { greedy = stripify(view, e, StripExtension::Greedy); });
    const double optimal_s = best_of(repeat, [&] { optimal = stripify(view, e, StripExtension::Optimal); });
    strip_rows.push_back({name, view.num_triangles(), greedy.cost, optimal.cost, optimal.strips, optimal.swaps,
                          meshopt.strip_restart, meshopt.strip_degenerate, join_strips(optimal).size(),
                          1e3 * greedy_s, 1e3 * optimal_s});
  }
  std::printf("\nBest payload <= Draco valence on %d of %d meshes, best whole stream on %d of %d.\n", payload_wins, meshes,
              stream_wins, meshes);
  std::printf("\nStripification: vertices sent and saving against 3 per triangle.\n\n");
  std::printf("| mesh | T | greedy (4.4) | optimal | strips | swaps | meshopt restart | meshopt degenerate | ours joined | ms greedy / optimal |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const StripRow& r : strip_rows) {
    auto pct = [&](std::size_t cost) { return 100.0 * (1.0 - double(cost) / double(3 * r.t)); };
    std::printf("| %s | %zu | %zu (%.1f%%) | %zu (%.1f%%) | %zu | %zu | %zu (%.1f%%) | %zu (%.1f%%) | %zu (%.1f%%) | %.2f / %.2f |\n",
                r.name.c_str(), r.t, r.ours_greedy, pct(r.ours_greedy), r.ours_optimal, pct(r.ours_optimal), r.strips,
                r.swaps, r.meshopt_restart, pct(r.meshopt_restart), r.meshopt_degenerate, pct(r.meshopt_degenerate),
                r.ours_joined, pct(r.ours_joined), r.greedy_ms, r.optimal_ms);
  }
  return 0;
}
