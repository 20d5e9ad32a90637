#include "graspq/quality/pgr_method.h"

#include "graspq/common/error.h"

namespace graspq::quality {

const char* PgrMethodName(PgrMethod method) {
  return method == PgrMethod::kSyngrasp ? "syngrasp" : "graspq";
}

PgrMethod ParsePgrMethod(const std::string& text, const std::string& field) {
  if (text == "graspq") return PgrMethod::kGraspq;
  if (text == "syngrasp") return PgrMethod::kSyngrasp;
  throw InputError(field + ": unknown PGR method '" + text + "' (expected graspq or syngrasp)");
}

}  // namespace graspq::quality
