#include "toolpath/execution.hpp"

#include "common/units.hpp"
#include "kinematics/forward_kinematics.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace smoothsim::toolpath {
namespace {

using kinematics::IkResult;
using kinematics::IkStatus;
using kinematics::JointVector;
using kinematics::Pose;

const char* statusName(IkStatus status) {
  switch (status) {
    case IkStatus::kSuccess: return "success";
    case IkStatus::kUnreachable: return "unreachable";
    case IkStatus::kJointLimits: return "joint limits";
    case IkStatus::kNotConverged: return "not converged";
  }
  return "unknown";
}

void checkInputs(const Path& path, const ExecutionOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("execution options: " + why);
  for (std::size_t i = 0; i < path.points.size(); ++i) {
    const DwellPoint& p = path.points[i];
    if (!p.position_m.allFinite() || std::abs(p.normal.norm() - 1.0) > 1e-9 ||
        std::abs(p.feed_direction.norm() - 1.0) > 1e-9 ||
        std::abs(p.normal.dot(p.feed_direction)) > 1e-9) {
      throw std::invalid_argument(fmt::format(
          "path point {}: expected a finite position and unit, orthogonal normal and feed "
          "direction (|n| = {}, |t| = {}, n·t = {})",
          i, p.normal.norm(), p.feed_direction.norm(), p.normal.dot(p.feed_direction)));
    }
  }
}

// Both groups share this loop; `identified` == nullptr is BC.
Execution run(const Path& path, const Placement& placement,
              const kinematics::RobotModel& controller,
              const kinematics::PerturbedRobot* identified,
              const kinematics::PerturbedRobot& robot, const ExecutionOptions& options) {
  checkInputs(path, options);
  const auto start = std::chrono::steady_clock::now();
  const Pose world_T_part = worldTPart(controller, placement);

  Execution out;
  out.points.resize(path.points.size());
  ExecutionSummary& summary = out.summary;
  summary.compensated = identified != nullptr;
  summary.n_points = static_cast<int>(path.points.size());

  JointVector q_previous = options.q_reference_start;       // controller joint state
  JointVector q_star_previous = options.q_reference_start;  // identified-model solution
  JointVector q_effective_previous = options.q_reference_start;  // ... before its joint terms
  const bool joint_terms = identified != nullptr && kinematics::hasJointErrors(*identified);
  const auto fail = [&](int i, const IkResult& ik, const char* which) {
    ExecutedPoint& e = out.points[static_cast<std::size_t>(i)];
    e.status = ik.status;
    e.message = fmt::format("{} IK: {} ({})", which, statusName(ik.status), ik.message);
    ++summary.n_failed;
    if (summary.first_failure < 0) {
      summary.first_failure = i;
      summary.message = fmt::format("point {} (line {}, pass {}): {}", i,
                                    path.points[static_cast<std::size_t>(i)].line,
                                    path.points[static_cast<std::size_t>(i)].pass, e.message);
    }
  };

  for (int i = 0; i < summary.n_points; ++i) {
    const DwellPoint& point = path.points[static_cast<std::size_t>(i)];
    ExecutedPoint& e = out.points[static_cast<std::size_t>(i)];
    e.world_T_target = world_T_part * partTTool(point, placement);
    e.world_T_commanded = e.world_T_target;
    if (identified != nullptr) {
      IkResult ik_m = kinematics::inverseKinematics(identified->geometric, e.world_T_target,
                                                    q_effective_previous, options.ik);
      summary.ik_iterations += ik_m.iterations;
      if (!ik_m.ok()) {
        fail(i, ik_m, "identified-model");
        continue;
      }
      q_effective_previous = ik_m.q;
      q_star_previous = ik_m.q;
      if (joint_terms) {  // the commanded angles the model's joint terms deflect onto ik_m.q
        q_star_previous = kinematics::commandedJointAngles(*identified, ik_m.q);
        const double residual =
            (kinematics::effectiveJointAngles(*identified, q_star_previous) - ik_m.q)
                .cwiseAbs()
                .maxCoeff();
        if (!(residual <= 1e-12)) {
          ik_m.status = IkStatus::kNotConverged;
          ik_m.message = fmt::format("joint terms not inverted (residual {:.3g} rad)", residual);
          fail(i, ik_m, "identified-model");
          continue;
        }
      }
      e.world_T_commanded = kinematics::toolPose(controller, q_star_previous);
    }
    const IkResult ik =
        kinematics::inverseKinematics(controller, e.world_T_commanded, q_previous, options.ik);
    summary.ik_iterations += ik.iterations;
    if (!ik.ok()) {
      fail(i, ik, "controller (nominal)");
      continue;
    }
    if (identified != nullptr) {
      summary.max_command_mismatch_rad =
          std::max(summary.max_command_mismatch_rad, (ik.q - q_star_previous).cwiseAbs().maxCoeff());
    }
    q_previous = ik.q;
    e.q = ik.q;
    e.world_T_actual = kinematics::toolPose(robot, ik.q);
    e.error = pathError(point, world_T_part, e.world_T_actual);
  }
  if (summary.n_failed == 0) {
    summary.message = fmt::format("all {} points reached", summary.n_points);
  } else {
    summary.message = fmt::format("{} of {} points failed; first: {}", summary.n_failed,
                                  summary.n_points, summary.message);
  }
  summary.time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

JointVector ExecutionOptions::defaultReferencePosture() {
  using common::kDeg;
  JointVector q;
  q << 0.0, 30.0 * kDeg, 90.0 * kDeg, 0.0, 60.0 * kDeg, 0.0;
  return q;
}

bool ExecutionOptions::IsValid(std::string* error) const {
  if (!ik.IsValid(error)) return false;
  if (!q_reference_start.allFinite()) {
    if (error != nullptr) *error = "q_reference_start must be finite";
    return false;
  }
  return true;
}

Execution executePath(const Path& path, const Placement& placement,
                      const kinematics::RobotModel& controller,
                      const kinematics::PerturbedRobot& robot, const ExecutionOptions& options) {
  return run(path, placement, controller, nullptr, robot, options);
}

Execution executeCompensatedPath(const Path& path, const Placement& placement,
                                 const kinematics::RobotModel& controller,
                                 const kinematics::RobotModel& identified,
                                 const kinematics::PerturbedRobot& robot,
                                 const ExecutionOptions& options) {
  const kinematics::PerturbedRobot model = kinematics::exactRobot(identified);
  return run(path, placement, controller, &model, robot, options);
}

Execution executeCompensatedPath(const Path& path, const Placement& placement,
                                 const kinematics::RobotModel& controller,
                                 const kinematics::PerturbedRobot& identified,
                                 const kinematics::PerturbedRobot& robot,
                                 const ExecutionOptions& options) {
  return run(path, placement, controller, &identified, robot, options);
}

PathError pathError(const DwellPoint& point, const Pose& world_T_part, const Pose& world_T_actual) {
  // Everything in the part frame.
  const Pose part_T_actual = world_T_part.inverse() * world_T_actual;
  const Eigen::Vector3d& n = point.normal;
  const Eigen::Vector3d& t_along = point.feed_direction;
  const Eigen::Vector3d t_across = n.cross(t_along);
  const Eigen::Vector3d dp = part_T_actual.translation() - point.position_m;
  PathError e;
  e.normal_m = dp.dot(n);
  e.along_m = dp.dot(t_along);
  e.across_m = dp.dot(t_across);
  // Rotation taking the target axis a = −n to the actual axis b: axis a × b, angle atan2(|a×b|, a·b).
  const Eigen::Vector3d a = -n;
  const Eigen::Vector3d b = part_T_actual.linear().col(2);
  const Eigen::Vector3d axb = a.cross(b);
  const double s = axb.norm();
  if (s > 0.0) {
    const Eigen::Vector3d phi = std::atan2(s, a.dot(b)) / s * axb;
    e.tilt_along_rad = phi.dot(t_across);
    e.tilt_across_rad = phi.dot(t_along);
  }
  return e;
}

PathErrorStatistics pathErrorStatistics(const Path& path, const Execution& execution,
                                        bool aperture_only) {
  if (execution.points.size() != path.points.size()) {
    throw std::invalid_argument(fmt::format("pathErrorStatistics: execution has {} points, path {}",
                                            execution.points.size(), path.points.size()));
  }
  PathErrorStatistics s;
  double en_sum = 0, en_sq = 0, et_sq = 0, along = 0, across = 0, tilt_sq = 0, pos_sq = 0;
  for (std::size_t i = 0; i < path.points.size(); ++i) {
    if (aperture_only && !path.points[i].in_aperture) continue;
    const ExecutedPoint& e = execution.points[i];
    if (!e.ok()) {
      ++s.n_failed;
      continue;
    }
    ++s.n_points;
    const PathError& err = e.error;
    const double et = std::hypot(err.along_m, err.across_m);
    const double tilt = std::hypot(err.tilt_along_rad, err.tilt_across_rad);
    const double pos = std::sqrt(err.normal_m * err.normal_m + et * et);
    en_sum += err.normal_m;
    en_sq += err.normal_m * err.normal_m;
    et_sq += et * et;
    along += err.along_m;
    across += err.across_m;
    tilt_sq += tilt * tilt;
    pos_sq += pos * pos;
    s.en_max_m = std::max(s.en_max_m, std::abs(err.normal_m));
    s.et_max_m = std::max(s.et_max_m, et);
    s.tilt_max_rad = std::max(s.tilt_max_rad, tilt);
    s.position_max_m = std::max(s.position_max_m, pos);
  }
  if (s.n_points == 0) return s;
  const double n = s.n_points;
  s.en_mean_m = en_sum / n;
  s.en_rms_m = std::sqrt(en_sq / n);
  s.en_std_m = std::sqrt(std::max(0.0, en_sq / n - s.en_mean_m * s.en_mean_m));
  s.et_rms_m = std::sqrt(et_sq / n);
  s.along_mean_m = along / n;
  s.across_mean_m = across / n;
  s.tilt_rms_rad = std::sqrt(tilt_sq / n);
  s.position_rms_m = std::sqrt(pos_sq / n);
  return s;
}

}  // namespace smoothsim::toolpath
