#include "cli_common.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace surfvol::cli {

bool Args::flag(const std::string& name) {
  const auto it = std::find(args_.begin(), args_.end(), name);
  if (it == args_.end()) return false;
  args_.erase(it);
  return true;
}

std::optional<std::string> Args::value(const std::string& name) {
  const auto it = std::find(args_.begin(), args_.end(), name);
  if (it == args_.end()) return std::nullopt;
  if (it + 1 == args_.end()) throw UsageError(name + " needs a value");
  std::string v = *(it + 1);
  args_.erase(it, it + 2);
  return v;
}

std::optional<std::string> Args::choice(const std::string& name, const std::vector<std::string>& choices) {
  auto v = value(name);
  if (v && std::find(choices.begin(), choices.end(), *v) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    throw UsageError(name + " must be one of " + list + ", got '" + *v + "'");
  }
  return v;
}

std::optional<int> Args::integer(const std::string& name, int min) {
  const auto v = value(name);
  if (!v) return std::nullopt;
  try {
    std::size_t used = 0;
    const int i = std::stoi(*v, &used);
    if (used == v->size() && i >= min) return i;
  } catch (const std::exception&) {
  }
  throw UsageError(name + " must be a whole number >= " + std::to_string(min) + ", got '" + *v + "'");
}

std::optional<double> Args::number(const std::string& name) {
  const auto v = value(name);
  if (!v) return std::nullopt;
  try {
    std::size_t used = 0;
    const double d = std::stod(*v, &used);
    if (used == v->size() && std::isfinite(d)) return d;
  } catch (const std::exception&) {
  }
  throw UsageError(name + " must be a number, got '" + *v + "'");
}

std::string Args::positional(const std::string& what) {
  const auto it = std::find_if(args_.begin(), args_.end(), [](const std::string& a) { return a.empty() || a[0] != '-'; });
  if (it == args_.end()) throw UsageError("missing " + what);
  std::string v = *it;
  args_.erase(it);
  return v;
}

void Args::finish() const {
  if (args_.empty()) return;
  const std::string& a = args_.front();
  throw UsageError(!a.empty() && a[0] == '-' ? "unknown option '" + a + "'" : "unexpected argument '" + a + "'");
}

std::optional<std::vector<double>> numbers_option(Args& args, const std::string& option, std::size_t count) {
  const auto v = args.value(option);
  if (!v) return std::nullopt;
  const std::string expected = count == 2 ? "two numbers x,y" : "three numbers x,y,z";
  std::vector<double> out(count);
  std::size_t at = 0;
  for (std::size_t a = 0; a < count; ++a) {
    const std::size_t comma = v->find(',', at);
    const std::string part = v->substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    try {
      std::size_t used = 0;
      out[a] = std::stod(part, &used);
      if (used != part.size() || !std::isfinite(out[a])) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw UsageError(option + " must be " + expected + ", got '" + *v + "'");
    }
    if ((a + 1 < count) != (comma != std::string::npos))
      throw UsageError(option + " must be " + expected + ", got '" + *v + "'");
    at = comma + 1;
  }
  return out;
}

std::optional<std::array<double, 3>> vec3_option(Args& args, const std::string& option) {
  const auto v = numbers_option(args, option, 3);
  if (!v) return std::nullopt;
  return std::array<double, 3>{(*v)[0], (*v)[1], (*v)[2]};
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::optional<NormalWeighting> normals_option(Args& args) {
  const auto n = args.choice("--normals", {"area", "angle"});
  if (!n) return std::nullopt;
  return *n == "area" ? NormalWeighting::Area : NormalWeighting::Angle;
}

Mesh read_input_mesh(const std::string& path, double& seconds) {
  const auto t0 = Clock::now();
  Mesh mesh = read_mesh(path);
  seconds = seconds_since(t0);
  return mesh;
}

json summary(const std::vector<double>& values) {
  double lo = INFINITY, hi = -INFINITY, sum = 0;
  std::size_t finite = 0;
  for (double v : values)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      sum += v;
      ++finite;
    }
  if (finite == 0) return {{"min", nullptr}, {"max", nullptr}, {"mean", nullptr}};
  return {{"min", lo}, {"max", hi}, {"mean", sum / double(finite)}};
}

ProgressCallback progress_bar() {
  if (!isatty(STDERR_FILENO)) return {};
  return [](double f) {
    const int width = 30, filled = int(std::lround(f * width));
    std::fprintf(stderr, "\r[%s%s] %3d%%", std::string(std::size_t(filled), '#').c_str(),
                 std::string(std::size_t(width - filled), ' ').c_str(), int(std::lround(100 * f)));
    if (f >= 1.0) std::fprintf(stderr, "\r%*s\r", width + 8, "");
    std::fflush(stderr);
    return true;
  };
}

}  // namespace surfvol::cli
