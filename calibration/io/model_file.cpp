#include "calibration/io/model_file.hpp"

#include "kinematics/parameters.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "metrology/io/atomic_file.hpp"

namespace smoothsim::calibration::io {
namespace km = kinematics;
using nlohmann::json;

namespace {

constexpr const char* kFormat = "smoothsim-identified-model";
constexpr int kFormatVersion = 1;
constexpr double kDeg = M_PI / 180.0;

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

// Values are stored in mm/deg for people; the conversion back (×1e-3, ×π/180) is not bit-exact in
// general, so the SI values are stored alongside as "si" and read back from there.
json jointsSi(const km::RobotModel& m) {
  json joints = json::array();
  for (const km::Joint& j : m.joints) {
    joints.push_back(json::array({j.a_m, j.alpha_rad, j.d_m, j.theta0_rad, j.beta_rad, j.q_min_rad, j.q_max_rad}));
  }
  return joints;
}

const json& at(const json& j, const char* key, const std::string& where, const std::string& source) {
  if (!j.is_object() || !j.contains(key)) {
    throw std::invalid_argument(fmt::format("{}: missing key '{}{}'", source, where, key));
  }
  return j.at(key);
}

double number(const json& j, const std::string& what, const std::string& source) {
  if (!j.is_number()) throw std::invalid_argument(fmt::format("{}: '{}' must be a number", source, what));
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw std::invalid_argument(fmt::format("{}: '{}' is not finite", source, what));
  return v;
}

km::RobotModel jointsFromJson(const json& group, const std::string& name, const std::string& source) {
  km::RobotModel m;
  try {
    m = km::robotByName(name);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: key 'robot': {}", source, e.what()));
  }
  const json& si = at(group, "si", "", source);
  const json& joints = at(group, "joints", "", source);
  if (!si.is_array() || si.size() != km::kNumJoints || !joints.is_array() || joints.size() != km::kNumJoints) {
    throw std::invalid_argument(fmt::format("{}: joints/si must hold {} entries", source, km::kNumJoints));
  }
  for (std::size_t i = 0; i < km::kNumJoints; ++i) {
    const json& row = si[i];
    if (!row.is_array() || row.size() != 7) {
      throw std::invalid_argument(fmt::format("{}: si[{}] must hold 7 numbers", source, i));
    }
    const std::string w = fmt::format("si[{}]", i);
    km::Joint& j = m.joints[i];
    j.a_m = number(row[0], w, source);
    j.alpha_rad = number(row[1], w, source);
    j.d_m = number(row[2], w, source);
    j.theta0_rad = number(row[3], w, source);
    j.beta_rad = number(row[4], w, source);
    j.q_min_rad = number(row[5], w, source);
    j.q_max_rad = number(row[6], w, source);
    j.hayati = at(joints[i], "hayati", fmt::format("joints[{}].", i), source).get<bool>();
  }
  return m;
}

Eigen::Vector3d vector3(const json& j, const std::string& what, const std::string& source) {
  if (!j.is_array() || j.size() != 3) throw std::invalid_argument(fmt::format("{}: '{}' must hold 3 numbers", source, what));
  return {number(j[0], what, source), number(j[1], what, source), number(j[2], what, source)};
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
  // Compared as JSON: get<int>() of a number like 1e30 would be undefined behaviour.
  const json& version = at(j, "format_version", "", source);
  if (version != kFormatVersion) {
    throw std::invalid_argument(fmt::format("{}: format_version {} (this build reads {})", source, version.dump(), kFormatVersion));
  }
  ModelFile f;
  f.robot = at(j, "robot", "", source).get<std::string>();
  f.model.nominal = jointsFromJson(at(j, "nominal", "", source), f.robot, source);
  f.model.identified = jointsFromJson(at(j, "identified", "", source), f.robot, source);
  const json& frames = at(j, "frames", "", source);
  const json& base = at(frames, "tracker_T_base", "frames.", source);
  km::Pose T = km::Pose::Identity();
  T.translation() = vector3(at(base, "translation_m", "frames.tracker_T_base.", source), "translation_m", source);
  const json& rot = at(base, "rotation_matrix", "frames.tracker_T_base.", source);
  if (!rot.is_array() || rot.size() != 3) throw std::invalid_argument(fmt::format("{}: rotation_matrix must be 3 x 3", source));
  for (int r = 0; r < 3; ++r) T.linear().row(r) = vector3(rot[static_cast<std::size_t>(r)], "rotation_matrix", source).transpose();
  if ((T.linear() * T.linear().transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-9 || T.linear().determinant() < 0.0) {
    throw std::invalid_argument(fmt::format("{}: frames.tracker_T_base.rotation_matrix is not a rotation", source));
  }
  f.model.identified.world_T_base = T;
  const json& smr = at(frames, "flange_p_smr_m", "frames.", source);
  if (!smr.is_array() || smr.empty()) throw std::invalid_argument(fmt::format("{}: frames.flange_p_smr_m must list >= 1 reflector", source));
  for (const json& s : smr) f.model.flange_p_smr_m.push_back(vector3(s, "flange_p_smr_m", source));
  f.model.identified.flange_T_tool = km::Pose::Identity();
  f.model.identified.flange_T_tool.translation() = f.model.flange_p_smr_m[0];
  const json& terms = at(j, "terms", "", source);
  f.term_set = at(terms, "set", "terms.", source).get<std::string>();
  const json& compliance = at(terms, "compliance", "terms.", source);
  if (!compliance.is_null()) {
    f.model.has_compliance = true;
    for (int k = 0; k < kNumComplianceTerms; ++k) {
      const std::string name = complianceTermName(k);
      f.model.compliance_rad_per_m[static_cast<std::size_t>(k)] =
          number(at(compliance, name.c_str(), "terms.compliance.", source), name, source);
    }
  }
  const json& gain = at(terms, "joint_gain", "terms.", source);
  if (!gain.is_null()) {
    f.model.has_joint_gain = true;
    for (int k = 0; k < kNumGainTerms; ++k) {
      const std::string name = gainTermName(k);
      f.model.joint_gain[k] = number(at(gain, name.c_str(), "terms.joint_gain.", source), name, source);
    }
  }
  f.fit = j.value("fit", json::object());
  f.provenance = j.value("provenance", json::object());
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
    j = json::parse(in);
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
