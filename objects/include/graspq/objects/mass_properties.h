#pragma once
/// \file
/// Mass properties of a closed, outward-oriented triangle mesh of uniform density, computed with the
/// divergence theorem (exact for the polyhedron, up to rounding): volume, centre of mass, inertia.
///
/// Frames: the centre of mass Cm is given in the object frame O (p_OCm); the inertia tensor is about
/// Cm and expressed in O (I_Cm_O, kg·m²). Principal moments and axes: I_Cm_O = R_OP diag(moments) R_OPᵀ.

#include <Eigen/Core>

#include "graspq/objects/mesh.h"

namespace graspq::objects {

/// Mass properties of a uniform solid. SI units.
struct MassProperties {
  double volume = 0.0;                                 ///< m³ (> 0 for an outward closed mesh)
  double density = 0.0;                                ///< kg/m³
  double mass = 0.0;                                   ///< kg = density · volume
  Eigen::Vector3d p_OCm = Eigen::Vector3d::Zero();     ///< centre of mass in O [m]
  Eigen::Matrix3d I_Cm_O = Eigen::Matrix3d::Zero();    ///< inertia about Cm, expressed in O [kg·m²]
  Eigen::Vector3d principal_moments = Eigen::Vector3d::Zero();  ///< ascending [kg·m²]
  Eigen::Matrix3d R_OP = Eigen::Matrix3d::Identity();  ///< columns: principal axes in O (right-handed)

  /// Inertia about the point p_OQ (parallel-axis theorem), expressed in O.
  Eigen::Matrix3d InertiaAbout(const Eigen::Vector3d& p_OQ) const;
};

/// How the mass is specified: density (default water, 1000 kg/m³), or a total mass that overrides it.
struct MassSpec {
  double density = 1000.0;  ///< kg/m³, used when mass <= 0
  double mass = 0.0;        ///< kg; if > 0 the density is mass / volume
  /// \throws InputError if density is not finite and > 0, or mass is negative / not finite.
  void Validate() const;
};

/// Volume, centre of mass and inertia of the solid bounded by `mesh` (closed, outward oriented;
/// several shells are fine: an inner shell oriented into the cavity subtracts).
/// \throws InputError if the signed volume is not positive (open or inward mesh, or flat) or `spec`
///         is invalid.
MassProperties ComputeMassProperties(const TriangleMesh& mesh, const MassSpec& spec = {});

/// Fills density/mass/principal axes from volume, first and second moments about O:
/// used by ComputeMassProperties and by the analytic primitives.
/// \param volume m³ > 0, \param p_OCm centre of mass, \param J_Cm_O the inertia about Cm *per unit
/// density* (m⁵). \throws InputError if `spec` is invalid or volume <= 0.
MassProperties MakeMassProperties(double volume, const Eigen::Vector3d& p_OCm,
                                  const Eigen::Matrix3d& J_Cm_O, const MassSpec& spec);

/// Largest distance from `p_OCm` to the surface of `mesh`: the torque radius ρ used by the quality
/// measures to scale torques (exact over vertices for a polyhedron). m.
double TorqueRadius(const TriangleMesh& mesh, const Eigen::Vector3d& p_OCm);

}  // namespace graspq::objects
