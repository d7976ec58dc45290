// `smoothsim fk` and `smoothsim ik`: forward and inverse kinematics of a preset robot, for checking
// poses by hand. Thin: parse → kinematics:: → table or --json. Orientation convention (both
// commands): R = Rz(rz)·Ry(ry)·Rx(rx), angles in degrees (roll rx, pitch ry, yaw rz; fixed axes
// x, then y, then z).

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/units.hpp"
#include "experiments/cli/cli_util.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/options.hpp"
#include "kinematics/forward_kinematics.hpp"
#include "kinematics/inverse_kinematics.hpp"

namespace smoothsim::cli {
namespace {

namespace kin = smoothsim::kinematics;
using nlohmann::json;

using common::kDeg;
constexpr const char* kConvention =
    "Orientation: R = Rz(rz)*Ry(ry)*Rx(rx), degrees (roll about x, then pitch about y, then yaw "
    "about z, all about the fixed world axes). Positions in mm in the robot base frame (presets "
    "have world = base and the tool point on the flange).";

/// rx, ry, rz [rad] of R = Rz(rz)·Ry(ry)·Rx(rx); at ry = ±90° (gimbal lock) rx = 0.
Eigen::Vector3d eulerZyx(const Eigen::Matrix3d& r) {
  const double ry = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  if (std::hypot(r(0, 0), r(1, 0)) < 1e-12) return {0.0, ry, std::atan2(-r(0, 1), r(1, 1))};
  return {std::atan2(r(2, 1), r(2, 2)), ry, std::atan2(r(1, 0), r(0, 0))};
}

kin::Pose poseFromMmDeg(const std::vector<double>& v) {
  kin::Pose pose = kin::Pose::Identity();
  pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]) * 1e-3;
  pose.linear() = (Eigen::AngleAxisd(v[5] * kDeg, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(v[4] * kDeg, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(v[3] * kDeg, Eigen::Vector3d::UnitX()))
                      .matrix();
  return pose;
}

kin::JointVector jointsFromDeg(const std::string& text, const char* option) {
  const std::vector<double> v = parseDoubleList(text, option, kin::kNumJoints);
  kin::JointVector q;
  for (int i = 0; i < kin::kNumJoints; ++i) q[i] = v[static_cast<std::size_t>(i)] * kDeg;
  return q;
}

/// x with rounding noise (|x| < 5e-11) shown as 0, so tables print 0.0000, not -0.0000.
double clean(double x) { return std::abs(x) < 5e-11 ? 0.0 : x; }

void addJoints(json& j, const kin::JointVector& q) {
  for (int i = 0; i < kin::kNumJoints; ++i) j[fmt::format("q{}_deg", i + 1)] = clean(q[i] / kDeg);
}

void addPose(json& j, const kin::Pose& pose) {
  const Eigen::Vector3d p = pose.translation() * 1e3;
  const Eigen::Vector3d e = eulerZyx(pose.linear()) / kDeg;
  j["x_mm"] = clean(p.x());
  j["y_mm"] = clean(p.y());
  j["z_mm"] = clean(p.z());
  j["rx_deg"] = clean(e.x());
  j["ry_deg"] = clean(e.y());
  j["rz_deg"] = clean(e.z());
}

std::string jointsRow(const kin::JointVector& q) {
  std::string row;
  for (int i = 0; i < kin::kNumJoints; ++i) row += fmt::format(" {:>9.4f}", clean(q[i] / kDeg));
  return row;
}

std::string poseLine(const kin::Pose& pose) {
  const Eigen::Vector3d p = pose.translation() * 1e3;
  const Eigen::Vector3d e = eulerZyx(pose.linear()) / kDeg;
  return fmt::format("x {:.4f}  y {:.4f}  z {:.4f} mm   rx {:.4f}  ry {:.4f}  rz {:.4f} deg",
                     clean(p.x()), clean(p.y()), clean(p.z()), clean(e.x()), clean(e.y()),
                     clean(e.z()));
}

/// Names of the joints outside their limits, e.g. "q3 (limits -140..145 deg)".
std::vector<std::string> limitViolations(const kin::RobotModel& model, const kin::JointVector& q) {
  std::vector<std::string> out;
  for (int i = 0; i < kin::kNumJoints; ++i) {
    const kin::Joint& j = model.joints[static_cast<std::size_t>(i)];
    if (q[i] < j.q_min_rad - 1e-12 || q[i] > j.q_max_rad + 1e-12) {
      out.push_back(fmt::format("q{} (limits {:g}..{:g} deg)", i + 1, j.q_min_rad / kDeg,
                                j.q_max_rad / kDeg));
    }
  }
  return out;
}

const char* statusName(kin::IkStatus s) {
  switch (s) {
    case kin::IkStatus::kSuccess: return "success";
    case kin::IkStatus::kUnreachable: return "unreachable";
    case kin::IkStatus::kJointLimits: return "joint_limits";
    case kin::IkStatus::kNotConverged: return "not_converged";
  }
  return "unknown";
}

struct FkSettings {
  std::string robot = "tx200";
  std::string joints_deg;
  bool json = false;
};

void runFk(const FkSettings& s) {
  const kin::RobotModel model = kin::robotByName(s.robot);
  const kin::JointVector q = jointsFromDeg(s.joints_deg, "--joints-deg");
  const kin::ForwardKinematics fk = kin::forwardKinematics(model, q);
  const auto frames = kin::jointFrames(model, q);
  const std::vector<std::string> violations = limitViolations(model, q);
  if (s.json) {
    json j;
    j["robot"] = model.name;
    addJoints(j, q);
    addPose(j, fk.world_T_tool);
    j["within_limits"] = violations.empty();
    j["limit_violations"] = violations;
    json origins = json::array();
    for (const kin::Pose& f : frames) {
      const Eigen::Vector3d o = f.translation() * 1e3;
      origins.push_back({{"x_mm", o.x()}, {"y_mm", o.y()}, {"z_mm", o.z()}});
    }
    j["frame_origins_base"] = origins;
    printJson(j);
    return;
  }
  std::printf("%s forward kinematics\n%s\n\n", model.name.c_str(), kConvention);
  std::printf("joints [deg]  %s\n", jointsRow(q).c_str());
  std::printf("tool pose     %s\n", poseLine(fk.world_T_tool).c_str());
  std::printf("limits        %s\n\n",
              violations.empty() ? "all joints within limits"
                                 : fmt::format("OUTSIDE: {}", fmt::join(violations, ", ")).c_str());
  std::printf("frame   x [mm]      y [mm]      z [mm]      z-axis (base)\n");
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Eigen::Vector3d o = frames[i].translation() * 1e3;
    const Eigen::Vector3d z = frames[i].linear().col(2);
    std::printf("%-5zu %10.4f  %10.4f  %10.4f    (%+.4f, %+.4f, %+.4f)\n", i, clean(o.x()),
                clean(o.y()), clean(o.z()), clean(z.x()), clean(z.y()), clean(z.z()));
  }
}

struct IkSettings {
  std::string robot = "tx200";
  std::string pose_mm_deg;
  std::string reference_deg = "0,0,0,0,0,0";
  bool all = false;
  bool json = false;
};

void runIk(const IkSettings& s) {
  const kin::RobotModel model = kin::robotByName(s.robot);
  const kin::Pose target = poseFromMmDeg(parseDoubleList(s.pose_mm_deg, "--pose-mm-deg", 6));
  const kin::JointVector reference = jointsFromDeg(s.reference_deg, "--reference-deg");
  const kin::IkResult r = kin::inverseKinematics(model, target, reference);
  const std::vector<kin::JointVector> branches =
      s.all ? kin::closedFormIk(model, target) : std::vector<kin::JointVector>{};

  if (s.json) {
    json j;
    j["robot"] = model.name;
    addPose(j["target"], target);
    j["status"] = statusName(r.status);
    j["message"] = r.message;
    addJoints(j, r.q);
    j["position_error_mm"] = r.position_error_m * 1e3;
    j["orientation_error_deg"] = r.orientation_error_rad / kDeg;
    j["iterations"] = r.iterations;
    if (s.all) {
      json list = json::array();
      for (const kin::JointVector& q : branches) {
        json b;
        addJoints(b, q);
        b["distance_to_reference_deg"] = (q - reference).norm() / kDeg;
        list.push_back(b);
      }
      j["solutions_within_limits"] = list;
    }
    printJson(j);
  } else {
    std::printf("%s inverse kinematics\n%s\n\n", model.name.c_str(), kConvention);
    std::printf("target        %s\n", poseLine(target).c_str());
    std::printf("reference     %s  deg\n", jointsRow(reference).c_str());
    std::printf("status        %s%s%s\n", statusName(r.status), r.message.empty() ? "" : ": ",
                r.message.c_str());
    std::printf("joints [deg]  %s\n", jointsRow(r.q).c_str());
    std::printf("residual      %.3g mm, %.3g deg (%d DLS iterations)\n", r.position_error_m * 1e3,
                r.orientation_error_rad / kDeg, r.iterations);
    if (s.all) {
      std::printf("\n%zu closed-form solution(s) within the limits:\n", branches.size());
      std::printf("  #  %9s %9s %9s %9s %9s %9s   |q - ref| [deg]\n", "q1", "q2", "q3", "q4", "q5",
                  "q6");
      for (std::size_t i = 0; i < branches.size(); ++i) {
        std::printf("  %zu %s   %.3f\n", i + 1, jointsRow(branches[i]).c_str(),
                    (branches[i] - reference).norm() / kDeg);
      }
    }
  }
  if (!r.ok()) {
    throw OutcomeFailure(fmt::format("ik: {}: {}", statusName(r.status), r.message));
  }
}

}  // namespace

void addFkCommand(CLI::App& app) {
  const auto [cmd, settings] = addCommand<FkSettings>(
      app, "fk",
      std::string("Forward kinematics: tool pose of a preset robot at given joint angles.\n") +
          kConvention,
      runFk);
  addRobotOption(cmd, settings->robot);
  addRequiredOption(cmd, "--joints-deg", settings->joints_deg, "Joint angles q1,...,q6 [deg]");
  addJsonFlag(cmd, settings->json);
}

void addIkCommand(CLI::App& app) {
  const auto [cmd, settings] = addCommand<IkSettings>(
      app, "ik",
      std::string("Inverse kinematics: the joint angles nearest --reference-deg that reach a tool "
                  "pose, within the joint limits (closed form, all branches; never clamped: an "
                  "unreachable or out-of-limits target is reported and exits non-zero).\n") +
          kConvention,
      runIk);
  addRobotOption(cmd, settings->robot);
  addRequiredOption(cmd, "--pose-mm-deg", settings->pose_mm_deg,
                    "Target tool pose x,y,z [mm], rx,ry,rz [deg] (R = Rz(rz)*Ry(ry)*Rx(rx))");
  addDefaultedOption(cmd, "--reference-deg", settings->reference_deg,
                     "Reference configuration q1,...,q6 [deg]: the solution nearest to it is "
                     "chosen");
  cmd->add_flag("--all", settings->all, "Also list every closed-form solution within the limits");
  addJsonFlag(cmd, settings->json);
}

}  // namespace smoothsim::cli
