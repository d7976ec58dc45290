#pragma once
// Initial surfaces of the paper's three experiments (DESIGN.md §4.4): a ripple plus a seeded
// mid-frequency background with a power-law PSD, on the part's grid with a circular mask.

#include <cstdint>
#include <string>

#include "metrology/surface.hpp"

namespace smoothsim::removal {

enum class RipplePattern {
  kNone,
  kSine,                   ///< z = (PV/2)·sin(2π·u/λ), u along ripple_angle (Exp I "sine or cosine")
  kSineCosine,             ///< z = (PV/2)·sin(2π·u/λ)·cos(2π·v/λ) (Exp III)
  kSineCosineOnSinusoid,   ///< sine-cosine + (carrier PV/2)·sin(2π·u/Λ) (Exp II)
};

struct RippleSpec {
  RipplePattern pattern = RipplePattern::kSine;
  double period_m = 4e-3;          ///< λ [m], (0, 1]: Exp I/II 4 mm, Exp III 4.4 mm
  double pv_m = 300e-9;            ///< PV of the ripple term [m], ≥ 0: Exp I 300 nm, II/III 150
  double angle_rad = 0.0;          ///< direction u of the ripple from +x [rad]
  double phase_rad = 0.0;          ///< phase added to 2π·u/λ [rad]
  double carrier_period_m = 8e-3;  ///< Λ of the Exp II sinusoid [m] (inside the 1–10 mm band)
  double carrier_pv_m = 150e-9;    ///< PV of the Exp II sinusoid [m], ≥ 0
};

/// Gaussian random field with a band-limited power-law PSD ∝ f^(−exponent) for
/// 1/max_period ≤ |f| ≤ 1/min_period, scaled to rms_m over the valid pixels. Reproducible for
/// a seed (common::Rng normal pairs, no library distributions).
struct BackgroundSpec {
  double rms_m = 0.0;              ///< rms [m], ≥ 0 (0 = none)
  double exponent = 2.0;           ///< PSD slope β, [0, 6]
  double min_period_m = 1e-3;      ///< shortest period [m], > 2·spacing (when rms_m > 0)
  double max_period_m = 30e-3;     ///< longest period [m], > min_period
  std::uint64_t seed = 1;
};

/// The default largest simulated grid [pixels]: 2^24 (InitialSurfaceSpec::max_grid_pixels).
inline constexpr std::uint64_t kDefaultMaxGridPixels = std::uint64_t{1} << 24;

struct InitialSurfaceSpec {
  double part_diameter_m = 150e-3;  ///< the masked part (circle) [m], > 0
  double spacing_m = 0.2e-3;        ///< grid spacing [m], (0, part_diameter/8]
  /// The largest grid the spacing may ask for [pixels], checked before anything is allocated:
  /// n² with n = ⌈D/spacing⌉ + 1. Default 2^24 (4096²: 128 MiB per grid of doubles; the engines
  /// hold a few such grids), ≈ Φ150 at 0.037 mm. Raise it for a finer run on a larger machine
  /// (the CLI's --max-grid-pixels).
  std::uint64_t max_grid_pixels = kDefaultMaxGridPixels;
  RippleSpec ripple;
  BackgroundSpec background;

  /// Exp I (Φ150, sine, 4 mm, 300 nm PV), Exp II (Φ140, sine-cosine on a sinusoid, 4 mm,
  /// 150 nm), Exp III (Φ80, sine-cosine, 4.4 mm, 150 nm); background 5 nm rms, β = 2.
  static InitialSurfaceSpec ExperimentI();
  static InitialSurfaceSpec ExperimentII();
  static InitialSurfaceSpec ExperimentIII();

  bool IsValid(std::string* error) const;
};

/// The surface: n × n pixels, n = ⌈D/spacing⌉ + 1 (odd), centred on the origin, valid where
/// r ≤ D/2, heights 0 outside. Throws std::invalid_argument if !spec.IsValid, and
/// common::AllocationFailure (the bytes of the height grid) if the grid cannot be allocated.
metrology::Surface makeInitialSurface(const InitialSurfaceSpec& spec);

/// The part's grid with zero heights: n × n pixels, n = ⌈D/spacing⌉ + 1 (odd), centred on the
/// origin, valid where r ≤ D/2 (the grid of makeInitialSurface; the caller checks the sizes).
metrology::Surface partGrid(double part_diameter_m, double spacing_m);

/// The ripple term alone at (x, y) [m].
double rippleHeight(const RippleSpec& ripple, double x_m, double y_m);

}  // namespace smoothsim::removal
