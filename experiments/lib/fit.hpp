#pragma once
// The fit to the baseline (DESIGN.md §4.4, issue 8): at most two free process parameters of one
// experiment are fitted so that its BC group (before compensation, the first [[group]]) matches
// the paper's after-smoothing band-passed PV and rms. The other groups are then predictions.
//
// Objective: f(u) = Σ_m ln²(ours_m / paper_m) over m ∈ {final PV, final rms} where the paper gives
// them — relative misfit, so PV and rms weigh alike. Where the paper also gives the BC group's
// initial value (Exp II PV, Exp III PV and rms), the ratio final/initial is compared instead: the
// process parameters set the smoothing, the initial surface is an assumption of its own. Minimised by Nelder–Mead on the box of the
// parameters (log scale for positive rates, linear for lengths), deterministic. The calibration,
// path and execution of BC are computed once; every evaluation is one removal + metrology.

#include <string>
#include <vector>

#include "experiments/lib/pipeline.hpp"

namespace smoothsim::experiments {

/// A config key the fit may change, with its box (in the key's own unit).
struct FitParameter {
  std::string key;  ///< "process.preston_m2_per_N" or "tool.nominal_compression_mm"
  double lower = 0.0, upper = 0.0;
  bool log_scale = false;  ///< search ln(value) instead of value
};

/// The keys `experiment fit` knows: the registry's keys with a fit box (config_keys.cpp), today
///   process.preston_m2_per_N      [1e-14, 1e-11] m²/N, log (stands for the total smoothing time;
///                                 literature 1e-13–1.6e-12, DESIGN.md §4.4);
///   tool.nominal_compression_mm   [0.2, 20] mm (the head force K_s·δ0; 0.5–50 kPa on Φ40).
const std::vector<FitParameter>& fitParameterCatalogue();

struct FitOptions {
  /// Keys to fit (1 or 2, from fitParameterCatalogue()).
  std::vector<std::string> parameters{"process.preston_m2_per_N", "tool.nominal_compression_mm"};
  /// Removal + metrology evaluations at most, [3, 1000].
  int max_evaluations = 40;
  /// Stop when the simplex's objective spread is below this, (0, 1].
  double objective_tolerance = 1e-4;
  /// Stop when the objective is below this (an exact match), [0, 1].
  double objective_target = 1e-6;
  /// Initial simplex step as a fraction of each parameter's box, (0, 1].
  double initial_step_fraction = 0.15;
  bool IsValid(std::string* error) const;
};

struct FitEvaluation {
  std::vector<double> values;  ///< in the keys' units
  double initial_pv_nm = 0.0, initial_rms_nm = 0.0;  ///< of the BC part (same every evaluation)
  double final_pv_nm = 0.0, final_rms_nm = 0.0, objective = 0.0;
};

enum class FitTermination { kConverged, kTargetReached, kMaxEvaluations };

struct FitResult {
  std::string experiment_id;
  std::vector<std::string> keys;
  std::vector<double> start, values;  ///< start (the config's) and fitted values, keys' units
  std::optional<double> target_pv_nm, target_rms_nm;  ///< the paper's BC values used
  FitEvaluation best;
  std::vector<FitEvaluation> history;  ///< every evaluation in order
  FitTermination termination = FitTermination::kMaxEvaluations;
  /// The height reference BC ran under (RunOptions::height_reference, else the config's), and
  /// whether that is the config's own: then the values go into the key lines, else only into
  /// [fit.<reference>] (ExperimentConfig::removal_fitted).
  toolpath::HeightReference height_reference = toolpath::HeightReference::kNominal;
  bool config_reference = true;
  bool quick = false;
  double time_s = 0.0;
  [[nodiscard]] std::string BriefReport() const;
};

/// Fits `options.parameters` of `config` (its BC group against its paper values). Throws
/// std::invalid_argument if the options are invalid, a key is unknown, the config's value lies
/// outside the key's box, or the BC group has neither a paper PV nor rms.
FitResult fitBaseline(const ExperimentConfig& config, const RunOptions& run,
                      const FitOptions& options, const ProgressFn& progress = {});

/// `config` with the keys of `fit` set to `values` (keys' units, as in the TOML file).
ExperimentConfig withParameters(const ExperimentConfig& config,
                                const std::vector<std::string>& keys,
                                const std::vector<double>& values);

/// The config file's text with a [fit.<reference>] table (date, keys, start values, fitted
/// values, targets, achieved PV/rms, objective, evaluations, fidelity, git revision) replacing
/// any earlier one of that reference (and, for nominal, a legacy [fit] table), and — when
/// fit.config_reference — the fitted values written in place (the key's line keeps its comment,
/// prefixed "FIT <date>"). Throws
/// std::invalid_argument if a key's line is not found in its section.
std::string configTextWithFit(const std::string& text, const FitResult& fit,
                              const std::string& date, const std::string& git_revision);

}  // namespace smoothsim::experiments
