#include "graspq/quality/grasp.h"

#include <cmath>

#include "graspq/common/error.h"
#include "graspq/quality/grasp_matrix.h"

namespace graspq::quality {

void ConeOptions::Validate() const {
  if (model == ConeModel::kLinear) {
    GRASPQ_THROW_UNLESS(edges >= 3 && edges <= 4096,
                        "cone.edges: a linear cone needs between 3 and 4096 edges, got ", edges);
  }
}

void Grasp::Validate() const {
  ValidateContacts(contacts);
  cone.Validate();
  if (reference_point) {
    GRASPQ_THROW_UNLESS(reference_point->allFinite(), "reference_point: not finite (",
                        reference_point->transpose(), ")");
  }
  if (torque_radius) {
    GRASPQ_THROW_UNLESS(std::isfinite(*torque_radius) && *torque_radius > 0.0,
                        "torque_radius: must be a finite number > 0, got ", *torque_radius);
  }
  if (object) {
    GRASPQ_THROW_UNLESS(object->p_WCm.allFinite(), "object.center_of_mass: not finite (",
                        object->p_WCm.transpose(), ")");
    GRASPQ_THROW_UNLESS(std::isfinite(object->surface_radius) && object->surface_radius > 0.0,
                        "object.surface_radius: must be a finite number > 0, got ",
                        object->surface_radius);
  }
  GRASPQ_THROW_UNLESS(statics.has_value() == (force_limits == ForceLimitModel::kStatics),
                      "force_limits: '", ToString(force_limits), "' ",
                      statics ? "given together with the hand's statics (only 'statics' uses them)"
                              : "needs the hand's statics (hand_jacobian with joint_torque_limits "
                                "and/or actuator efforts)");
  if (statics) statics->Validate(static_cast<int>(contacts.size()));
  if (actuation) {
    const Eigen::MatrixXd& A = *actuation;
    const auto nc = static_cast<Eigen::Index>(contacts.size());
    GRASPQ_THROW_UNLESS(A.rows() >= 1,
                        "actuation: the matrix has no rows (needs n_a >= 1 actuators)");
    GRASPQ_THROW_UNLESS(A.cols() == nc, "actuation: expected n_a x n_c with n_c = ", nc,
                        " columns (one per contact), got ", A.rows(), " x ", A.cols());
    for (Eigen::Index a = 0; a < A.rows(); ++a) {
      for (Eigen::Index j = 0; j < A.cols(); ++j) {
        GRASPQ_THROW_UNLESS(std::isfinite(A(a, j)) && A(a, j) >= 0.0, "actuation[", a, "][", j,
                            "]: entries must be finite and >= 0, got ", A(a, j));
      }
    }
    for (Eigen::Index j = 0; j < nc; ++j) {
      GRASPQ_THROW_UNLESS(A.col(j).maxCoeff() > 0.0, "actuation: contact ", j,
                          " is reached by no actuator (column ", j, " is all zero)");
    }
  }
}

WrenchConventions ResolveConventions(const Grasp& grasp) {
  grasp.Validate();
  WrenchConventions conv;
  conv.force_limits = grasp.force_limits;
  conv.force_bound = grasp.force_bound;
  conv.cone = grasp.cone;
  if (grasp.reference_point) {
    conv.reference_point = *grasp.reference_point;
    conv.reference_point_source = ReferencePointSource::kGiven;
  } else if (grasp.object) {
    conv.reference_point = grasp.object->p_WCm;
    conv.reference_point_source = ReferencePointSource::kObjectCenterOfMass;
  } else {
    conv.reference_point = ContactCentroid(grasp.contacts);
    conv.reference_point_source = ReferencePointSource::kContactCentroid;
  }
  if (grasp.torque_radius) {
    conv.torque_radius = *grasp.torque_radius;
    conv.torque_radius_source = TorqueRadiusSource::kGiven;
  } else if (grasp.object &&
             conv.reference_point_source == ReferencePointSource::kObjectCenterOfMass) {
    conv.torque_radius = grasp.object->surface_radius;
    conv.torque_radius_source = TorqueRadiusSource::kObjectSurface;
  } else {
    conv.torque_radius = MaxContactDistance(grasp.contacts, conv.reference_point);
    conv.torque_radius_source = TorqueRadiusSource::kMaxContactDistance;
    GRASPQ_THROW_UNLESS(
        conv.torque_radius > 0.0,
        "torque_radius: the default (largest distance from the reference point to a "
        "contact) is 0; give torque_radius explicitly");
  }
  return conv;
}

const char* ToString(ForceBound bound) {
  return bound == ForceBound::kNormal ? "normal" : "magnitude";
}

const char* ToString(ConeModel model) { return model == ConeModel::kLinear ? "linear" : "exact"; }

const char* ToString(ReferencePointSource source) {
  switch (source) {
    case ReferencePointSource::kGiven:
      return "given";
    case ReferencePointSource::kObjectCenterOfMass:
      return "object_center_of_mass";
    case ReferencePointSource::kContactCentroid:
      return "contact_centroid";
  }
  return "unknown";
}

const char* ToString(TorqueRadiusSource source) {
  switch (source) {
    case TorqueRadiusSource::kGiven:
      return "given";
    case TorqueRadiusSource::kObjectSurface:
      return "object_surface";
    case TorqueRadiusSource::kMaxContactDistance:
      return "max_contact_distance";
  }
  return "unknown";
}

const char* ToString(ContactModel model) {
  return model == ContactModel::kHardFinger ? "hard_finger" : "soft_finger";
}

}  // namespace graspq::quality
