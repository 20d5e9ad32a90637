#include "io/uncertainty_json.h"

#include <cmath>

#include "graspq/common/error.h"

namespace graspq::app {
namespace {

using nlohmann::json;

constexpr double kHalfPi = 1.57079632679489661923;

double NumberField(const json& j, const std::string& source, const std::string& path) {
  GRASPQ_THROW_UNLESS(j.is_number(), source, ": ", path, ": expected a number, got ", j.dump());
  const double v = j.get<double>();
  GRASPQ_THROW_UNLESS(std::isfinite(v), source, ": ", path, ": must be finite, got ", v);
  return v;
}

/// Reads {"position", "normal_angle"} of `j` (either may be absent: `*u` keeps its value).
void ReadContactUncertainty(const json& j, const std::string& source, const std::string& path, double length_to_m,
                            const std::vector<std::string>& allowed, quality::ContactUncertainty* u) {
  GRASPQ_THROW_UNLESS(j.is_object(), source, ": ", path, ": expected an object, got ", j.dump());
  for (const auto& [key, value] : j.items()) {
    bool known = false;
    for (const auto& a : allowed) known = known || a == key;
    GRASPQ_THROW_UNLESS(known, source, ": ", path, ".", key, ": unknown field (expected one of position, ",
                        "normal_angle", allowed.size() > 2 ? ", samples, seed, icr, icr_threshold, object_pose" : "",
                        ")");
  }
  if (j.contains("position")) {
    const double r = NumberField(j["position"], source, path + ".position");
    GRASPQ_THROW_UNLESS(r >= 0.0, source, ": ", path, ".position: must be a number >= 0, got ", r);
    u->position = r * length_to_m;
  }
  if (j.contains("normal_angle")) {
    const double t = NumberField(j["normal_angle"], source, path + ".normal_angle");
    GRASPQ_THROW_UNLESS(t >= 0.0 && t < kHalfPi, source, ": ", path,
                        ".normal_angle: must be in [0, pi/2) rad (below 90 degrees), got ", t);
    u->normal_angle = t;
  }
}

/// {"translation": τ (file length unit), "rotation": φ [rad]}, either may be absent (0).
quality::ObjectPoseUncertainty ReadObjectPose(const json& j, const std::string& source, double length_to_m) {
  const std::string path = "uncertainty.object_pose";
  GRASPQ_THROW_UNLESS(j.is_object(), source, ": ", path, ": expected an object, got ", j.dump());
  quality::ObjectPoseUncertainty pose;
  for (const auto& [key, value] : j.items()) {
    GRASPQ_THROW_UNLESS(key == "translation" || key == "rotation", source, ": ", path, ".", key,
                        ": unknown field (expected translation, rotation)");
  }
  if (j.contains("translation")) {
    const double t = NumberField(j["translation"], source, path + ".translation");
    GRASPQ_THROW_UNLESS(t >= 0.0, source, ": ", path, ".translation: must be a number >= 0, got ", t);
    pose.translation = t * length_to_m;
  }
  if (j.contains("rotation")) {
    const double r = NumberField(j["rotation"], source, path + ".rotation");
    GRASPQ_THROW_UNLESS(r >= 0.0 && r < kHalfPi, source, ": ", path,
                        ".rotation: must be in [0, pi/2) rad (below 90 degrees), got ", r);
    pose.rotation = r;
  }
  return pose;
}

json Vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::optional<UncertaintySpec> ParseUncertainty(const json& doc, const std::string& source, double length_to_m) {
  const json& contacts = doc.at("contacts");
  bool any = doc.contains("uncertainty");
  for (const auto& c : contacts) any = any || (c.is_object() && c.contains("uncertainty"));
  if (!any) return std::nullopt;
  UncertaintySpec spec;
  quality::ContactUncertainty all;
  if (doc.contains("uncertainty")) {
    const json& u = doc["uncertainty"];
    ReadContactUncertainty(u, source, "uncertainty", length_to_m,
                           {"position", "normal_angle", "samples", "seed", "icr", "icr_threshold", "object_pose"}, &all);
    if (u.contains("object_pose")) spec.options.object_pose = ReadObjectPose(u["object_pose"], source, length_to_m);
    if (u.contains("samples")) {
      GRASPQ_THROW_UNLESS(u["samples"].is_number_integer() && u["samples"].get<long long>() >= 0 &&
                              u["samples"].get<long long>() <= 1000000,
                          source, ": uncertainty.samples: expected an integer in [0, 1000000], got ", u["samples"].dump());
      spec.options.samples = u["samples"].get<int>();
    }
    if (u.contains("seed")) {
      GRASPQ_THROW_UNLESS(u["seed"].is_number_unsigned(), source,
                          ": uncertainty.seed: expected a non-negative integer, got ", u["seed"].dump());
      spec.options.seed = u["seed"].get<std::uint64_t>();
    }
    if (u.contains("icr")) {
      GRASPQ_THROW_UNLESS(u["icr"].is_boolean(), source, ": uncertainty.icr: expected true or false, got ",
                          u["icr"].dump());
      spec.options.icr = u["icr"].get<bool>();
    }
    if (u.contains("icr_threshold")) {
      const double t = NumberField(u["icr_threshold"], source, "uncertainty.icr_threshold");
      GRASPQ_THROW_UNLESS(t >= 0.0, source, ": uncertainty.icr_threshold: must be a number >= 0 [N], got ", t);
      spec.options.icr_threshold = t;
    }
  }
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    quality::ContactUncertainty u = all;
    if (contacts[i].is_object() && contacts[i].contains("uncertainty")) {
      ReadContactUncertainty(contacts[i]["uncertainty"], source, "contacts[" + std::to_string(i) + "].uncertainty",
                             length_to_m, {"position", "normal_angle"}, &u);
    }
    spec.contacts.push_back(u);
  }
  return spec;
}

json WorstCaseMeasure(const quality::Grasp& grasp, quality::WrenchSpace space, const UncertaintySpec& spec,
                      const quality::EpsilonOptions& epsilon) {
  quality::WorstCaseOptions options = spec.options;
  options.epsilon = epsilon;
  return WorstCaseToJson(quality::ComputeWorstCaseEpsilon(grasp, space, spec.contacts, options), options);
}

json WorstCaseToJson(const quality::WorstCaseResult& r, const quality::WorstCaseOptions& options) {
  json positions = json::array();
  json angles = json::array();
  for (const auto& u : r.uncertainty) {
    positions.push_back(u.position);
    angles.push_back(u.normal_angle);
  }
  json j = {{"status", quality::ToString(r.status)},
            {"lower", r.lower},
            {"upper", r.upper},
            {"support_shift", r.support_shift},
            {"nominal_lower", r.nominal.lower},
            {"samples", r.samples},
            {"worst_sample", r.worst_sample},
            {"seed", options.seed},
            {"uncertainty", {{"position_m", positions}, {"normal_angle_rad", angles}}},
            {"force_scale", r.force_scale},
            {"bound", "certified lower = force_scale * (nominal lower - support_shift) (docs/measures.md, Quality "
                      "under uncertainty); upper = min certified upper of the nominal and the sampled extreme grasps"}};
  if (r.object_pose.Active()) {
    json cp = json::array();
    json ca = json::array();
    for (const auto& u : r.combined) {
      cp.push_back(u.position);
      ca.push_back(u.normal_angle);
    }
    j["object_pose"] = {{"translation_m", r.object_pose.translation}, {"rotation_rad", r.object_pose.rotation}};
    j["combined_uncertainty"] = {{"position_m", cp}, {"normal_angle_rad", ca}};
  }
  if (r.icr_radius) {
    j["icr_radius_m"] = *r.icr_radius;
    j["icr_threshold"] = options.icr_threshold;
  }
  if (!r.witness.empty()) {
    json w = json::array();
    for (const auto& c : r.witness) w.push_back({{"position", Vec3(c.p_WC)}, {"normal", Vec3(c.n_WC)}});
    j["witness"] = w;
  }
  return j;
}

}  // namespace graspq::app
