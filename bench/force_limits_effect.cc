// The measured effect of the force-limit model on the planner's objective (issue 22, item 3):
// the same candidates (the planner's own samples 0..N-1 of a seed, closed once) scored with Q_U under
// force_limits = paper and under statics; prints the Spearman rank correlation over the candidates
// that touched the object, and the contacts per finger of the top grasps under each model, as JSON.
// Not a timing benchmark (no Google Benchmark): a reproducible measurement, docs/measures.md.
//
//   build/bench/force_limits_effect HAND.urdf OBJECT [--scale S] [--samples N] [--seed S] [--top K]
//                                           [--adaptive-closing block_link|quasi_static]
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspq/common/error.h"
#include "graspq/experiments/rank_correlation.h"
#include "graspq/kinematics/urdf_loader.h"
#include "graspq/objects/object_model.h"
#include "graspq/planner/planner.h"
#include "graspq/planner/scoring.h"
#include "graspq/quality/epsilon.h"

namespace {

using graspq::planner::GraspModel;

double QU(const GraspModel& m) {
  const graspq::quality::EpsilonResult r = graspq::quality::ComputeEpsilon(m.grasp, graspq::quality::WrenchSpace::kU);
  return r.status == graspq::quality::EpsilonStatus::kForceClosure ? r.value : 0.0;
}

nlohmann::json ContactsPerFinger(const GraspModel& m) {
  std::map<std::string, int> n;
  for (const auto& c : m.grasp.contacts) ++n[c.finger.empty() ? "palm" : c.finger];
  return n;
}

struct Row {
  std::uint64_t candidate;
  double paper, statics;
  nlohmann::json fingers;
};

nlohmann::json Top(std::vector<Row> rows, bool by_statics, int k) {
  std::stable_sort(rows.begin(), rows.end(), [&](const Row& a, const Row& b) {
    return by_statics ? a.statics > b.statics : a.paper > b.paper;
  });
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < k && i < static_cast<int>(rows.size()); ++i) {
    out.push_back({{"candidate", rows[i].candidate}, {"Q_U_paper", rows[i].paper},
                   {"Q_U_statics", rows[i].statics}, {"contacts_per_finger", rows[i].fingers}});
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    GRASPQ_THROW_UNLESS(argc >= 3, "usage: force_limits_effect HAND.urdf OBJECT [--scale S] [--samples N] "
                        "[--seed S] [--top K] [--adaptive-closing block_link|quasi_static]");
    const std::string urdf = argv[1], object_path = argv[2];
    double scale = 1.0;
    int samples = 1000, top = 5;
    std::uint64_t seed = 1;
    std::string adaptive = "block_link";
    for (int i = 3; i + 1 < argc; i += 2) {
      const std::string flag = argv[i], value = argv[i + 1];
      if (flag == "--scale") scale = std::stod(value);
      else if (flag == "--samples") samples = std::stoi(value);
      else if (flag == "--seed") seed = std::stoull(value);
      else if (flag == "--top") top = std::stoi(value);
      else if (flag == "--adaptive-closing") adaptive = value;
      else throw graspq::InputError("unknown option " + flag);
    }
    const graspq::kinematics::HandModel hand = graspq::kinematics::LoadHand(urdf);
    graspq::objects::LoadOptions lo;
    lo.scale = scale;
    lo.repair.check_self_intersections = false;
    const graspq::objects::ObjectModel object = graspq::objects::LoadObject(object_path, lo);
    const graspq::planner::PlanningScene scene = graspq::planner::ObjectOnTable(object, 0.0);
    graspq::planner::PlannerOptions options;  // the planner's defaults: objective qu, paper
    options.max_samples = samples;
    options.seed = seed;
    options.threads = 1;
    options.closing.adaptive = graspq::planner::ParseAdaptiveClosing(adaptive);
    graspq::planner::ScoringOptions statics = options.scoring;
    statics.force_limits = graspq::quality::ForceLimitModel::kStatics;
    const graspq::planner::PlanningContext ctx(hand, object, scene, options);
    std::vector<Row> rows;
    for (int i = 0; i < samples; ++i) {
      const graspq::planner::CandidateEvaluation e = ctx.Evaluate(ctx.Sample(static_cast<std::uint64_t>(i)));
      if (!e.model || e.closing.contacts.empty()) continue;
      std::vector<int> blocked = e.closing.obstacle_links;
      blocked.insert(blocked.end(), e.closing.self_blocked_links.begin(), e.closing.self_blocked_links.end());
      const GraspModel s = graspq::planner::BuildGraspModel(hand, object, scene.X_WO, e.closing.X_WH, e.closing.q,
                                                            e.closing.contacts, ctx.preshape(), statics, blocked);
      rows.push_back({static_cast<std::uint64_t>(i), QU(*e.model), QU(s), ContactsPerFinger(*e.model)});
    }
    std::vector<double> a, b, fa, fb;
    int fc_paper = 0, fc_statics = 0;
    for (const Row& r : rows) {
      a.push_back(r.paper);
      b.push_back(r.statics);
      fc_paper += r.paper > 0 ? 1 : 0;
      fc_statics += r.statics > 0 ? 1 : 0;
      if (r.paper > 0 && r.statics > 0) {
        fa.push_back(r.paper);
        fb.push_back(r.statics);
      }
    }
    const nlohmann::json out = {
        {"hand", hand.name}, {"object", object_path}, {"scale", scale}, {"samples", samples}, {"seed", seed},
        {"adaptive_closing", graspq::planner::AdaptiveClosingName(options.closing.adaptive)},
        {"candidates_with_contacts", rows.size()},
        {"force_closure", {{"paper", fc_paper}, {"statics", fc_statics}, {"both", fa.size()}}},
        {"spearman_all", graspq::experiments::SpearmanCorrelation(a, b)},  // null when undefined
        {"spearman_both_force_closure", graspq::experiments::SpearmanCorrelation(fa, fb)},
        {"top_paper", Top(rows, false, top)},
        {"top_statics", Top(rows, true, top)},
        {"conventions", "Q_U [N] of the planner's default scoring (mu 0.5, linear cone 8 edges, reference = centre of "
                        "mass); paper = Sec. III-C scalars; statics = the hand's statics with joint stops, link cap "
                        "100 N; not force closure = 0 (tied ranks averaged)"}};
    std::cout << out.dump(2) << "\n";
    return 0;
  } catch (const graspq::InputError& e) {
    std::cerr << "force_limits_effect: " << e.what() << "\n";
    return 2;
  }
}
