// surfvol conn encode|decode|strips: the connectivity codec of thesis
// Chapter 4 from the shell.
#include <iostream>

#include "cli_common.h"
#include "surfvol/connectivity.h"
#include "surfvol/mesh.h"

namespace surfvol::cli {
namespace {

int run_conn_encode(Args args) {
  const bool as_json = args.flag("--json");
  SvcOptions options;
  if (const auto c = args.choice("--coder", {"fixed", "huffman", "arithmetic", "tree_first", "context", "separate",
                                          "tree_first_cleared"}))
    options.stream.coder = connectivity_coder_named(*c);
  if (const auto c = args.choice("--tree-code", {"letters", "zaks"})) options.stream.tree_code = strip_tree_code_named(*c);
  if (const auto o = args.choice("--length-order", {"preorder", "inorder", "postorder", "level_order"}))
    options.stream.length_order = strip_node_order_named(*o);
  if (const auto t = args.choice("--traversal", {"preorder", "postorder"}))
    options.stream.traversal = strip_traversal_named(*t);
  if (const auto b = args.integer("--position-bits", 0)) {
    if (*b > 31) throw UsageError("--position-bits must be a whole number in 0..31, got '" + std::to_string(*b) + "'");
    options.position_bits = *b;
  }
  const std::string input = args.positional("input mesh");
  const std::string output = args.positional("output .svc file");
  args.finish();
  options.progress = progress_bar();
  double t_read = 0;
  const Mesh mesh = read_input_mesh(input, t_read);
  auto t0 = Clock::now();
  EncodedConnectivity e;
  const std::vector<uint8_t> file = write_svc(mesh.view(), options, &e);
  const double t_encode = seconds_since(t0);
  t0 = Clock::now();
  save_svc(output, file);
  const double t_write = seconds_since(t0);
  const double v = double(mesh.view().num_vertices());
  const std::size_t connectivity_bits = 8 * e.stream.size();
  json out = {{"command", "conn encode"},
              {"input", input},
              {"output", output},
              {"vertices", mesh.view().num_vertices()},
              {"triangles", mesh.view().num_triangles()},
              {"components", e.encoding.tree.components.size()},
              {"nodes", e.encoding.tree.num_nodes()},
              {"splits", e.encoding.tree.splits.size()},
              {"coder", connectivity_coder_name(options.stream.coder)},
              {"traversal", strip_traversal_name(options.stream.traversal)},
              {"position_bits", options.position_bits},
              {"bits",
               {{"header", e.sizes.header_bits},
                {"table", e.sizes.table_bits},
                {"payload", e.sizes.payload_bits},
                {"connectivity", connectivity_bits},
                {"file", 8 * file.size()}}},
              {"bits_per_vertex",
               {{"payload", double(e.sizes.payload_bits) / v},
                {"connectivity", double(connectivity_bits) / v},
                {"file", 8.0 * double(file.size()) / v}}},
              {"seconds", {{"read", t_read}, {"encode", t_encode}, {"write", t_write}}}};
  if (options.stream.coder == ConnectivityCoder::Separate) {
    out["tree_code"] = strip_tree_code_name(options.stream.tree_code);
    out["length_order"] = strip_node_order_name(options.stream.length_order);
  }
  if (as_json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << input << ": " << out["vertices"] << " vertices, " << out["triangles"] << " triangles -> " << output
              << " (" << file.size() << " bytes)\n  connectivity " << out["bits_per_vertex"]["connectivity"]
              << " bits per vertex (" << out["coder"].get<std::string>() << ", " << out["nodes"] << " strips, "
              << out["splits"] << " splits), encoded in " << t_encode << " s\n";
  }
  return 0;
}

int run_conn_decode(Args args) {
  const bool as_json = args.flag("--json");
  const std::string input = args.positional("input .svc file");
  const std::string output = args.positional("output .ply file");
  args.finish();
  auto t0 = Clock::now();
  const std::vector<uint8_t> file = load_file(input);
  SvcContents c = read_svc(file);
  const double t_decode = seconds_since(t0);
  if (c.positions.empty()) c.positions.assign(3 * c.connectivity.num_vertices, 0.0);
  t0 = Clock::now();
  write_ply(output, {c.positions, c.connectivity.triangles}, {});
  const double t_write = seconds_since(t0);
  json out = {{"command", "conn decode"},
              {"input", input},
              {"output", output},
              {"vertices", c.connectivity.num_vertices},
              {"triangles", c.connectivity.triangles.size() / 3},
              {"coder", connectivity_coder_name(c.coder)},
              {"traversal", strip_traversal_name(c.traversal)},
              {"position_bits", c.position_bits},
              {"seconds", {{"decode", t_decode}, {"write", t_write}}}};
  if (as_json)
    std::cout << out.dump(2) << "\n";
  else
    std::cout << input << ": " << out["vertices"] << " vertices, " << out["triangles"] << " triangles decoded in "
              << t_decode << " s -> " << output << "\n";
  return 0;
}

int run_conn_strips(Args args) {
  const bool as_json = args.flag("--json");
  StripExtension extension = StripExtension::Optimal;
  if (const auto e = args.choice("--extension", {"greedy", "optimal"}))
    extension = *e == "greedy" ? StripExtension::Greedy : StripExtension::Optimal;
  const std::string input = args.positional("input mesh");
  args.finish();
  const Mesh mesh = read_mesh(input);
  auto t0 = Clock::now();
  const Stripification s = stripify(mesh.view(), extension, progress_bar());
  const double t_strips = seconds_since(t0);
  const std::size_t t = mesh.view().num_triangles();
  json out = {{"command", "conn strips"},
              {"input", input},
              {"extension", extension == StripExtension::Greedy ? "greedy" : "optimal"},
              {"triangles", t},
              {"strips", s.strips},
              {"swaps", s.swaps},
              {"cost", s.cost},
              {"saving", 1.0 - double(s.cost) / double(3 * t)},
              {"restart_indices", s.indices.size()},
              {"joined_indices", join_strips(s).size()},
              {"seconds", t_strips}};
  if (as_json)
    std::cout << out.dump(2) << "\n";
  else
    std::cout << input << ": " << t << " triangles in " << s.strips << " strips with " << s.swaps << " swaps, "
              << s.cost << " vertices sent (" << 100 * out["saving"].get<double>() << "% saved against 3 per triangle)\n";
  return 0;
}

}  // namespace

int run_conn(Args args) {
  const std::string sub = args.positional("conn subcommand (encode, decode or strips)");
  if (sub == "encode") return run_conn_encode(std::move(args));
  if (sub == "decode") return run_conn_decode(std::move(args));
  if (sub == "strips") return run_conn_strips(std::move(args));
  throw UsageError("unknown conn subcommand '" + sub + "'");
}

}  // namespace surfvol::cli
