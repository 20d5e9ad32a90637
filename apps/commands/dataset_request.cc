// The "planner" section of a dataset manifest (commands/dataset_request.h).
#include "commands/dataset_request.h"

#include <functional>
#include <map>

#include "graspq/common/error.h"

namespace graspq::app {
namespace {

using Setter = std::function<void(const nlohmann::json&, const std::string&, PlanRequest*)>;

Setter Number(double PlanRequest::*field) {
  return [field](const nlohmann::json& v, const std::string& at, PlanRequest* r) {
    GRASPQ_THROW_UNLESS(v.is_number(), at, ": expected a number, got ", v.dump());
    r->*field = v.get<double>();
  };
}
Setter Integer(int PlanRequest::*field) {
  return [field](const nlohmann::json& v, const std::string& at, PlanRequest* r) {
    GRASPQ_THROW_UNLESS(v.is_number_integer(), at, ": expected an integer, got ", v.dump());
    r->*field = v.get<int>();
  };
}
Setter Flag(bool PlanRequest::*field) {
  return [field](const nlohmann::json& v, const std::string& at, PlanRequest* r) {
    GRASPQ_THROW_UNLESS(v.is_boolean(), at, ": expected true or false, got ", v.dump());
    r->*field = v.get<bool>();
  };
}
Setter Text(std::string PlanRequest::*field) {
  return [field](const nlohmann::json& v, const std::string& at, PlanRequest* r) {
    GRASPQ_THROW_UNLESS(v.is_string(), at, ": expected a string, got ", v.dump());
    r->*field = v.get<std::string>();
  };
}

// Manifest key → PlanRequest field (the names of `graspq plan`'s flags, without dashes).
const std::map<std::string, Setter>& Keys() {
  static const std::map<std::string, Setter> keys = {
      {"objective", Text(&PlanRequest::objective)},
      {"grasps", Integer(&PlanRequest::grasps)},
      {"time", Number(&PlanRequest::time)},
      {"samples", Integer(&PlanRequest::samples)},
      {"friction", Number(&PlanRequest::friction)},
      {"force_limits", Text(&PlanRequest::force_limits)},
      {"statics_actuation", Text(&PlanRequest::statics_actuation)},
      {"uncertainty", Number(&PlanRequest::uncertainty_position)},
      {"normal_uncertainty", Number(&PlanRequest::uncertainty_normal_angle)},
      {"table", Flag(&PlanRequest::table)},
      {"table_height", Number(&PlanRequest::table_height)},
      {"refine", Flag(&PlanRequest::refine)},
      {"approach", Flag(&PlanRequest::approach)},
      {"preshape", Text(&PlanRequest::preshape)},
      {"synergies", Integer(&PlanRequest::synergies)},
      {"object_translation_uncertainty", Number(&PlanRequest::uncertainty_object_translation)},
      {"object_rotation_uncertainty", Number(&PlanRequest::uncertainty_object_rotation)},
      {"placement", Text(&PlanRequest::placement)},
      {"adaptive_closing", Text(&PlanRequest::adaptive_closing)},
      {"opposition_ratio", Number(&PlanRequest::opposition_ratio)},
      {"local_search", Number(&PlanRequest::local_search)},
  };
  return keys;
}

}  // namespace

PlanRequest PlanRequestFromManifest(const nlohmann::json& planner, const std::string& where) {
  PlanRequest r;
  r.time = kDatasetDefaultTime;
  GRASPQ_THROW_UNLESS(planner.is_object(), where, ": expected an object, got ", planner.dump());
  for (const auto& [key, value] : planner.items()) {
    const std::string at = where + "." + key;
    GRASPQ_THROW_UNLESS(key != "seed" && key != "threads", at, ": not a manifest option (each job's seed derives "
                        "from the dataset seed; --threads sets the threads)");
    const auto it = Keys().find(key);
    if (it == Keys().end()) {
      std::string list;
      for (const auto& [k, setter] : Keys()) list += (list.empty() ? "" : ", ") + k;
      throw InputError(at + ": unknown key (allowed: " + list + ")");
    }
    it->second(value, at, &r);
  }
  try {
    MakePlannerOptions(r);  // every value checked before any work
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  return r;
}

}  // namespace graspq::app
