// The entries of the config-key registry (config_keys.hpp): one per key, grouped by section, in
// the order a parse applies them. A new key is one entry here (see config_keys.hpp).

#include <algorithm>
#include <cstdint>
#include <numbers>
#include <type_traits>
#include <utility>

#include "experiments/lib/config_keys.hpp"
#include "experiments/lib/groups.hpp"
#include "experiments/lib/robot_setup.hpp"
#include "removal/initial_surface.hpp"
#include "removal/tool.hpp"
#include "toolpath/asphere.hpp"
#include "toolpath/touch_off.hpp"

namespace smoothsim::experiments {
namespace {

using Sim = SimulateConfig;
using Exp = ExperimentConfig;
using Grp = GroupConfig;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kMaxSeed = 4611686018427387904.0;  // 2^62: every seed a config may give

/// The field a key sets, written once: its path in the struct (the registry's `field`) and an
/// accessor to it.
#define SMOOTHSIM_KEY_FIELD(path) #path, [](auto& c) -> auto& { return c.path; }

KeyRange closed(double lo, double hi) { return {lo, hi, false, false}; }
KeyRange openClosed(double lo, double hi) { return {lo, hi, true, false}; }
KeyRange closedOpen(double lo, double hi) { return {lo, hi, false, true}; }
KeyRange finite() { return {}; }
const KeyRange kSeeds = closed(0, kMaxSeed);

ConfigKey base(std::string section, std::string name, KeyKind kind, std::string field) {
  ConfigKey k;
  k.section = std::move(section);
  k.name = std::move(name);
  k.kind = kind;
  k.field = std::move(field);
  return k;
}

/// A number key into a double field: field = scale × value.
template <class Root, class Ref>
ConfigKey number(std::string section, std::string name, double scale, KeyRange range,
                 std::string field, Ref ref) {
  ConfigKey k = base(std::move(section), std::move(name), KeyKind::kNumber, std::move(field));
  k.scale = scale;
  k.range = range;
  k.access = KeyAccess<Root>{
      [ref, scale](const Root& c) { return KeyValue(ref(c) / scale); },
      [ref, scale](Root& c, const KeyValue& v) { ref(c) = scale * std::get<double>(v); }};
  return k;
}

/// A number key into a std::optional<double> field kept in the key's unit (null: not given).
template <class Root, class Ref>
ConfigKey optionalNumber(std::string section, std::string name, std::string field, Ref ref) {
  ConfigKey k = base(std::move(section), std::move(name), KeyKind::kNumber, std::move(field));
  k.optional = true;
  k.access = KeyAccess<Root>{
      [ref](const Root& c) { return ref(c) ? KeyValue(*ref(c)) : KeyValue(); },
      [ref](Root& c, const KeyValue& v) {
        if (const double* x = std::get_if<double>(&v)) ref(c) = *x;
        else ref(c).reset();
      }};
  return k;
}

std::int64_t asInt64(const KeyValue& v) {
  if (const auto* u = std::get_if<std::uint64_t>(&v)) return static_cast<std::int64_t>(*u);
  return std::get<std::int64_t>(v);
}

/// An integer key into an integer field (int, std::uint64_t).
template <class Root, class Ref>
ConfigKey integer(std::string section, std::string name, KeyRange range, std::string field,
                  Ref ref) {
  ConfigKey k = base(std::move(section), std::move(name), KeyKind::kInteger, std::move(field));
  k.range = range;
  k.access = KeyAccess<Root>{
      [ref](const Root& c) {
        using T = std::remove_cvref_t<decltype(ref(c))>;
        if constexpr (std::is_unsigned_v<T>) return KeyValue(static_cast<std::uint64_t>(ref(c)));
        else return KeyValue(static_cast<std::int64_t>(ref(c)));
      },
      [ref](Root& c, const KeyValue& v) {
        using T = std::remove_cvref_t<decltype(ref(c))>;
        if (const auto* u = std::get_if<std::uint64_t>(&v)) ref(c) = static_cast<T>(*u);
        else ref(c) = static_cast<T>(asInt64(v));
      }};
  return k;
}

template <class Root, class Ref>
ConfigKey boolean(std::string section, std::string name, std::string field, Ref ref) {
  ConfigKey k = base(std::move(section), std::move(name), KeyKind::kBool, std::move(field));
  k.access = KeyAccess<Root>{[ref](const Root& c) { return KeyValue(bool(ref(c))); },
                             [ref](Root& c, const KeyValue& v) { ref(c) = std::get<bool>(v); }};
  return k;
}

/// A string key into a std::string field; with `choices`, an enum key kept as its name.
template <class Root, class Ref>
ConfigKey text(std::string section, std::string name, std::vector<std::string> choices,
               std::string field, Ref ref) {
  ConfigKey k = base(std::move(section), std::move(name),
                     choices.empty() ? KeyKind::kString : KeyKind::kEnum, std::move(field));
  k.choices = std::move(choices);
  k.access = KeyAccess<Root>{
      [ref](const Root& c) { return KeyValue(ref(c)); },
      [ref](Root& c, const KeyValue& v) { ref(c) = std::get<std::string>(v); }};
  return k;
}

/// An enum key into an enum field: names and values, in the order the messages list them.
template <class Root, class E, class Ref>
ConfigKey enumeration(std::string section, std::string name,
                      std::vector<std::pair<std::string, E>> names, std::string field, Ref ref) {
  ConfigKey k = base(std::move(section), std::move(name), KeyKind::kEnum, std::move(field));
  for (const auto& n : names) k.choices.push_back(n.first);
  k.access = KeyAccess<Root>{
      [ref, names](const Root& c) {
        for (const auto& n : names) {
          if (n.second == ref(c)) return KeyValue(n.first);
        }
        return KeyValue();
      },
      [ref, names](Root& c, const KeyValue& v) {
        for (const auto& n : names) {
          if (n.first == std::get<std::string>(v)) ref(c) = n.second;
        }
      }};
  return k;
}

/// A key whose value is not its field's: get and set written out.
template <class Root>
ConfigKey custom(std::string section, std::string name, KeyKind kind,
                 std::vector<std::string> choices, std::string field,
                 std::function<KeyValue(const Root&)> get,
                 std::function<void(Root&, const KeyValue&)> set) {
  ConfigKey k = base(std::move(section), std::move(name), kind, std::move(field));
  k.choices = std::move(choices);
  k.access = KeyAccess<Root>{std::move(get), std::move(set)};
  return k;
}

/// A key whose default is set by a preset key before it (no default of its own: keyDefault null).
ConfigKey presetDefault(ConfigKey k) {
  k.optional = true;
  return k;
}
/// A string key naming a file (ConfigKey::file_path: relative to the file it is written in).
ConfigKey filePath(ConfigKey k) {
  k.file_path = true;
  return k;
}
/// An optional key with a range (optionalNumber's default range holds every finite number).
ConfigKey within(ConfigKey k, KeyRange range) {
  k.range = range;
  return k;
}
ConfigKey required(ConfigKey k) {
  k.required = true;
  return k;
}
ConfigKey replacedByQuick(ConfigKey k, std::string quick_key) {
  k.quick_key = std::move(quick_key);
  return k;
}
ConfigKey fitted(ConfigKey k, FitBox box) {
  k.fit = box;
  return k;
}
/// A [path] key also accepted under its old spelling in [process] (issue 16 moved the path's
/// geometry to [path]; configs written before keep working).
ConfigKey alsoInProcess(ConfigKey k) {
  k.aliases.push_back("process." + k.name);
  return k;
}

removal::InitialSurfaceSpec surfacePreset(const std::string& name) {
  if (name == "II") return removal::InitialSurfaceSpec::ExperimentII();
  if (name == "III") return removal::InitialSurfaceSpec::ExperimentIII();
  return removal::InitialSurfaceSpec::ExperimentI();
}

std::vector<std::string> groupMethods() {
  std::vector<std::string> methods;
  for (const GroupName& g : groupNames()) {
    if (std::find(methods.begin(), methods.end(), g.method) == methods.end()) {
      methods.emplace_back(g.method);
    }
  }
  return methods;
}

}  // namespace

std::vector<ConfigKey> buildConfigKeys() {
  using removal::ContactProfile, removal::HeadType, removal::PadModel, removal::RipplePattern;
  const std::vector<std::string> experiments{"I", "II", "III"};
  return {
      // [experiment]. id is a preset: it sets the asphere and the title, which the keys after
      // it may change.
      required(custom<Exp>(
          "experiment", "id", KeyKind::kEnum, experiments, "id",
          [](const Exp& c) { return c.id.empty() ? KeyValue() : KeyValue(c.id); },
          [](Exp& c, const KeyValue& v) {
            c.id = c.asphere_id = std::get<std::string>(v);
            c.asphere = toolpath::experimentAsphere(c.id);
            c.title = "Experiment " + c.id;
          })),
      custom<Exp>(
          "experiment", "asphere", KeyKind::kEnum, experiments, "asphere (experimentAsphere)",
          [](const Exp& c) { return KeyValue(c.asphere_id); },
          [](Exp& c, const KeyValue& v) {
            c.asphere_id = std::get<std::string>(v);
            c.asphere = toolpath::experimentAsphere(c.asphere_id);
          }),
      // The part's clear aperture (the asphere's and the surface's part_diameter_mm): default
      // the preset asphere's (I 150, II 140, III 80 mm); a smaller part on the same asphere.
      presetDefault(number<Exp>("experiment", "aperture_diameter_mm", 1e-3, openClosed(0, 2000),
                                SMOOTHSIM_KEY_FIELD(asphere.aperture_diameter_m))),
      enumeration<Exp>("experiment", "surface_sense",
                       std::vector<std::pair<std::string, toolpath::SurfaceSense>>{
                           {"concave", toolpath::SurfaceSense::kConcave},
                           {"convex", toolpath::SurfaceSense::kConvex}},
                       SMOOTHSIM_KEY_FIELD(asphere.sense)),
      text<Exp>("experiment", "title", {}, SMOOTHSIM_KEY_FIELD(title)),
      // [robot] (robot_setup.hpp): the controller's nominal robot and, optionally, the real
      // robot from a model file of `smoothsim calibrate` (read and checked by
      // loadExperimentConfig; relative to the config's directory)
      text<Exp>("robot", "preset", robotPresets(), SMOOTHSIM_KEY_FIELD(robot_preset)),
      text<Exp>("robot", "true_model", {}, SMOOTHSIM_KEY_FIELD(true_model)),
      // [calibration]
      text<Exp>("calibration", "scenario", {}, SMOOTHSIM_KEY_FIELD(scenario)),
      integer<Exp>("calibration", "seed", kSeeds, SMOOTHSIM_KEY_FIELD(scenario_seed)),
      integer<Exp>("calibration", "poses", closed(20, 100000),
                   SMOOTHSIM_KEY_FIELD(calibration_poses)),
      number<Exp>("calibration", "train_fraction", 1.0, closed(0.1, 0.95),
                  SMOOTHSIM_KEY_FIELD(train_fraction)),
      boolean<Exp>("calibration", "smr_at_tool_point", SMOOTHSIM_KEY_FIELD(smr_at_tool_point)),
      number<Exp>("calibration", "second_smr_mm", 1.0, closed(0, 2000),
                  SMOOTHSIM_KEY_FIELD(second_smr_mm)),
      // [metrology] (band_max_mm ≥ band_min_mm: loadExperimentConfig)
      number<Exp>("metrology", "aperture_fraction", 1.0, closed(0.05, 1),
                  SMOOTHSIM_KEY_FIELD(aperture_fraction)),
      number<Exp>("metrology", "band_min_mm", 1.0, closed(0.01, 1000),
                  SMOOTHSIM_KEY_FIELD(band_min_mm)),
      number<Exp>("metrology", "band_max_mm", 1.0, closed(0.01, 1e6),
                  SMOOTHSIM_KEY_FIELD(band_max_mm)),
      number<Exp>("metrology", "cross_section_angle_deg", 1.0, closed(-360, 360),
                  SMOOTHSIM_KEY_FIELD(cross_section_angle_deg)),
      // [process], the experiment's (simulate has no robot): how the operator sets the tool
      // height (toolpath/touch_off.hpp) and where the tool touches off (part frame; on the part:
      // loadExperimentConfig)
      enumeration<Exp>("process", "height_reference",
                       std::vector<std::pair<std::string, toolpath::HeightReference>>{
                           {"nominal", toolpath::HeightReference::kNominal},
                           {"touch_off", toolpath::HeightReference::kTouchOff}},
                       SMOOTHSIM_KEY_FIELD(height_reference)),
      number<Exp>("process", "touch_off_x_mm", 1e-3, closed(-2000, 2000),
                  SMOOTHSIM_KEY_FIELD(touch_off_xy_m.x())),
      number<Exp>("process", "touch_off_y_mm", 1e-3, closed(-2000, 2000),
                  SMOOTHSIM_KEY_FIELD(touch_off_xy_m.y())),
      // [part]: where the part's frame (vertex, optical axis z) sits in the robot base frame
      // (toolpath::Placement::base_T_part = Translation(position) · Rz(rz) · Ry(ry) · Rx(rx)):
      // each component not given keeps the default placement (experiments/lib/part_placement.hpp).
      within(optionalNumber<Exp>("part", "position_x_mm", SMOOTHSIM_KEY_FIELD(part.position_mm[0])),
             closed(-10000, 10000)),
      within(optionalNumber<Exp>("part", "position_y_mm", SMOOTHSIM_KEY_FIELD(part.position_mm[1])),
             closed(-10000, 10000)),
      within(optionalNumber<Exp>("part", "position_z_mm", SMOOTHSIM_KEY_FIELD(part.position_mm[2])),
             closed(-10000, 10000)),
      within(optionalNumber<Exp>("part", "orientation_rx_deg",
                                 SMOOTHSIM_KEY_FIELD(part.orientation_deg[0])),
             closed(-360, 360)),
      within(optionalNumber<Exp>("part", "orientation_ry_deg",
                                 SMOOTHSIM_KEY_FIELD(part.orientation_deg[1])),
             closed(-360, 360)),
      within(optionalNumber<Exp>("part", "orientation_rz_deg",
                                 SMOOTHSIM_KEY_FIELD(part.orientation_deg[2])),
             closed(-360, 360)),
      // [quick]: what --quick puts in place of the keys that name them (replacedByQuick): a coarser
      // grid and dwell step only, the same passes and calibration poses (issue 15 item 5)
      number<Exp>("quick", "spacing_mm", 1.0, closed(0.05, 5), SMOOTHSIM_KEY_FIELD(quick_spacing_mm)),
      number<Exp>("quick", "step_mm", 1.0, closed(0.05, 10), SMOOTHSIM_KEY_FIELD(quick_step_mm)),
      boolean<Exp>("quick", "fft_measure", SMOOTHSIM_KEY_FIELD(quick_fft_measure)),
      // [[group]] (one GroupConfig each; surface_seed defaults to 1 + the group's index)
      required(text<Grp>("group", "name", {}, SMOOTHSIM_KEY_FIELD(name))),
      text<Grp>("group", "method", groupMethods(), SMOOTHSIM_KEY_FIELD(method)),
      // a model file to compensate with instead of a method (not both: loadExperimentConfig)
      text<Grp>("group", "model", {}, SMOOTHSIM_KEY_FIELD(model)),
      integer<Grp>("group", "surface_seed", kSeeds, SMOOTHSIM_KEY_FIELD(surface_seed)),
      optionalNumber<Grp>("group", "paper_initial_pv_nm", SMOOTHSIM_KEY_FIELD(paper.initial_pv_nm)),
      optionalNumber<Grp>("group", "paper_initial_rms_nm", SMOOTHSIM_KEY_FIELD(paper.initial_rms_nm)),
      optionalNumber<Grp>("group", "paper_final_pv_nm", SMOOTHSIM_KEY_FIELD(paper.final_pv_nm)),
      optionalNumber<Grp>("group", "paper_final_rms_nm", SMOOTHSIM_KEY_FIELD(paper.final_rms_nm)),
      optionalNumber<Grp>("group", "paper_cross_pv_nm", SMOOTHSIM_KEY_FIELD(paper.cross_pv_nm)),
      optionalNumber<Grp>("group", "paper_cross_rms_nm", SMOOTHSIM_KEY_FIELD(paper.cross_rms_nm)),

      // [surface] (removal::InitialSurfaceSpec). preset is a preset: it resets the section.
      custom<Sim>(
          "surface", "preset", KeyKind::kEnum, experiments, "preset, surface (InitialSurfaceSpec::Experiment*)",
          [](const Sim& c) { return KeyValue(c.preset); },
          [](Sim& c, const KeyValue& v) {
            c.preset = std::get<std::string>(v);
            c.surface = surfacePreset(c.preset);
          }),
      // A measured start surface (experiments/lib/start_surface.hpp): the map of `file` replaces
      // the synthetic surface (ripple and background keys then unused); the other file_ keys say
      // how it is read and placed on the part (checked by checkSimulateConfig).
      filePath(text<Sim>("surface", "file", {}, SMOOTHSIM_KEY_FIELD(surface_file.file))),
      text<Sim>("surface", "file_remove", {}, SMOOTHSIM_KEY_FIELD(surface_file.remove)),
      text<Sim>("surface", "file_unit_xy", {},
                SMOOTHSIM_KEY_FIELD(surface_file.unit_xy)),
      text<Sim>("surface", "file_unit_z", {},
                SMOOTHSIM_KEY_FIELD(surface_file.unit_z)),
      number<Sim>("surface", "file_offset_x_mm", 1e-3, closed(-2000, 2000),
                  SMOOTHSIM_KEY_FIELD(surface_file.offset_m.x())),
      number<Sim>("surface", "file_offset_y_mm", 1e-3, closed(-2000, 2000),
                  SMOOTHSIM_KEY_FIELD(surface_file.offset_m.y())),
      number<Sim>("surface", "file_rotation_deg", kDeg, closed(-360, 360),
                  SMOOTHSIM_KEY_FIELD(surface_file.rotation_rad)),
      number<Sim>("surface", "file_max_fill_percent", 1.0, closed(0, 100),
                  SMOOTHSIM_KEY_FIELD(surface_file.max_fill_percent)),
      number<Sim>("surface", "part_diameter_mm", 1e-3, openClosed(0, 2000),
                  SMOOTHSIM_KEY_FIELD(surface.part_diameter_m)),
      replacedByQuick(number<Sim>("surface", "spacing_mm", 1e-3, openClosed(0, 250),
                                  SMOOTHSIM_KEY_FIELD(surface.spacing_m)),
                      "quick.spacing_mm"),
      enumeration<Sim>("surface", "ripple",
                       std::vector<std::pair<std::string, RipplePattern>>{
                           {"none", RipplePattern::kNone},
                           {"sine", RipplePattern::kSine},
                           {"sine_cosine", RipplePattern::kSineCosine},
                           {"sine_cosine_on_sinusoid", RipplePattern::kSineCosineOnSinusoid}},
                       SMOOTHSIM_KEY_FIELD(surface.ripple.pattern)),
      number<Sim>("surface", "ripple_period_mm", 1e-3, openClosed(0, 1000),
                  SMOOTHSIM_KEY_FIELD(surface.ripple.period_m)),
      number<Sim>("surface", "ripple_pv_nm", 1e-9, closed(0, 1e6),
                  SMOOTHSIM_KEY_FIELD(surface.ripple.pv_m)),
      number<Sim>("surface", "ripple_angle_deg", kDeg, finite(),
                  SMOOTHSIM_KEY_FIELD(surface.ripple.angle_rad)),
      number<Sim>("surface", "ripple_phase_deg", kDeg, finite(),
                  SMOOTHSIM_KEY_FIELD(surface.ripple.phase_rad)),
      number<Sim>("surface", "carrier_period_mm", 1e-3, openClosed(0, 1000),
                  SMOOTHSIM_KEY_FIELD(surface.ripple.carrier_period_m)),
      number<Sim>("surface", "carrier_pv_nm", 1e-9, closed(0, 1e6),
                  SMOOTHSIM_KEY_FIELD(surface.ripple.carrier_pv_m)),
      number<Sim>("surface", "background_rms_nm", 1e-9, closed(0, 1e5),
                  SMOOTHSIM_KEY_FIELD(surface.background.rms_m)),
      number<Sim>("surface", "background_exponent", 1.0, closed(0, 6),
                  SMOOTHSIM_KEY_FIELD(surface.background.exponent)),
      number<Sim>("surface", "background_min_period_mm", 1e-3, openClosed(0, 1e4),
                  SMOOTHSIM_KEY_FIELD(surface.background.min_period_m)),
      number<Sim>("surface", "background_max_period_mm", 1e-3, openClosed(0, 1e4),
                  SMOOTHSIM_KEY_FIELD(surface.background.max_period_m)),
      integer<Sim>("surface", "seed", kSeeds, SMOOTHSIM_KEY_FIELD(surface.background.seed)),
      // [tool] (removal::Tool)
      number<Sim>("tool", "pad_diameter_mm", 1e-3, closed(5, 200),
                  SMOOTHSIM_KEY_FIELD(options.tool.pad_diameter_m)),
      number<Sim>("tool", "spindle_rpm", 1.0, closed(0, 3000),
                  SMOOTHSIM_KEY_FIELD(options.tool.spindle_rpm)),
      number<Sim>("tool", "orbit_radius_mm", 1e-3, closed(0, 50),
                  SMOOTHSIM_KEY_FIELD(options.tool.orbit_radius_m)),
      number<Sim>("tool", "orbit_rpm", 1.0, closed(0, 6000),
                  SMOOTHSIM_KEY_FIELD(options.tool.orbit_rpm)),
      number<Sim>("tool", "pad_modulus_MPa", 1e6, closed(0.1, 1000),
                  SMOOTHSIM_KEY_FIELD(options.tool.pad_modulus_Pa)),
      number<Sim>("tool", "pad_thickness_mm", 1e-3, closed(0.1, 20),
                  SMOOTHSIM_KEY_FIELD(options.tool.pad_thickness_m)),
      enumeration<Sim>("tool", "pad_model",
                       std::vector<std::pair<std::string, PadModel>>{
                           {"winkler", PadModel::kWinkler},
                           {"bonded_layer", PadModel::kBondedLayer}},
                       SMOOTHSIM_KEY_FIELD(options.tool.pad_model)),
      number<Sim>("tool", "pad_poisson_ratio", 1.0, closed(0, 0.5),
                  SMOOTHSIM_KEY_FIELD(options.tool.pad_poisson_ratio)),
      number<Sim>("tool", "plate_bending_stiffness_Nm", 1.0, closed(1e-6, 1e4),
                  SMOOTHSIM_KEY_FIELD(options.tool.plate_bending_stiffness_Nm)),
      number<Sim>("tool", "backing_modulus_MPa", 1e6, closed(0.01, 1000),
                  SMOOTHSIM_KEY_FIELD(options.tool.backing_modulus_Pa)),
      number<Sim>("tool", "backing_thickness_mm", 1e-3, closed(0, 50),
                  SMOOTHSIM_KEY_FIELD(options.tool.backing_thickness_m)),
      enumeration<Sim>("tool", "contact_profile",
                       std::vector<std::pair<std::string, ContactProfile>>{
                           {"flat", ContactProfile::kFlat}, {"gaussian", ContactProfile::kGaussian}},
                       SMOOTHSIM_KEY_FIELD(options.tool.contact_profile)),
      number<Sim>("tool", "gaussian_sigma_mm", 1e-3, openClosed(0, 100),
                  SMOOTHSIM_KEY_FIELD(options.tool.gaussian_sigma_m)),
      enumeration<Sim>("tool", "head",
                       std::vector<std::pair<std::string, HeadType>>{
                           {"spring", HeadType::kSpring}, {"pneumatic", HeadType::kPneumatic}},
                       SMOOTHSIM_KEY_FIELD(options.tool.head)),
      number<Sim>("tool", "spring_stiffness_N_per_mm", 1e3, closed(1e-3, 1000),
                  SMOOTHSIM_KEY_FIELD(options.tool.spring_stiffness_N_per_m)),
      fitted(number<Sim>("tool", "nominal_compression_mm", 1e-3, openClosed(0, 50),
                         SMOOTHSIM_KEY_FIELD(options.tool.nominal_compression_m)),
             {0.2, 20.0, false}),  // head force K_s·δ0: 0.5–50 kPa on Φ40
      number<Sim>("tool", "pneumatic_force_N", 1.0, openClosed(0, 1000),
                  SMOOTHSIM_KEY_FIELD(options.tool.pneumatic_force_N)),
      boolean<Sim>("tool", "gimballed", SMOOTHSIM_KEY_FIELD(options.tool.gimballed)),
      // [process] (removal::Process): the physics of the run
      fitted(number<Sim>("process", "preston_m2_per_N", 1.0, closed(1e-15, 1e-10),
                         SMOOTHSIM_KEY_FIELD(options.process.preston_m2_per_N)),
             {1e-14, 1e-11, true}),  // stands for the total smoothing time (DESIGN.md §4.4)
      // [path] (toolpath::PathOptions): where the pad goes and how fast
      // An imported path (experiments/lib/path_file.hpp): the dwell points of a CSV file replace
      // the pattern's (pattern, pitch, step, overrun, rotation and shift then unused).
      filePath(text<Sim>("path", "file", {}, SMOOTHSIM_KEY_FIELD(path_file))),
      enumeration<Sim>("path", "pattern",
                       std::vector<std::pair<std::string, toolpath::PathPattern>>{
                           {"raster", toolpath::PathPattern::kRaster},
                           {"spiral", toolpath::PathPattern::kSpiral},
                           {"pseudo_random", toolpath::PathPattern::kPseudoRandom}},
                       SMOOTHSIM_KEY_FIELD(path.pattern)),
      alsoInProcess(number<Sim>("path", "feed_mm_per_s", 1e-3, openClosed(0, 1000),
                                SMOOTHSIM_KEY_FIELD(path.feed_m_per_s))),
      alsoInProcess(number<Sim>("path", "pitch_mm", 1e-3, openClosed(0, 200),
                                SMOOTHSIM_KEY_FIELD(path.pitch_m))),
      alsoInProcess(replacedByQuick(number<Sim>("path", "step_mm", 1e-3, openClosed(0, 200),
                                                SMOOTHSIM_KEY_FIELD(path.step_m)),
                                    "quick.step_mm")),
      alsoInProcess(number<Sim>("path", "overrun_mm", 1e-3, closed(0, 400),
                                SMOOTHSIM_KEY_FIELD(path.overrun_m))),
      alsoInProcess(
          integer<Sim>("path", "passes", closed(1, 1000), SMOOTHSIM_KEY_FIELD(path.passes))),
      alsoInProcess(custom<Sim>(
          "path", "rotate_passes", KeyKind::kBool, {}, "path.pass_rotation_rad (true: π/2)",
          [](const Sim& c) { return KeyValue(c.path.pass_rotation_rad != 0.0); },
          [](Sim& c, const KeyValue& v) {
            c.path.pass_rotation_rad = std::get<bool>(v) ? std::numbers::pi / 2 : 0.0;
          })),
      alsoInProcess(number<Sim>("path", "pass_shift_fraction", 1.0, closedOpen(0, 1),
                                SMOOTHSIM_KEY_FIELD(path.pass_shift_fraction))),
      integer<Sim>("path", "seed", kSeeds, SMOOTHSIM_KEY_FIELD(path.seed)),
      // [errors] (simulate only): constant over the path, plus a gradient of e_n along x
      number<Sim>("errors", "normal_mm", 1e-3, closed(-50, 50), SMOOTHSIM_KEY_FIELD(errors.normal_m)),
      number<Sim>("errors", "along_mm", 1e-3, closed(-50, 50), SMOOTHSIM_KEY_FIELD(errors.along_m)),
      number<Sim>("errors", "across_mm", 1e-3, closed(-50, 50), SMOOTHSIM_KEY_FIELD(errors.across_m)),
      number<Sim>("errors", "tilt_along_urad", 1e-6, closed(-1e5, 1e5),
                  SMOOTHSIM_KEY_FIELD(errors.tilt_along_rad)),
      number<Sim>("errors", "tilt_across_urad", 1e-6, closed(-1e5, 1e5),
                  SMOOTHSIM_KEY_FIELD(errors.tilt_across_rad)),
      number<Sim>("errors", "normal_gradient_um_per_mm", 1e-3, closed(-1000, 1000),
                  SMOOTHSIM_KEY_FIELD(normal_error_gradient)),
      // [engine] (removal::EngineOptions)
      enumeration<Sim>("engine", "type",
                       std::vector<std::pair<std::string, removal::EngineType>>{
                           {"fft", removal::EngineType::kFft}, {"exact", removal::EngineType::kExact}},
                       SMOOTHSIM_KEY_FIELD(options.engine.type)),
      integer<Sim>("engine", "lines_per_slice", closed(1, 10000),
                   SMOOTHSIM_KEY_FIELD(options.engine.lines_per_slice)),
      integer<Sim>("engine", "max_points_per_slice", closed(0, 1e9),
                   SMOOTHSIM_KEY_FIELD(options.engine.max_points_per_slice)),
      integer<Sim>("engine", "snapshot_every_passes", closed(0, 1000),
                   SMOOTHSIM_KEY_FIELD(options.engine.snapshot_every_passes)),
      replacedByQuick(boolean<Sim>("engine", "fft_measure", SMOOTHSIM_KEY_FIELD(options.engine.fft_measure)),
                      "quick.fft_measure"),
      integer<Sim>("engine", "max_contact_iterations", closed(1, 100000),
                   SMOOTHSIM_KEY_FIELD(options.engine.max_contact_iterations)),
  };
}

#undef SMOOTHSIM_KEY_FIELD

}  // namespace smoothsim::experiments
