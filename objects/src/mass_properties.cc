// Mass properties by the divergence theorem: the solid is the signed sum of tetrahedra (r, a, b, c)
// over the surface triangles, r a reference point (the vertex mean, for rounding accuracy). For a
// tetrahedron with edge vectors A = [a-r, b-r, c-r] the second moment (covariance) about r is
// det(A)/120 · (Σ e_i e_iᵀ + (Σ e_i)(Σ e_i)ᵀ) (e.g. Tonon, J. Math. Stat. 1(1), 2005). Exact for the
// polyhedron up to rounding.
#include "graspq/objects/mass_properties.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include <Eigen/Eigenvalues>

#include "graspq/common/error.h"

namespace graspq::objects {

Eigen::Matrix3d MassProperties::InertiaAbout(const Eigen::Vector3d& p_OQ) const {
  const Eigen::Vector3d d = p_OCm - p_OQ;
  return I_Cm_O + mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

void MassSpec::Validate() const {
  GRASPQ_THROW_UNLESS(std::isfinite(density) && density > 0, "mass spec: density ", density,
                      " kg/m^3 must be finite and > 0");
  GRASPQ_THROW_UNLESS(std::isfinite(mass) && mass >= 0, "mass spec: mass ", mass,
                      " kg must be finite and >= 0 (0 means: use the density)");
}

MassProperties MakeMassProperties(double volume, const Eigen::Vector3d& p_OCm,
                                  const Eigen::Matrix3d& J_Cm_O, const MassSpec& spec) {
  spec.Validate();
  GRASPQ_THROW_UNLESS(std::isfinite(volume) && volume > 0, "mass properties: volume ", volume,
                      " m^3 must be > 0 (is the mesh closed and outward oriented?)");
  MassProperties m;
  m.volume = volume;
  m.density = spec.mass > 0 ? spec.mass / volume : spec.density;
  m.mass = m.density * volume;
  m.p_OCm = p_OCm;
  m.I_Cm_O = m.density * 0.5 * (J_Cm_O + J_Cm_O.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m.I_Cm_O);
  m.principal_moments = eig.eigenvalues();
  m.R_OP = eig.eigenvectors();
  if (m.R_OP.determinant() < 0) m.R_OP.col(2) *= -1.0;
  return m;
}

MassProperties ComputeMassProperties(const TriangleMesh& mesh, const MassSpec& spec) {
  spec.Validate();
  GRASPQ_THROW_UNLESS(!mesh.triangles.empty(), "mass properties: mesh has no triangles");
  {
    // The divergence theorem needs a closed, consistently oriented surface: every directed edge
    // (a, b) must be matched by exactly one (b, a).
    std::vector<std::pair<int, int>> edges, reversed;
    edges.reserve(3 * mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k) edges.emplace_back(t[k], t[(k + 1) % 3]);
    }
    reversed.reserve(edges.size());
    for (const auto& [a, b] : edges) reversed.emplace_back(b, a);
    std::sort(edges.begin(), edges.end());
    std::sort(reversed.begin(), reversed.end());
    const auto dup = std::adjacent_find(edges.begin(), edges.end());
    GRASPQ_THROW_UNLESS(dup == edges.end(), "mass properties: directed edge (", dup->first, ", ",
                        dup->second, ") is used twice (inconsistent orientation or non-manifold)");
    const auto mismatch = std::mismatch(edges.begin(), edges.end(), reversed.begin());
    GRASPQ_THROW_UNLESS(mismatch.first == edges.end(), "mass properties: edge (", mismatch.first->first, ", ",
                        mismatch.first->second, ") has no opposite edge (the surface is open)");
  }
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) r += v;
  r /= static_cast<double>(mesh.vertices.size());
  double six_vol = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();  // Σ det · (e0+e1+e2), /24 later
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();    // Σ det · (Σ e eᵀ + s sᵀ), /120 later
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]] - r, b = mesh.vertices[t[1]] - r,
                          c = mesh.vertices[t[2]] - r;
    const double det = a.dot(b.cross(c));
    const Eigen::Vector3d s = a + b + c;
    six_vol += det;
    first += det * s;
    cov += det * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  const double volume = six_vol / 6.0;
  GRASPQ_THROW_UNLESS(std::isfinite(volume) && volume > 0, "mass properties: signed volume ", volume,
                      " m^3 is not positive (open, inward-oriented or flat mesh)");
  const Eigen::Vector3d d = first / 24.0 / volume;  // centre of mass relative to r
  Eigen::Matrix3d C = cov / 120.0 - volume * d * d.transpose();  // about the centre of mass
  const Eigen::Matrix3d J = C.trace() * Eigen::Matrix3d::Identity() - C;
  return MakeMassProperties(volume, r + d, J, spec);
}

double TorqueRadius(const TriangleMesh& mesh, const Eigen::Vector3d& p_OCm) {
  double best = 0;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) best = std::max(best, (mesh.vertices[t[k]] - p_OCm).squaredNorm());
  }
  return std::sqrt(best);
}

}  // namespace graspq::objects
