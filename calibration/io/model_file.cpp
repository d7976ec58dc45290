#include "calibration/io/model_file.hpp"

#include "calibration/tracker_calibration.hpp"
#include "kinematics/parameters.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "common/io/atomic_file.hpp"
#include "common/units.hpp"

namespace smoothsim::calibration::io {
namespace km = kinematics;
using nlohmann::json;

namespace {

constexpr const char* kFormat = "smoothsim-identified-model";
constexpr int kFormatVersion = 1;
using common::kDeg;
constexpr const char* kDerivedViewNote =
    "The SI values (si, translation_m, rotation_matrix, flange_p_smr_m, terms) are the model. "
    "joints[] (mm, deg), translation_mm, rotation_xyz_euler_deg, flange_p_smr_mm and deviation "
    "are derived from them for reading; a reader checks that they agree.";

json jointsToJson(const km::RobotModel& m) {
  json joints = json::array();
  for (const km::Joint& j : m.joints) {
    joints.push_back({{"a_mm", j.a_m * 1e3},
                      {"alpha_deg", j.alpha_rad / kDeg},
                      {"d_mm", j.d_m * 1e3},
                      {"theta0_deg", j.theta0_rad / kDeg},
                      {"beta_deg", j.beta_rad / kDeg},
                      {"hayati", j.hayati},
                      {"q_min_deg", j.q_min_rad / kDeg},
                      {"q_max_deg", j.q_max_rad / kDeg}});
  }
  return joints;
}

// The mm/deg view for people; the conversion back (×1e-3, ×π/180) is not bit-exact in general, so
// the SI values are stored alongside as "si" and are the model (a reader checks the view agrees).
json jointsSi(const km::RobotModel& m) {
  json joints = json::array();
  for (const km::Joint& j : m.joints) {
    joints.push_back(json::array({j.a_m, j.alpha_rad, j.d_m, j.theta0_rad, j.beta_rad, j.q_min_rad, j.q_max_rad}));
  }
  return joints;
}

// --- reading: one source of truth -------------------------------------------------------------
// The SI values ("si", "translation_m", "rotation_matrix", "flange_p_smr_m", the terms) are the
// model. The mm/deg fields and "deviation" are a view derived from them for people: on reading
// they must agree with the SI values (to rounding), so an edit of one copy is an error, never
// silently ignored. Unknown keys are errors (fit and provenance are free-form).

constexpr double kMaxLength_m = 10.0;       // |a|, |d|, reflector offsets: a 10 m arm is absurd
constexpr double kMaxAngle_rad = 2 * M_PI;  // |α|, |θ0|, |β|
constexpr double kMaxJointLimit_rad = 4 * M_PI;  // |q_min|, |q_max| (IRB120 J6: ±400°)
constexpr double kMaxBaseDistance_m = 100.0;
constexpr double kMaxCompliance_rad_per_m = 1.0;
constexpr double kMaxJointGain = 0.5;

/// One JSON object being read: keys are taken by name; done() reports every key not taken.
class Object {
 public:
  Object(const json& j, std::string where, const std::string& source)
      : j_(j), where_(std::move(where)), source_(source) {
    if (!j_.is_object()) {
      throw std::invalid_argument(fmt::format("{}: key '{}' must be an object", source_,
                                              where_.empty() ? "(top level)" : trimDot(where_)));
    }
  }
  const json& at(const std::string& key) {
    if (!j_.contains(key)) {
      throw std::invalid_argument(fmt::format("{}: missing key '{}{}'", source_, where_, key));
    }
    taken_.push_back(key);
    return j_.at(key);
  }
  bool has(const std::string& key) const { return j_.contains(key); }
  std::string path(const std::string& key) const { return where_ + key; }
  void done() const {
    for (const auto& [key, value] : j_.items()) {
      if (std::find(taken_.begin(), taken_.end(), key) == taken_.end()) {
        throw std::invalid_argument(fmt::format("{}: unknown key '{}{}'", source_, where_, key));
      }
    }
  }

 private:
  static std::string trimDot(const std::string& w) { return w.substr(0, w.size() - 1); }
  const json& j_;
  std::string where_;
  const std::string& source_;
  std::vector<std::string> taken_;
};

double number(const json& j, const std::string& key, const std::string& source, double limit,
              const char* unit) {
  if (!j.is_number()) {
    throw std::invalid_argument(fmt::format("{}: key '{}' must be a number, got {}", source, key,
                                            j.dump().substr(0, 40)));
  }
  const double v = j.get<double>();
  if (!std::isfinite(v) || std::abs(v) > limit) {
    throw std::invalid_argument(fmt::format("{}: key '{}' = {} is out of range (expected "
                                            "-{:g}..{:g} {})", source, key, j.dump(), limit, limit,
                                            unit));
  }
  return v;
}

std::string text(const json& j, const std::string& key, const std::string& source) {
  if (!j.is_string()) {
    throw std::invalid_argument(fmt::format("{}: key '{}' must be a string", source, key));
  }
  return j.get<std::string>();
}

/// The derived field `view_key` (value `view`, in view units) must equal `si` × `per_si`.
void checkAgrees(const json& view, const std::string& view_key, double per_si, double si,
                 const std::string& si_key, const std::string& source) {
  const double v = number(view, view_key, source, std::numeric_limits<double>::max(), "");
  if (std::abs(v / per_si - si) > 1e-12 * std::abs(si) + 1e-15) {
    throw std::invalid_argument(fmt::format(
        "{}: key '{}' = {} disagrees with '{}' = {} (the SI values are the model; the mm/deg "
        "fields are derived from them: edit the SI value, or both)", source, view_key, view.dump(),
        si_key, si));
  }
}

Eigen::Vector3d vector3(const json& j, const std::string& key, const std::string& source,
                        double limit, const char* unit) {
  if (!j.is_array() || j.size() != 3) {
    throw std::invalid_argument(fmt::format("{}: key '{}' must hold 3 numbers", source, key));
  }
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    v[i] = number(j[static_cast<std::size_t>(i)], fmt::format("{}[{}]", key, i), source, limit, unit);
  }
  return v;
}

void checkVectorAgrees(const json& view, const std::string& view_key, double per_si,
                       const Eigen::Vector3d& si, const std::string& si_key,
                       const std::string& source) {
  if (!view.is_array() || view.size() != 3) {
    throw std::invalid_argument(fmt::format("{}: key '{}' must hold 3 numbers", source, view_key));
  }
  for (int i = 0; i < 3; ++i) {
    checkAgrees(view[static_cast<std::size_t>(i)], fmt::format("{}[{}]", view_key, i), per_si,
                si[i], fmt::format("{}[{}]", si_key, i), source);
  }
}

/// Reads "nominal" or "identified": the SI rows, the derived joints view checked against them.
km::RobotModel jointsFromJson(const json& j, const std::string& group, const km::RobotModel& preset,
                              const std::string& source) {
  Object o(j, group + ".", source);
  const json& si = o.at("si");
  const json& joints = o.at("joints");
  o.done();
  if (!si.is_array() || si.size() != km::kNumJoints || !joints.is_array() ||
      joints.size() != km::kNumJoints) {
    throw std::invalid_argument(fmt::format("{}: keys '{}.joints' and '{}.si' must hold {} entries",
                                            source, group, group, km::kNumJoints));
  }
  km::RobotModel m = preset;
  for (std::size_t i = 0; i < km::kNumJoints; ++i) {
    const std::string row_key = fmt::format("{}.si[{}]", group, i);
    const json& row = si[i];
    if (!row.is_array() || row.size() != 7) {
      throw std::invalid_argument(fmt::format("{}: key '{}' must hold 7 numbers [a_m, alpha_rad, "
                                              "d_m, theta0_rad, beta_rad, q_min_rad, q_max_rad]",
                                              source, row_key));
    }
    struct Field {
      const char* view;
      double per_si;
      double limit;
      const char* unit;
      double km::Joint::*member;
    };
    static constexpr std::array<Field, 7> kFields = {{
        {"a_mm", 1e3, kMaxLength_m, "m", &km::Joint::a_m},
        {"alpha_deg", 1.0 / kDeg, kMaxAngle_rad, "rad", &km::Joint::alpha_rad},
        {"d_mm", 1e3, kMaxLength_m, "m", &km::Joint::d_m},
        {"theta0_deg", 1.0 / kDeg, kMaxAngle_rad, "rad", &km::Joint::theta0_rad},
        {"beta_deg", 1.0 / kDeg, kMaxAngle_rad, "rad", &km::Joint::beta_rad},
        {"q_min_deg", 1.0 / kDeg, kMaxJointLimit_rad, "rad", &km::Joint::q_min_rad},
        {"q_max_deg", 1.0 / kDeg, kMaxJointLimit_rad, "rad", &km::Joint::q_max_rad}}};
    km::Joint& joint = m.joints[i];
    Object view(joints[i], fmt::format("{}.joints[{}].", group, i), source);
    for (std::size_t k = 0; k < kFields.size(); ++k) {
      const Field& f = kFields[k];
      const std::string si_key = fmt::format("{}[{}]", row_key, k);
      joint.*f.member = number(row[k], si_key, source, f.limit, f.unit);
      checkAgrees(view.at(f.view), view.path(f.view), f.per_si, joint.*f.member, si_key, source);
    }
    const json& hayati = view.at("hayati");
    if (!hayati.is_boolean()) {
      throw std::invalid_argument(fmt::format("{}: key '{}' must be true or false", source,
                                              view.path("hayati")));
    }
    joint.hayati = hayati.get<bool>();
    view.done();
    if (joint.q_min_rad > joint.q_max_rad) {
      throw std::invalid_argument(fmt::format(
          "{}: joint {} limits q_min {} rad > q_max {} rad (keys '{}[5]', '{}[6]')", source, i + 1,
          joint.q_min_rad, joint.q_max_rad, row_key, row_key));
    }
  }
  return m;
}

/// The nominal model must be the preset the file names.
void checkNominalIsPreset(const km::RobotModel& nominal, const km::RobotModel& preset,
                          const std::string& robot, const std::string& source) {
  for (std::size_t i = 0; i < km::kNumJoints; ++i) {
    const km::Joint& a = nominal.joints[i];
    const km::Joint& b = preset.joints[i];
    const std::array<double, 7> got = {a.a_m, a.alpha_rad, a.d_m, a.theta0_rad, a.beta_rad,
                                       a.q_min_rad, a.q_max_rad};
    const std::array<double, 7> want = {b.a_m, b.alpha_rad, b.d_m, b.theta0_rad, b.beta_rad,
                                        b.q_min_rad, b.q_max_rad};
    for (std::size_t k = 0; k < got.size(); ++k) {
      if (std::abs(got[k] - want[k]) > 1e-12 * std::abs(want[k]) + 1e-15 || a.hayati != b.hayati) {
        throw std::invalid_argument(fmt::format(
            "{}: key 'robot' = '{}' but 'nominal.si[{}][{}]' = {} is not that preset's {} (the "
            "file was identified for another robot)", source, robot, i, k, got[k], want[k]));
      }
    }
  }
}

/// A compliance or joint-gain term object: "model" (text) and one number per term.
template <class NameOf>
std::vector<double> termsFromJson(const json& j, const std::string& where, int count,
                                  NameOf name_of, double limit, const char* unit,
                                  const std::string& source) {
  Object o(j, where + ".", source);
  (void)text(o.at("model"), o.path("model"), source);
  std::vector<double> values;
  for (int k = 0; k < count; ++k) {
    const std::string name = name_of(k);
    values.push_back(number(o.at(name), o.path(name), source, limit, unit));
  }
  o.done();
  return values;
}

/// Throws naming the first key that occurs twice in one object (nlohmann keeps the last).
json parseRejectingDuplicates(std::istream& in, const std::string& source) {
  std::vector<std::vector<std::string>> keys;
  std::string duplicate;
  const json::parser_callback_t callback = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) {
      keys.emplace_back();
    } else if (event == json::parse_event_t::object_end && !keys.empty()) {
      keys.pop_back();
    } else if (event == json::parse_event_t::key && !keys.empty()) {
      const std::string key = parsed.get<std::string>();
      auto& seen = keys.back();
      if (std::find(seen.begin(), seen.end(), key) != seen.end() && duplicate.empty()) {
        duplicate = key;
      }
      seen.push_back(key);
    }
    return true;
  };
  json j = json::parse(in, callback);
  if (!duplicate.empty()) {
    throw std::invalid_argument(fmt::format("{}: duplicate key '{}' (each key once per object)",
                                            source, duplicate));
  }
  return j;
}

}  // namespace

json toJson(const ModelFile& f) {
  const TrackerModel& m = f.model;
  json deviation = json::object();
  for (int i = 0; i < km::kNumJoints; ++i) {
    const km::Joint& n = m.nominal.joints[static_cast<std::size_t>(i)];
    const km::Joint& g = m.identified.joints[static_cast<std::size_t>(i)];
    deviation[km::parameterName(km::param::kAlpha + i)] = g.alpha_rad - n.alpha_rad;
    deviation[km::parameterName(km::param::kA + i)] = g.a_m - n.a_m;
    deviation[km::parameterName(km::param::kD + i)] = g.d_m - n.d_m;
    deviation[km::parameterName(km::param::kTheta + i)] = g.theta0_rad - n.theta0_rad;
    deviation[km::parameterName(km::param::kBeta + i)] = g.beta_rad - n.beta_rad;
  }
  const km::Pose& T = m.identified.world_T_base;
  json rotation = json::array();
  for (int r = 0; r < 3; ++r) rotation.push_back({T.linear()(r, 0), T.linear()(r, 1), T.linear()(r, 2)});
  // xyz Euler (R = Rx(a)·Ry(b)·Rz(c)), for people (DESIGN.md §6 quotes the base pose this way).
  const Eigen::Vector3d euler = T.linear().eulerAngles(0, 1, 2) / kDeg;
  json smr_mm = json::array(), smr_m = json::array();
  for (const Eigen::Vector3d& s : m.flange_p_smr_m) {
    smr_mm.push_back({s.x() * 1e3, s.y() * 1e3, s.z() * 1e3});
    smr_m.push_back({s.x(), s.y(), s.z()});
  }
  json compliance = nullptr;
  if (m.has_compliance) {
    compliance = {{"model", "dq2 = c2_elbow*h2(elbow) + c2_wrist*h2(wrist), dq3 = c3_wrist*h3(wrist); "
                            "h_j = gravity moment arm [m] about joint j on the nominal chain "
                            "(calibration/tracker_model.hpp)"}};
    for (int k = 0; k < kNumComplianceTerms; ++k) {
      compliance[complianceTermName(k)] = m.compliance_rad_per_m[static_cast<std::size_t>(k)];
    }
  }
  json gain = nullptr;
  if (m.has_joint_gain) {
    gain = {{"model", "q_real_j = (1 + gain_j) * q_j (transmission-ratio error, dimensionless)"}};
    for (int k = 0; k < kNumGainTerms; ++k) gain[gainTermName(k)] = m.joint_gain[k];
  }
  return {{"format", kFormat},
          {"format_version", kFormatVersion},
          {"note", kDerivedViewNote},
          {"robot", f.robot},
          {"nominal", {{"joints", jointsToJson(m.nominal)}, {"si", jointsSi(m.nominal)}}},
          {"identified", {{"joints", jointsToJson(m.identified)}, {"si", jointsSi(m.identified)}}},
          {"deviation", deviation},
          {"frames",
           {{"tracker_T_base",
             {{"translation_mm", {T.translation().x() * 1e3, T.translation().y() * 1e3, T.translation().z() * 1e3}},
              {"translation_m", {T.translation().x(), T.translation().y(), T.translation().z()}},
              {"rotation_matrix", rotation},
              {"rotation_xyz_euler_deg", {euler.x(), euler.y(), euler.z()}}}},
            {"flange_p_smr_mm", smr_mm},
            {"flange_p_smr_m", smr_m}}},
          {"terms", {{"set", f.term_set}, {"compliance", compliance}, {"joint_gain", gain}}},
          {"fit", f.fit.is_null() ? json::object() : f.fit},
          {"provenance", f.provenance.is_null() ? json::object() : f.provenance}};
}

ModelFile modelFromJson(const json& j, const std::string& source) {
  if (!j.is_object() || j.value("format", "") != kFormat) {
    throw std::invalid_argument(fmt::format("{}: not a smoothsim model file (key 'format' must be '{}')", source, kFormat));
  }
  Object top(j, "", source);
  (void)top.at("format");
  // Compared as JSON: get<int>() of a number like 1e30 would be undefined behaviour.
  const json& version = top.at("format_version");
  if (version != kFormatVersion) {
    throw std::invalid_argument(fmt::format("{}: format_version {} (this build reads {})", source, version.dump(), kFormatVersion));
  }
  if (top.has("note")) (void)text(top.at("note"), "note", source);
  ModelFile f;
  f.robot = text(top.at("robot"), "robot", source);
  km::RobotModel preset;
  try {
    preset = km::robotByName(f.robot);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: key 'robot': {}", source, e.what()));
  }
  f.model.nominal = jointsFromJson(top.at("nominal"), "nominal", preset, source);
  checkNominalIsPreset(f.model.nominal, preset, f.robot, source);
  f.model.identified = jointsFromJson(top.at("identified"), "identified", preset, source);

  Object frames(top.at("frames"), "frames.", source);
  Object base(frames.at("tracker_T_base"), "frames.tracker_T_base.", source);
  km::Pose T = km::Pose::Identity();
  T.translation() = vector3(base.at("translation_m"), base.path("translation_m"), source,
                            kMaxBaseDistance_m, "m");
  checkVectorAgrees(base.at("translation_mm"), base.path("translation_mm"), 1e3, T.translation(),
                    base.path("translation_m"), source);
  const json& rot = base.at("rotation_matrix");
  if (!rot.is_array() || rot.size() != 3) {
    throw std::invalid_argument(fmt::format("{}: key 'frames.tracker_T_base.rotation_matrix' must be 3 x 3", source));
  }
  for (int r = 0; r < 3; ++r) {
    T.linear().row(r) = vector3(rot[static_cast<std::size_t>(r)],
                                fmt::format("frames.tracker_T_base.rotation_matrix[{}]", r), source,
                                1.0 + 1e-9, "").transpose();
  }
  if ((T.linear() * T.linear().transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-9 || T.linear().determinant() < 0.0) {
    throw std::invalid_argument(fmt::format("{}: frames.tracker_T_base.rotation_matrix is not a rotation", source));
  }
  checkVectorAgrees(base.at("rotation_xyz_euler_deg"), base.path("rotation_xyz_euler_deg"), 1.0,
                    T.linear().eulerAngles(0, 1, 2) / kDeg, base.path("rotation_matrix") + " (as xyz Euler deg)",
                    source);
  base.done();
  f.model.identified.world_T_base = T;
  const json& smr = frames.at("flange_p_smr_m");
  const json& smr_mm = frames.at("flange_p_smr_mm");
  frames.done();
  if (!smr.is_array() || smr.empty() || !smr_mm.is_array() || smr_mm.size() != smr.size()) {
    throw std::invalid_argument(fmt::format("{}: keys 'frames.flange_p_smr_m' and 'frames.flange_p_smr_mm' must list the same >= 1 reflectors", source));
  }
  for (std::size_t i = 0; i < smr.size(); ++i) {
    const std::string key = fmt::format("frames.flange_p_smr_m[{}]", i);
    f.model.flange_p_smr_m.push_back(vector3(smr[i], key, source, kMaxLength_m, "m"));
    checkVectorAgrees(smr_mm[i], fmt::format("frames.flange_p_smr_mm[{}]", i), 1e3,
                      f.model.flange_p_smr_m.back(), key, source);
  }
  f.model.identified.flange_T_tool = km::Pose::Identity();
  f.model.identified.flange_T_tool.translation() = f.model.flange_p_smr_m[0];

  Object terms(top.at("terms"), "terms.", source);
  f.term_set = text(terms.at("set"), "terms.set", source);
  TermSet set = TermSet::kFrames;
  try {
    set = termSetByName(f.term_set);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: key 'terms.set': {}", source, e.what()));
  }
  const bool wants_compliance = set == TermSet::kGeometricCompliance || set == TermSet::kGeometricComplianceGain;
  const bool wants_gain = set == TermSet::kGeometricComplianceGain;
  const json& compliance = terms.at("compliance");
  const json& gain = terms.at("joint_gain");
  terms.done();
  if (compliance.is_null() == wants_compliance || gain.is_null() == wants_gain) {
    throw std::invalid_argument(fmt::format(
        "{}: key 'terms.set' = '{}' needs terms.compliance {} and terms.joint_gain {}", source,
        f.term_set, wants_compliance ? "set" : "null", wants_gain ? "set" : "null"));
  }
  if (!compliance.is_null()) {
    f.model.has_compliance = true;
    const auto values = termsFromJson(compliance, "terms.compliance", kNumComplianceTerms,
                                      complianceTermName, kMaxCompliance_rad_per_m, "rad/m", source);
    std::copy(values.begin(), values.end(), f.model.compliance_rad_per_m.begin());
  }
  if (!gain.is_null()) {
    f.model.has_joint_gain = true;
    const auto values = termsFromJson(gain, "terms.joint_gain", kNumGainTerms, gainTermName,
                                      kMaxJointGain, "", source);
    for (int k = 0; k < kNumGainTerms; ++k) f.model.joint_gain[k] = values[static_cast<std::size_t>(k)];
  }

  // The deviation view (optional): identified − nominal per DH entry, derived, must agree.
  if (top.has("deviation")) {
    Object deviation(top.at("deviation"), "deviation.", source);
    for (int i = 0; i < km::kNumJoints; ++i) {
      const km::Joint& n = f.model.nominal.joints[static_cast<std::size_t>(i)];
      const km::Joint& g = f.model.identified.joints[static_cast<std::size_t>(i)];
      for (const auto& [index, value] : {std::pair{km::param::kAlpha + i, g.alpha_rad - n.alpha_rad},
                                         std::pair{km::param::kA + i, g.a_m - n.a_m},
                                         std::pair{km::param::kD + i, g.d_m - n.d_m},
                                         std::pair{km::param::kTheta + i, g.theta0_rad - n.theta0_rad},
                                         std::pair{km::param::kBeta + i, g.beta_rad - n.beta_rad}}) {
        const std::string name = km::parameterName(index);
        checkAgrees(deviation.at(name), deviation.path(name), 1.0, value,
                    fmt::format("identified.si - nominal.si ({})", name), source);
      }
    }
    deviation.done();
  }
  f.fit = top.has("fit") ? top.at("fit") : json::object();
  f.provenance = top.has("provenance") ? top.at("provenance") : json::object();
  top.done();
  return f;
}

void writeModelFile(const ModelFile& file, const std::string& path) {
  smoothsim::io::writeTextAtomically(path, toJson(file).dump(2) + '\n');
}

ModelFile readModelFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the model file", path));
  json j;
  try {
    j = parseRejectingDuplicates(in, path);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 1e999
    throw std::invalid_argument(fmt::format("{}: not valid JSON ({})", path, e.what()));
  }
  try {
    return modelFromJson(j, path);
  } catch (const json::exception& e) {
    throw std::invalid_argument(fmt::format("{}: {}", path, e.what()));
  }
}

}  // namespace smoothsim::calibration::io
