#include "experiments/lib/fit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "experiments/lib/config_keys.hpp"

namespace smoothsim::experiments {
namespace {

const FitParameter& catalogueEntry(const std::string& key) {
  for (const FitParameter& p : fitParameterCatalogue()) {
    if (p.key == key) return p;
  }
  std::string known;
  for (const FitParameter& p : fitParameterCatalogue()) known += (known.empty() ? "" : ", ") + p.key;
  throw std::invalid_argument("fit parameter '" + key + "' is not one of " + known);
}

/// The config's value of `key` in the key's unit.
double configValue(const ExperimentConfig& c, const std::string& key) {
  return std::get<double>(keyValue(*findConfigKey(key), c));
}

/// Box coordinate u ∈ [0, 1] ↔ value.
double toValue(const FitParameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  const double v = p.log_scale
                       ? std::exp(std::log(p.lower) + u * (std::log(p.upper) - std::log(p.lower)))
                       : p.lower + u * (p.upper - p.lower);
  return std::clamp(v, p.lower, p.upper);  // exp(log(·)) may round just outside
}
double toUnit(const FitParameter& p, double v) {
  if (p.log_scale) return (std::log(v) - std::log(p.lower)) / (std::log(p.upper) - std::log(p.lower));
  return (v - p.lower) / (p.upper - p.lower);
}

/// ln²(ours/paper) of the final value, or of the final/initial ratio when the paper gives the
/// initial value too (then the smoothing, not the initial surface, is compared).
double misfit(double final_ours, double initial_ours, const std::optional<double>& final_paper,
              const std::optional<double>& initial_paper) {
  if (!final_paper) return 0.0;
  double ours = final_ours, paper = *final_paper;
  if (initial_paper) {
    ours /= std::max(initial_ours, 1e-30);
    paper /= *initial_paper;
  }
  const double r = std::log(std::max(ours, 1e-30) / paper);
  return r * r;
}

const char* terminationName(FitTermination t) {
  switch (t) {
    case FitTermination::kConverged: return "converged (simplex spread below tolerance)";
    case FitTermination::kTargetReached: return "target reached";
    case FitTermination::kMaxEvaluations: return "maximum evaluations";
  }
  return "?";
}

}  // namespace

const std::vector<FitParameter>& fitParameterCatalogue() {
  static const std::vector<FitParameter> kCatalogue = [] {
    std::vector<FitParameter> out;
    for (const ConfigKey& k : configKeys()) {
      if (k.fit) out.push_back({k.fullName(), k.fit->lower, k.fit->upper, k.fit->log_scale});
    }
    return out;
  }();
  return kCatalogue;
}

bool FitOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (parameters.empty() || parameters.size() > 2) {
    return fail(fmt::format("parameters: {} keys, expected 1 or 2 (DESIGN.md §4.4)",
                            parameters.size()));
  }
  if (parameters.size() == 2 && parameters[0] == parameters[1]) {
    return fail("parameters: '" + parameters[0] + "' given twice");
  }
  for (const std::string& k : parameters) {
    try {
      catalogueEntry(k);
    } catch (const std::invalid_argument& e) {
      return fail(std::string("parameters: ") + e.what());
    }
  }
  if (max_evaluations < 3 || max_evaluations > 1000) {
    return fail(fmt::format("max_evaluations: {} outside [3, 1000]", max_evaluations));
  }
  if (!(objective_tolerance > 0 && objective_tolerance <= 1)) {
    return fail(fmt::format("objective_tolerance: {} outside (0, 1]", objective_tolerance));
  }
  if (!(objective_target >= 0 && objective_target <= 1)) {
    return fail(fmt::format("objective_target: {} outside [0, 1]", objective_target));
  }
  if (!(initial_step_fraction > 0 && initial_step_fraction <= 1)) {
    return fail(fmt::format("initial_step_fraction: {} outside (0, 1]", initial_step_fraction));
  }
  return true;
}

ExperimentConfig withParameters(const ExperimentConfig& config,
                                const std::vector<std::string>& keys,
                                const std::vector<double>& values) {
  if (keys.size() != values.size()) {
    throw std::invalid_argument(fmt::format("withParameters: {} keys but {} values", keys.size(),
                                            values.size()));
  }
  ExperimentConfig c = config;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const FitParameter& p = catalogueEntry(keys[i]);
    if (!(values[i] >= p.lower && values[i] <= p.upper)) {
      throw std::invalid_argument(fmt::format("{}: {} outside the fit box [{}, {}]", p.key,
                                              values[i], p.lower, p.upper));
    }
    setKeyValue(*findConfigKey(p.key), c, values[i]);
  }
  std::string why;
  if (!c.removal.options.IsValid(&why)) {
    throw std::invalid_argument(c.path + ": with the fitted values: " + why);
  }
  return c;
}

std::string FitResult::BriefReport() const {
  std::string s = fmt::format("Experiment {} fit (height reference {}): {} after {} evaluations "
                              "({:.1f} s);", experiment_id, toolpath::heightReferenceName(height_reference),
                              terminationName(termination), history.size(), time_s);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    s += fmt::format(" {} {:.6g} -> {:.6g};", keys[i], start[i], values[i]);
  }
  s += fmt::format(" BC final PV {:.3f} nm (paper {}), rms {:.3f} nm (paper {}), objective {:.3g}",
                   best.final_pv_nm, target_pv_nm ? fmt::format("{:.3f}", *target_pv_nm) : "-",
                   best.final_rms_nm, target_rms_nm ? fmt::format("{:.3f}", *target_rms_nm) : "-",
                   best.objective);
  return s;
}

FitResult fitBaseline(const ExperimentConfig& config, const RunOptions& run,
                      const FitOptions& options, const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("experiment fit: " + why);
  const GroupConfig& bc = config.groups.front();
  if (!bc.paper.final_pv_nm && !bc.paper.final_rms_nm) {
    throw std::invalid_argument(config.path + ": group " + bc.name +
                                " has neither paper_final_pv_nm nor paper_final_rms_nm to fit to");
  }
  FitResult out;
  out.experiment_id = config.id;
  out.keys = options.parameters;
  out.target_pv_nm = bc.paper.final_pv_nm;
  out.target_rms_nm = bc.paper.final_rms_nm;
  out.quick = run.quick;

  const ExperimentConfig effective = effectiveConfig(config, run);  // the reference's own fit
  out.height_reference = effective.height_reference;
  out.config_reference = effective.height_reference == config.height_reference;
  std::vector<FitParameter> params;
  for (const std::string& k : options.parameters) {
    params.push_back(catalogueEntry(k));
    const double v = configValue(effective, k);
    if (!(v >= params.back().lower && v <= params.back().upper)) {
      throw std::invalid_argument(fmt::format("{}: {} = {} is outside the fit box [{}, {}]",
                                              config.path, k, v, params.back().lower,
                                              params.back().upper));
    }
    out.start.push_back(v);
  }

  // BC up to the robot, once: the removal settings do not change the path or its errors.
  const ExperimentSetup setup = prepareExperiment(config, run, progress);
  GroupResult group = executeGroup(setup, 0, progress);

  const std::size_t n = params.size();
  auto evaluate = [&](const std::vector<double>& u) {
    FitEvaluation e;
    for (std::size_t i = 0; i < n; ++i) e.values.push_back(toValue(params[i], u[i]));
    const ExperimentConfig c = withParameters(setup.config, out.keys, e.values);
    smoothGroup(setup, c.removal.options, &group);
    e.initial_pv_nm = group.initial_eval.statistics.pv_m * 1e9;
    e.initial_rms_nm = group.initial_eval.statistics.rms_m * 1e9;
    e.final_pv_nm = group.final_eval.statistics.pv_m * 1e9;
    e.final_rms_nm = group.final_eval.statistics.rms_m * 1e9;
    e.objective = misfit(e.final_pv_nm, e.initial_pv_nm, out.target_pv_nm, bc.paper.initial_pv_nm) +
                  misfit(e.final_rms_nm, e.initial_rms_nm, out.target_rms_nm, bc.paper.initial_rms_nm);
    out.history.push_back(e);
    if (progress) {
      std::string vals;
      for (std::size_t i = 0; i < n; ++i) vals += fmt::format(" {}={:.4g}", out.keys[i], e.values[i]);
      progress(fmt::format("Experiment {} fit: evaluation {}/{}:{} -> PV {:.1f} nm, rms {:.2f} nm, "
                           "objective {:.3g}",
                           config.id, out.history.size(), options.max_evaluations, vals,
                           e.final_pv_nm, e.final_rms_nm, e.objective));
    }
    return e.objective;
  };

  // Nelder–Mead on the unit box (reflection 1, expansion 2, contraction ½, shrink ½).
  std::vector<std::vector<double>> simplex(n + 1, std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) simplex[0][i] = toUnit(params[i], out.start[i]);
  for (std::size_t k = 1; k <= n; ++k) {
    simplex[k] = simplex[0];
    const double step = options.initial_step_fraction;
    simplex[k][k - 1] += simplex[0][k - 1] + step <= 1.0 ? step : -step;
  }
  std::vector<double> f(n + 1);
  for (std::size_t k = 0; k <= n; ++k) f[k] = evaluate(simplex[k]);
  auto budget_left = [&] { return static_cast<int>(out.history.size()) < options.max_evaluations; };
  auto clampUnit = [](std::vector<double> u) {
    for (double& v : u) v = std::clamp(v, 0.0, 1.0);
    return u;
  };
  out.termination = FitTermination::kMaxEvaluations;
  while (true) {
    std::vector<std::size_t> order(n + 1);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return f[a] < f[b]; });
    const std::size_t best = order.front(), worst = order.back(), second = order[n - 1];
    if (f[best] <= options.objective_target) {
      out.termination = FitTermination::kTargetReached;
      break;
    }
    if (f[worst] - f[best] <= options.objective_tolerance) {
      out.termination = FitTermination::kConverged;
      break;
    }
    if (!budget_left()) break;
    std::vector<double> centroid(n, 0.0);
    for (std::size_t k = 0; k <= n; ++k) {
      if (k == worst) continue;
      for (std::size_t i = 0; i < n; ++i) centroid[i] += simplex[k][i] / static_cast<double>(n);
    }
    auto along = [&](double t) {
      std::vector<double> u(n);
      for (std::size_t i = 0; i < n; ++i) u[i] = centroid[i] + t * (simplex[worst][i] - centroid[i]);
      return clampUnit(u);
    };
    const std::vector<double> xr = along(-1.0);
    const double fr = evaluate(xr);
    if (fr < f[best]) {
      if (budget_left()) {
        const std::vector<double> xe = along(-2.0);
        const double fe = evaluate(xe);
        if (fe < fr) {
          simplex[worst] = xe, f[worst] = fe;
          continue;
        }
      }
      simplex[worst] = xr, f[worst] = fr;
      continue;
    }
    if (fr < f[second]) {
      simplex[worst] = xr, f[worst] = fr;
      continue;
    }
    if (!budget_left()) break;
    const bool outside = fr < f[worst];
    const std::vector<double> xc = along(outside ? -0.5 : 0.5);
    const double fc = evaluate(xc);
    if (fc < (outside ? fr : f[worst])) {
      simplex[worst] = xc, f[worst] = fc;
      continue;
    }
    for (std::size_t k = 0; k <= n && budget_left(); ++k) {  // shrink towards the best vertex
      if (k == best) continue;
      for (std::size_t i = 0; i < n; ++i) simplex[k][i] = 0.5 * (simplex[k][i] + simplex[best][i]);
      f[k] = evaluate(simplex[k]);
    }
  }
  out.best = *std::min_element(out.history.begin(), out.history.end(),
                               [](const FitEvaluation& a, const FitEvaluation& b) {
                                 return a.objective < b.objective;
                               });
  out.values = out.best.values;
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::string configTextWithFit(const std::string& text, const FitResult& fit,
                              const std::string& date, const std::string& git_revision) {
  std::vector<std::string> lines;
  {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  const std::regex header(R"(^\s*\[\[?\s*([A-Za-z0-9_.]+)\s*\]\]?)");
  auto sectionOf = [&](std::size_t upto) {
    std::string section;
    std::smatch m;
    for (std::size_t i = 0; i <= upto; ++i) {
      if (std::regex_search(lines[i], m, header)) section = m[1];
    }
    return section;
  };
  // Drop an earlier table of this reference (its header up to the next table header).
  const std::string table = "fit." + std::string(toolpath::heightReferenceName(fit.height_reference));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::smatch m;
    if (std::regex_search(lines[i], m, header) &&
        (m[1] == table || (m[1] == "fit" && fit.height_reference == toolpath::HeightReference::kNominal)) &&
        lines[i].find("[[") == std::string::npos) {
      std::size_t j = i + 1;
      while (j < lines.size() && !std::regex_search(lines[j], m, header)) ++j;
      lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i), lines.begin() + static_cast<std::ptrdiff_t>(j));
      break;
    }
  }
  // Values in place (only the config's own reference: the key lines are what it runs).
  for (std::size_t k = 0; k < fit.keys.size() && fit.config_reference; ++k) {
    const std::string& full = fit.keys[k];
    const std::size_t dot = full.find('.');
    const std::string section = full.substr(0, dot), key = full.substr(dot + 1);
    const std::regex line_re("^(\\s*" + key + "\\s*=\\s*)([^#]*?)(\\s*)(#\\s*(FIT [0-9-]+: )?(.*))?$");
    bool done = false;
    for (std::size_t i = 0; i < lines.size() && !done; ++i) {
      std::smatch m;
      if (!std::regex_match(lines[i], m, line_re) || sectionOf(i) != section) continue;
      const std::string value = fmt::format("{:.6g}", fit.values[k]);
      const std::string comment = m[6].matched ? std::string(m[6]) : std::string();
      const std::size_t pad = std::max<std::size_t>(1, 32 > m[1].length() + value.size()
                                                           ? 32 - m[1].length() - value.size()
                                                           : 1);
      lines[i] = std::string(m[1]) + value + std::string(pad, ' ') + "# FIT " + date + ": " + comment;
      done = true;
    }
    if (!done) {
      throw std::invalid_argument("config: no line '" + key + " = ...' in [" + section +
                                  "] to write the fitted value to");
    }
  }
  while (!lines.empty() && lines.back().empty()) lines.pop_back();
  std::string keys, start, values;
  for (std::size_t k = 0; k < fit.keys.size(); ++k) {
    keys += fmt::format("{}\"{}\"", k ? ", " : "", fit.keys[k]);
    start += fmt::format("{}{:.6g}", k ? ", " : "", fit.start[k]);
    values += fmt::format("{}{:.6g}", k ? ", " : "", fit.values[k]);
  }
  auto opt = [](const std::optional<double>& v) { return v ? fmt::format("{:.6g}", *v) : "nan"; };
  lines.push_back("");
  lines.push_back(fmt::format("[{}]{}# written by `smoothsim experiment fit` under this height reference (DESIGN.md §4.4)",
                              table, std::string(std::max<std::size_t>(1, 30 - table.size()), ' ')));
  lines.push_back(fmt::format("date = \"{}\"", date));
  lines.push_back(fmt::format("parameters = [{}]", keys));
  lines.push_back(fmt::format("start_values = [{}]          # the values before the fit", start));
  lines.push_back(fmt::format("fitted_values = [{}]", values));
  lines.push_back(fmt::format("target_final_pv_nm = {}      # the paper's BC group", opt(fit.target_pv_nm)));
  lines.push_back(fmt::format("target_final_rms_nm = {}", opt(fit.target_rms_nm)));
  lines.push_back(fmt::format("achieved_final_pv_nm = {:.6g}", fit.best.final_pv_nm));
  lines.push_back(fmt::format("achieved_final_rms_nm = {:.6g}", fit.best.final_rms_nm));
  lines.push_back(fmt::format("objective = {:.6g}                # sum of ln^2(ours/paper)", fit.best.objective));
  lines.push_back(fmt::format("evaluations = {}", fit.history.size()));
  lines.push_back(fmt::format("fidelity = \"{}\"", fit.quick ? "quick" : "default"));
  lines.push_back(fmt::format("git_revision = \"{}\"", git_revision));
  std::string outText;
  for (const std::string& l : lines) outText += l + "\n";
  return outText;
}

}  // namespace smoothsim::experiments
