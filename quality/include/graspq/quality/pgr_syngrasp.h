#pragma once
/// \file
/// The PGR as the SynGrasp toolbox computes it: a reproduction of BruteForcePGR.m and SGVcost_PGR.m
/// (the code of Pozzi, Malvezzi, Prattichizzo, RA-L 2(1):329–336, 2017, shipped with SynGrasp 2.2),
/// with the toolbox's quirks, so that graspq can give the numbers behind the paper's figures. It is
/// selected by PgrOptions::method = PgrMethod::kSyngrasp and is never a default. docs/robustness.md
/// ("PGR methods") lists what differs from graspq's own definition:
///  - the virtual object is re-made for every combination (SGmakeObject): its centre is the centroid
///    of the contacts that are not detached and every normal is recomputed as n_i = unit(c − p_i); the
///    model's reference point and normals are not used;
///  - a sliding contact keeps one force coordinate s_i selected by the WORLD z axis (SelectionMatrix:
///    column G_i e_z, row e_zᵀ J_i, stiffness e_zᵀ Ks_i e_z), while the cost reads s_i as a force along
///    n_i;
///  - the stiffness of a combination is the contact stiffness Ks alone for the feasibility test and
///    for G_K^R = Ks Gᵀ (G Ks Gᵀ)⁻¹; its controllable internal forces E are the range of
///    SGquasistaticMaps' P, i.e. E = N(G) ∩ (R(K J S) + R(K Gᵀ)) with K = (Ks⁻¹ + J Kq⁻¹ Jᵀ)⁻¹;
///  - the PCR of a combination is 1/(V*/n_a) with Bicchi's cost V over the n_a = sticking + sliding
///    contacts (sticking: σ = f_min − f·n, ‖f‖ − f_max, ‖f‖/√(1+μ²) − f·n; sliding: f_min − s,
///    |s| − f_max), reported even when V* sits in its penalty branch (the toolbox's tiny values);
///  - every one of the 3^nc combinations is evaluated (no pruning); a combination is rejected (value
///    0) when rank(G_c) < 6 or no contact is left.
/// Unlike the toolbox, V is minimised to convergence (damped Newton on the convex V instead of
/// fminsearch with TolX = TolFun = 1e-3), so graspq's value is never below the toolbox's.

#include <vector>

#include "graspq/quality/robustness.h"

namespace graspq::quality {

/// PCR of one contact-state combination as BruteForcePGR evaluates it (see the file comment). Uses the
/// model's contact points, μ, f_max, J, Kq, Ks (world blocks), S and nz, f_min, w and ρ (moment rows of
/// G and of w are divided by ρ; the result does not depend on it); PcrOptions::bicchi_k,
/// internal_forces and grasp_rank_tolerance (σ_6(G_c) > tolerance · σ_1(G_c)); PcrOptions::method is
/// ignored (always the Bicchi cost). Result: method kBicchiCost; value = n_a / V* (N²); status kOptimal
/// when every σ at the optimum is below −k (strictly feasible), kNoFeasibleForce when V* is in its
/// penalty branch (value is then the toolbox's tiny number, ≤ 2 k² n_a), kRankDeficient (value 0),
/// kSolverFailure if Newton did not converge (value from the last iterate). force_world holds the
/// force the cost assumed (sliding: s_i n_i with the re-made normal). Throws InputError on an invalid
/// model or options, a state vector of the wrong size, or limit_force_magnitude = false (the toolbox
/// always bounds ‖f‖ by f_max).
PcrResult ComputeSyngraspCombinationPcr(const RobustnessModel& model,
                                        const std::vector<ContactState>& states,
                                        const PcrOptions& options = {});

/// PGR as BruteForcePGR computes it: the largest ComputeSyngraspCombinationPcr value over the 3^g
/// combinations of the state groups (RobustnessModel::pgr_groups; g = nc without groups), ties to the
/// lowest index (permn order, as MATLAB's max). Honours PgrOptions::max_evaluations (combinations
/// whose cost is minimised, in index order), time_limit_seconds (between batches) and threads (the
/// result does not depend on it); `prune` and `warm_start` do not apply. pruned_rank counts the
/// rejected combinations; upper_bound is the value when optimal, else max(value, 1/(2 v(−(f_max −
/// f_min)/2))) with the largest f_max (Jensen's bound on 1/cost). Throws InputError as
/// ComputeSyngraspCombinationPcr and when g > kMaxPgrGroups.
PgrResult ComputeSyngraspPgr(const RobustnessModel& model, const PgrOptions& options = {});

}  // namespace graspq::quality
