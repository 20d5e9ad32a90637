#include "graspq/planner/approach.h"

#include <chrono>
#include <cmath>
#include <mutex>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "graspq/common/error.h"
#include "graspq/kinematics/forward_kinematics.h"

namespace graspq::planner {
namespace ob = ompl::base;
namespace og = ompl::geometric;

void ApproachOptions::Validate() const {
  GRASPQ_THROW_UNLESS(std::isfinite(standoff) && standoff > 0, "approach.standoff must be > 0 [m], got ", standoff);
  GRASPQ_THROW_UNLESS(std::isfinite(margin) && margin > 0, "approach.margin must be > 0 [m], got ", margin);
  GRASPQ_THROW_UNLESS(max_iterations >= 1, "approach.max_iterations must be >= 1, got ", max_iterations);
  GRASPQ_THROW_UNLESS(std::isfinite(time_limit) && time_limit > 0, "approach.time_limit must be > 0 [s], got ",
                      time_limit);
  GRASPQ_THROW_UNLESS(resolution > 0 && resolution < 1, "approach.resolution must be in (0, 1), got ", resolution);
  GRASPQ_THROW_UNLESS(up_W.allFinite() && up_W.norm() > 0, "approach.up_W must be a non-zero vector, got ",
                      up_W.transpose());
}

const char* ApproachStatusName(ApproachStatus status) {
  switch (status) {
    case ApproachStatus::kNotChecked: return "not_checked";
    case ApproachStatus::kSuccess: return "success";
    case ApproachStatus::kStartInCollision: return "start_in_collision";
    case ApproachStatus::kGoalInCollision: return "goal_in_collision";
    case ApproachStatus::kNoPath: return "no_path";
    case ApproachStatus::kTimeLimit: return "time_limit";
  }
  return "not_checked";
}

namespace {

/// Uniform SE(3) sampler that uses only its own, seeded, OMPL RNG.
class SeededSe3Sampler final : public ob::StateSampler {
 public:
  SeededSe3Sampler(const ob::StateSpace* space, std::uint32_t seed) : ob::StateSampler(space) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* state) override {
    auto* s = state->as<ob::SE3StateSpace::StateType>();
    const auto& b = space_->as<ob::SE3StateSpace>()->getBounds();
    s->setXYZ(rng_.uniformReal(b.low[0], b.high[0]), rng_.uniformReal(b.low[1], b.high[1]),
              rng_.uniformReal(b.low[2], b.high[2]));
    double q[4];
    rng_.quaternion(q);
    s->rotation().x = q[0];
    s->rotation().y = q[1];
    s->rotation().z = q[2];
    s->rotation().w = q[3];
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    space_->copyState(state, near);
    auto* s = state->as<ob::SE3StateSpace::StateType>();
    s->setXYZ(s->getX() + rng_.uniformReal(-distance, distance), s->getY() + rng_.uniformReal(-distance, distance),
              s->getZ() + rng_.uniformReal(-distance, distance));
    space_->enforceBounds(state);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) override {
    space_->copyState(state, mean);
    auto* s = state->as<ob::SE3StateSpace::StateType>();
    s->setXYZ(s->getX() + stdDev * rng_.gaussian01(), s->getY() + stdDev * rng_.gaussian01(),
              s->getZ() + stdDev * rng_.gaussian01());
    space_->enforceBounds(state);
  }
};

void SetState(ob::State* state, const Eigen::Isometry3d& X) {
  auto* s = state->as<ob::SE3StateSpace::StateType>();
  s->setXYZ(X.translation().x(), X.translation().y(), X.translation().z());
  const Eigen::Quaterniond q(X.linear());
  s->rotation().x = q.x();
  s->rotation().y = q.y();
  s->rotation().z = q.z();
  s->rotation().w = q.w();
}

Eigen::Isometry3d GetPose(const ob::State* state) {
  const auto* s = state->as<ob::SE3StateSpace::StateType>();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(s->rotation().w, s->rotation().x, s->rotation().y, s->rotation().z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(s->getX(), s->getY(), s->getZ());
  return X;
}

}  // namespace

ApproachResult CheckApproach(const kinematics::HandModel& hand, const CollisionScene& scene,
                             const Eigen::Isometry3d& X_WH_pregrasp, const Eigen::VectorXd& q_preshape,
                             const Eigen::Vector3d& a_H, std::uint32_t seed, const ApproachOptions& options) {
  options.Validate();
  kinematics::CheckJointVector(hand, q_preshape, "approach pre-shape");
  GRASPQ_THROW_UNLESS(a_H.allFinite() && a_H.norm() > 0, "approach axis must be non-zero, got ", a_H.transpose());
  static std::once_flag quiet;
  std::call_once(quiet, [] { ompl::msg::noOutputHandler(); });
  const auto t0 = std::chrono::steady_clock::now();
  ApproachResult result;
  const Eigen::Vector3d a_W = (X_WH_pregrasp.linear() * a_H).normalized();

  // Validity: every link with geometry free of the object and the obstacles, hand in pre-shape.
  std::vector<int> links;
  for (int l = 0; l < static_cast<int>(hand.links.size()); ++l) {
    if (scene.HasGeometry(l)) links.push_back(l);
  }
  auto valid_pose = [&hand, &scene, &links, &q_preshape](const Eigen::Isometry3d& X_WH) {
    kinematics::LinkPoses X;
    kinematics::ForwardKinematics(hand, X_WH, q_preshape, &X);
    for (int l : links) {
      if (scene.Collide(l, X[static_cast<std::size_t>(l)]).any()) return false;
    }
    return true;
  };
  auto finish = [&](ApproachStatus status) {
    result.status = status;
    result.success = status == ApproachStatus::kSuccess;
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
  };
  if (!valid_pose(X_WH_pregrasp)) return finish(ApproachStatus::kGoalInCollision);

  // Stand-off pose: straight back along −a_W, else tilted toward up (in the plane of −a_W and up).
  const Eigen::Vector3d back = -a_W;
  const Eigen::Vector3d up = options.up_W.normalized();
  const Eigen::Vector3d up_perp = up - up.dot(back) * back;
  std::vector<double> tilts = {0.0};
  if (options.tilt_backoff && up_perp.norm() > 1e-9) tilts.insert(tilts.end(), {30.0, 60.0, 90.0});
  bool start_free = false;
  for (double tilt : tilts) {
    const double t = tilt * M_PI / 180.0;
    result.backoff_W = tilt == 0.0 ? back : (std::cos(t) * back + std::sin(t) * up_perp.normalized()).normalized();
    result.backoff_tilt_deg = tilt;
    result.X_WH_start = X_WH_pregrasp;
    result.X_WH_start.translation() += options.standoff * result.backoff_W;
    if (valid_pose(result.X_WH_start)) {
      start_free = true;
      break;
    }
  }
  if (!start_free) return finish(ApproachStatus::kStartInCollision);

  auto space = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds bounds(3);
  for (int k = 0; k < 3; ++k) {
    const double lo = std::min(X_WH_pregrasp.translation()[k], result.X_WH_start.translation()[k]) - options.margin;
    const double hi = std::max(X_WH_pregrasp.translation()[k], result.X_WH_start.translation()[k]) + options.margin;
    bounds.setLow(k, lo);
    bounds.setHigh(k, hi);
  }
  space->setBounds(bounds);
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) -> ob::StateSamplerPtr { return std::make_shared<SeededSe3Sampler>(s, seed); });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(
      [&valid_pose](const ob::State* state) { return valid_pose(GetPose(state)); });
  si->setStateValidityCheckingResolution(options.resolution);
  si->setup();
  ob::ScopedState<ob::SE3StateSpace> start(space), goal(space);
  SetState(start.get(), result.X_WH_start);
  SetState(goal.get(), X_WH_pregrasp);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal);
  og::RRTConnect planner(si);
  planner.setNearestNeighbors<ompl::NearestNeighborsLinear>();
  planner.setProblemDefinition(pdef);
  planner.setup();
  int iterations = 0;
  bool timed_out = false;
  const auto deadline = t0 + std::chrono::duration<double>(options.time_limit);
  const ob::PlannerTerminationCondition ptc([&]() {
    ++iterations;
    if (iterations > options.max_iterations) return true;
    if (std::chrono::steady_clock::now() > deadline) {
      timed_out = true;
      return true;
    }
    return false;
  });
  const ob::PlannerStatus status = planner.solve(ptc);
  result.iterations = std::min(iterations, options.max_iterations);
  if (status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution()) {
    const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    for (std::size_t i = 0; i < path->getStateCount(); ++i) result.path.push_back(GetPose(path->getState(i)));
    result.path_length = path->length();
    return finish(ApproachStatus::kSuccess);
  }
  return finish(timed_out ? ApproachStatus::kTimeLimit : ApproachStatus::kNoPath);
}

}  // namespace graspq::planner
