// Shared pieces of the `surfvol` subcommands: argument parsing, JSON
// summaries, the progress bar.
#pragma once
#include <array>
#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "surfvol/mesh.h"
#include "surfvol/progress.h"

namespace surfvol::cli {

using json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

// A mistake in the command line: exit status 2 with the usage text.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The arguments of one subcommand, consumed by name; finish() rejects
// whatever is left.
class Args {
 public:
  explicit Args(std::vector<std::string> args) : args_(std::move(args)) {}

  bool flag(const std::string& name);
  std::optional<std::string> value(const std::string& name);
  // A value that must be one of `choices`.
  std::optional<std::string> choice(const std::string& name, const std::vector<std::string>& choices);
  std::optional<int> integer(const std::string& name, int min);
  std::optional<double> number(const std::string& name);
  // The next positional argument; throws UsageError naming `what` if none.
  std::string positional(const std::string& what);
  void finish() const;

 private:
  std::vector<std::string> args_;
};

// `count` (2 or 3) numbers "x,y[,z]" (e.g. --shift); UsageError naming the option otherwise.
std::optional<std::vector<double>> numbers_option(Args& args, const std::string& option, std::size_t count);
// Three numbers "x,y,z" (e.g. --eye).
std::optional<std::array<double, 3>> vec3_option(Args& args, const std::string& option);

double seconds_since(Clock::time_point t0);

// --normals area|angle: how vertex normals are estimated, if given.
std::optional<NormalWeighting> normals_option(Args& args);

// The input mesh, and the seconds reading it took.
Mesh read_input_mesh(const std::string& path, double& seconds);

// {"min", "max", "mean"} over the finite values (nulls if there are none).
json summary(const std::vector<double>& values);

// A progress bar on stderr when it is a terminal; no callback otherwise.
ProgressCallback progress_bar();

int run_curvature(Args args);
int run_glyphs(Args args);
int run_conn(Args args);
int run_volume(Args args);
int run_features(Args args);
int run_eval(Args args);
int run_hatch(Args args);

}  // namespace surfvol::cli
