#pragma once
// One entry point for both removal engines (DESIGN.md §4.4):
//   result = simulate(options, initial_surface, path, errors, callback)
// Engine B (sliced FFT convolution, the default) and engine A (exact, point by point on the
// evolving surface) take the same inputs and return the same outputs.

#include <Eigen/Core>

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "metrology/surface.hpp"
#include "removal/process.hpp"
#include "removal/tool.hpp"
#include "toolpath/path.hpp"

namespace smoothsim::removal {

enum class EngineType {
  kFft,    ///< engine B: slices of the path on a held surface, removal as FFT convolutions
  kExact,  ///< engine A: every dwell point on the current surface, pressure solved on the pad
};

/// Numerical settings of the engines.
struct EngineOptions {
  EngineType type = EngineType::kFft;
  /// Engine B: raster lines per slice (the surface is held fixed within a slice), [1, 10000].
  /// 8 lines of an 8 mm pitch hold the surface for 64 mm of the pass (a Φ40 pad removes ~3 %
  /// of a ripple per pass with the defaults, so the held surface changes little per slice).
  int lines_per_slice = 8;
  /// Engine B: at most this many dwell points per slice, [0, 1e9]; 0 = no limit.
  int max_points_per_slice = 0;
  /// Keep a snapshot of the surface every this many passes, [0, 1000]; 0 = final surface only.
  int snapshot_every_passes = 1;
  /// Plan FFTs with FFTW_MEASURE (slower planning, faster execution) where the shipped FFTW
  /// wisdom has no plan (metrology/fft.hpp, "Plans and wisdom"). Off by default: engine B
  /// executes a few hundred FFTs over several box sizes, and measuring their plans costs more
  /// than it saves (Exp I group: ≈ 6 s with FFTW_ESTIMATE, 16 s with FFTW_MEASURE, see
  /// BENCHMARKS.md); FFTW_MEASURE plans may also differ run to run (not bit-reproducible), and
  /// FFTW keeps them as wisdom for later plans of the same size in the process.
  bool fft_measure = false;
  /// Cap on the Newton iterations that re-balance a partial contact (p ≥ 0 clamp) at one dwell
  /// point, [1, 100000]. The iteration is monotone and ends exactly once the contact set stops
  /// changing (a few steps); 200 is far beyond that. A point that hits the cap is counted in
  /// SimulationSummary::unconverged_contacts, its pressure then balances F only approximately.
  int max_contact_iterations = 200;

  bool IsValid(std::string* error) const;
};

/// Everything simulate() needs besides the surface and the path.
struct SimulationOptions {
  Tool tool;
  Process process;  ///< the process physics (Preston coefficient); the path is toolpath's
  EngineOptions engine;
  bool IsValid(std::string* error) const;
};

/// Per-pass record (Summary).
struct PassRecord {
  int pass = 0;                   ///< pass index from the path (0-based)
  double process_time_s = 0.0;    ///< cumulative Σ dwell up to the end of this pass [s]
  double surface_rms_m = 0.0;     ///< rms about the mean of the surface over valid pixels [m]
  double surface_pv_m = 0.0;      ///< PV of the surface over valid pixels [m]
  double removal_mean_m = 0.0;    ///< mean cumulative removal over valid pixels [m]
  double removal_rms_m = 0.0;     ///< rms about the mean of the cumulative removal [m]
  double removed_volume_m3 = 0.0; ///< cumulative removed volume [m³]
};

/// Contact statistics over all dwell points of the run.
struct PressureStats {
  double mean_pressure_Pa = 0.0;        ///< dwell-time-weighted mean of F/A_contact over contacts
  double min_nominal_pressure_Pa = 0.0; ///< smallest F/A_contact of a point in contact
  double max_nominal_pressure_Pa = 0.0; ///< largest F/A_contact (pads overhanging the edge)
  double min_force_N = 0.0;             ///< smallest head force over the dwell points
  double max_force_N = 0.0;             ///< largest head force
  long contact_points = 0;              ///< points whose pad touched valid material
  long lift_off_points = 0;             ///< points with F = 0 (e_n ≥ δ0)
  long partial_contact_points = 0;      ///< points where p ≥ 0 clamped and re-balanced
  long off_part_points = 0;             ///< points whose pad missed the part entirely
  /// Points whose pad overhangs the part edge (A_contact < 99 % of the pad area): their F/A_c
  /// grows without bound as the overlap shrinks and dominates mean_pressure_Pa on paths whose
  /// overrun takes the pad off the part.
  long overhang_points = 0;
  /// Dwell-time-weighted mean over contacts of A_contact / pad area (1 = the pad fully on the
  /// part).
  double mean_contact_fraction = 0.0;
  /// Dwell-time-weighted mean over contacts of the share of A_contact where p = 0 (lifted by
  /// tilt, ripple or a low force; 0 in full contact).
  double mean_lifted_fraction = 0.0;
  /// Dwell-time-weighted mean of F/A_contact over the points with the pad fully on the part
  /// (not overhanging) [Pa]; 0 if there are none.
  double mean_on_part_pressure_Pa = 0.0;
};

enum class Termination {
  kCompleted,         ///< all dwell points done
  kUserRequestedStop, ///< the callback returned false
};

struct SimulationSummary {
  Termination termination = Termination::kCompleted;
  std::string message;
  EngineType engine = EngineType::kFft;
  std::vector<PassRecord> passes;
  long dwell_points = 0;      ///< dwell points evaluated
  long slices = 0;            ///< engine B slices (engine A: surface updates)
  long fft_executions = 0;    ///< FFTs executed (forward + inverse)
  long exact_points = 0;      ///< points whose contact was solved pixel by pixel (engine A:
                              ///< every point in contact; engine B: the partial-contact points)
  /// Partial-contact points whose force re-balance stopped at EngineOptions::
  /// max_contact_iterations without converging (0 in a healthy run).
  long unconverged_contacts = 0;
  double time_s = 0.0;        ///< wall time of simulate() [s]
  [[nodiscard]] std::string BriefReport() const;
};

struct SurfaceSnapshot {
  int pass = 0;  ///< after this pass (0-based)
  metrology::Surface surface;
};

struct SimulationResult {
  metrology::Surface final_surface;        ///< initial − removal, same grid and mask
  std::vector<SurfaceSnapshot> snapshots;  ///< every snapshot_every_passes passes
  metrology::Grid removal_m;               ///< cumulative removal depth [m] (0 outside valid)
  metrology::Grid dwell_s_per_m2;          ///< dwell-time density of the pad centres [s/m²]
  PressureStats pressure;
  SimulationSummary summary;
};

/// Called after every pass with its record; return false to stop. (Surfaces after a pass: set
/// EngineOptions::snapshot_every_passes.)
using PassCallback = std::function<bool(const PassRecord&)>;

/// Simulates the smoothing run.
///
/// Model (DESIGN.md §4.4), per dwell point i with dwell dt_i and pad centre c_i = its position
/// (x, y) + along·t + across·(n×t) (the lateral errors move the footprint):
///   F_i = headForce(tool, e_n,i);  A_c = Σ χ·valid·dA (contact area; < πR² over the edge);
///   h_u = T ⊛ h (the part of the surface the plate does not follow, T(f) of Tool);
///   q(r) = F_i/A_c + k_w·(h_u(r) − ⟨h_u⟩_pad) + g_i·(r − r̄_pad),
///   g_i = k_t·(θ_along·t − θ_across·(n×t)) unless gimballed (tilt lever arm about the contact
///   centroid r̄_pad; k_t = k_w·k_b/(k_w + k_b) = Tool::tiltStiffness(), the pad and the backing
///   in series under the floating plate), p = max(0, q + c) with c chosen so that
///   Σ χ p dA = F_i (c = 0 in full contact); removal dz(r) = k_p·p(r)·K_i(r)·dt_i (Preston),
///   K = χ·v_rel (PadKernel). In partial contact the gradient is kept at g_i (the plate's moment
///   balance is not re-solved for the reduced contact set).
/// The pad centre is splatted bilinearly to the 4 nearest pixels (both engines).
/// Heights are in the projected x–y frame of the grid; the head compression δ0 (mm) is not
/// changed by the nm-scale surface.
///
/// `errors` is empty (no path errors) or has one entry per path point. Throws
/// std::invalid_argument on invalid options, an empty/invalid surface, a size mismatch or a
/// negative dwell (naming the value).
SimulationResult simulate(const SimulationOptions& options,
                          const metrology::Surface& initial_surface,
                          const toolpath::Path& path,
                          std::span<const toolpath::PathError> errors = {},
                          const PassCallback& callback = {});

}  // namespace smoothsim::removal
