// surfvol eval curvature [--json] [--surfaces LIST] [--triangulations LIST] [--noise LIST]
//                        [--estimators LIST] [--trials N] [--triangles N] [--seed N] [--fit-condition X]
//                        [--threads N]
//
// The evaluation of curvature estimators of thesis Section 3.3: the table of
// distK, distH and distP for every estimator, surface, triangulation and
// noise level (tools/plot_curvature_evaluation.py plots the JSON).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli_common.h"
#include "surfvol/curvature_evaluation.h"
#include "surfvol/errors.h"

namespace surfvol::cli {
namespace {

std::vector<std::string> split_list(const std::string& list, const std::string& option) {
  std::vector<std::string> items;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    if (item.empty()) throw UsageError(option + ": empty entry in '" + list + "'");
    items.push_back(item);
  }
  if (items.empty()) throw UsageError(option + " needs at least one entry");
  return items;
}

// Names are checked by the core's parsers; a bad name is a usage error here.
template <class Parse>
auto parse_list(const std::string& list, const std::string& option, Parse parse) {
  std::vector<decltype(parse(std::string()))> out;
  for (const auto& item : split_list(list, option)) try {
      out.push_back(parse(item));
    } catch (const InvalidInput& e) {
      throw UsageError(option + ": " + e.what());
    }
  return out;
}

double parse_noise(const std::string& s) {
  try {
    std::size_t used = 0;
    const double d = std::stod(s, &used);
    if (used == s.size() && std::isfinite(d) && d >= 0) return d;
  } catch (const std::exception&) {
  }
  throw InvalidInput("noise levels must be numbers >= 0, got '" + s + "'");
}

json errors_json(const CurvatureErrors& e) {
  return {{"distK", e.dist_K}, {"distH", e.dist_H}, {"distP", e.dist_P}};
}

void print_table(const EvaluationTable& table) {
  std::string heading;
  for (const auto& row : table.rows) {
    std::ostringstream h;
    h << to_string(row.surface) << " / " << to_string(row.triangulation) << ", s = " << row.noise;
    if (h.str() != heading) {
      heading = h.str();
      std::cout << "\n" << heading << "\n"
                << "  " << std::left << std::setw(10) << "estimator" << std::right << std::setw(12) << "distK"
                << std::setw(12) << "distH" << std::setw(12) << "distP" << "\n";
    }
    std::cout << "  " << std::left << std::setw(10) << row.estimator << std::right << std::scientific
              << std::setprecision(3) << std::setw(12) << row.mean.dist_K << std::setw(12) << row.mean.dist_H
              << std::setw(12) << row.mean.dist_P << std::defaultfloat << "\n";
  }
}

}  // namespace

int run_eval(Args args) {
  const std::string what = args.positional("what to evaluate (curvature)");
  if (what != "curvature") throw UsageError("eval: unknown evaluation '" + what + "' (known: curvature)");
  const bool as_json = args.flag("--json");
  EvaluationOptions options;
  if (const auto v = args.value("--surfaces")) options.surfaces = parse_list(*v, "--surfaces", parse_test_surface);
  if (const auto v = args.value("--triangulations"))
    options.triangulations = parse_list(*v, "--triangulations", parse_test_triangulation);
  if (const auto v = args.value("--noise")) options.noise_levels = parse_list(*v, "--noise", parse_noise);
  if (const auto v = args.value("--estimators")) {
    options.estimators = split_list(*v, "--estimators");
    for (const auto& name : options.estimators) {
      bool known = false;
      for (const auto& e : evaluation_estimators()) known = known || e.name == name;
      if (!known) throw UsageError("--estimators: unknown estimator '" + name + "'");
    }
  }
  if (const auto t = args.integer("--trials", 1)) options.trials = *t;
  if (const auto t = args.integer("--triangles", 50)) options.triangles = std::size_t(*t);
  if (const auto t = args.integer("--seed", 0)) options.seed = uint64_t(*t);
  if (const auto x = args.number("--fit-condition")) {
    if (!(*x > 0 && *x < 1)) throw UsageError("--fit-condition must be in (0, 1), got " + std::to_string(*x));
    options.min_reciprocal_condition = *x;
  }
  if (const auto t = args.integer("--threads", 0)) options.threads = *t;
  args.finish();
  options.progress = progress_bar();

  const auto t0 = Clock::now();
  const EvaluationTable table = evaluate_curvature_estimators(options);
  const double seconds = seconds_since(t0);
  if (!as_json) {
    print_table(table);
    std::cout << "\n" << table.rows.size() << " rows, " << options.trials << " trials each, " << seconds << " s\n";
    return 0;
  }
  json surfaces = json::array(), triangulations = json::array(), estimators = json::array();
  for (auto s : options.surfaces) surfaces.push_back(to_string(s));
  for (auto t : options.triangulations) triangulations.push_back(to_string(t));
  for (const auto& e : evaluation_estimators())
    if (options.estimators.empty() ||
        std::find(options.estimators.begin(), options.estimators.end(), e.name) != options.estimators.end())
      estimators.push_back({{"name", e.name}, {"description", e.description}});
  json meshes = json::array();
  for (const auto& m : table.meshes)
    meshes.push_back({{"surface", to_string(m.surface)},
                      {"triangulation", to_string(m.triangulation)},
                      {"trial", m.trial},
                      {"vertices", m.vertices},
                      {"triangles", m.triangles},
                      {"evaluated_vertices", m.evaluated_vertices},
                      {"bbox_diagonal", m.bbox_diagonal},
                      {"valence_histogram", m.valence_histogram}});
  json results = json::array();
  for (const auto& row : table.rows) {
    json trials = json::array();
    for (const auto& t : row.trials) trials.push_back(errors_json(t));
    json r = {{"surface", to_string(row.surface)},
              {"triangulation", to_string(row.triangulation)},
              {"noise", row.noise},
              {"estimator", row.estimator}};
    r.update(errors_json(row.mean));
    r["vertices"] = row.mean.vertices;
    r["invalid"] = row.mean.invalid;
    r["seconds"] = row.seconds;
    r["trials"] = trials;
    results.push_back(r);
  }
  const json out = {
      {"command", "eval curvature"},
      {"protocol",
       {{"surfaces", surfaces},
        {"triangulations", triangulations},
        {"noise_levels", options.noise_levels},
        {"noise", "each vertex moved along its exact normal by a length uniform in [0, s*d/100], d = bbox diagonal"},
        {"trials", options.trials},
        {"seed", options.seed},
        {"fit_condition", options.min_reciprocal_condition},
        {"triangles", options.triangles ? json(options.triangles) : json("protocol: 20000 torus, 10000 others")},
        {"errors",
         "distK, distH: mean squared difference to the exact value; distP: mean angle deviation of the principal "
         "directions (radians); over the evaluated vertices (2+ edges from a boundary); trial means"}}},
      {"estimators", estimators},
      {"meshes", meshes},
      {"results", results},
      {"seconds", seconds}};
  std::cout << out.dump(1) << "\n";
  return 0;
}

}  // namespace surfvol::cli
