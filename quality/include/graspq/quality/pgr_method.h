#pragma once
/// \file
/// Which definition of the potential grasp robustness (PGR) ComputePgr evaluates.

#include <string>

namespace graspq::quality {

/// The PGR definition (docs/robustness.md, "PGR methods").
enum class PgrMethod {
  /// graspq's definition (the default everywhere): the grasp kept fixed for every contact-state
  /// combination (reference point, normals, K = (Ks⁻¹ + J Kq⁻¹ Jᵀ)⁻¹), a sliding contact keeps the
  /// column G_i n_i; the PCR of each combination by PcrOptions::method; pruned best-first search.
  kGraspq,
  /// A reproduction of the SynGrasp toolbox's BruteForcePGR.m / SGVcost_PGR.m (Pozzi et al. code,
  /// RA-L 2017), quirks included: the virtual object re-made for every combination, the world-z
  /// column for a sliding contact, Bicchi's cost; exhaustive. Never the default (pgr_syngrasp.h).
  kSyngrasp,
};

/// "graspq", "syngrasp".
const char* PgrMethodName(PgrMethod method);
/// Parses "graspq" / "syngrasp"; throws InputError naming `field` otherwise.
PgrMethod ParsePgrMethod(const std::string& text, const std::string& field = "pgr_method");

}  // namespace graspq::quality
