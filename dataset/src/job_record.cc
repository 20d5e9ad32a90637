// Consistency checks of a job record (graspq/dataset/job_record.h).
#include "graspq/dataset/job_record.h"

#include <functional>
#include <numeric>

#include "graspq/common/error.h"

namespace graspq::dataset {

const char* JobStatusName(JobStatus status) { return status == JobStatus::kDone ? "done" : "failed"; }

void DoubleArray::Check(const std::string& name) const {
  const std::size_t n = std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<std::size_t>());
  GRASPQ_DEMAND(!shape.empty() && n == values.size(), name, ": ", values.size(), " values for its shape");
}

void JobRecord::Check() const {
  const std::size_t n = grasps();
  auto rows = [n](const DoubleArray& a, const std::string& name, std::vector<std::size_t> tail) {
    a.Check(name);
    tail.insert(tail.begin(), n);
    GRASPQ_DEMAND(a.shape == tail, name, ": shape disagrees with ", n, " grasps");
  };
  rows(transforms, "transforms", {4, 4});
  rows(pregrasp_transforms, "pregrasp_transforms", {4, 4});
  rows(joint_values, "joint_values", {joint_names.size()});
  rows(activation, "activation", {activation_labels.size()});
  GRASPQ_DEMAND(score.size() == n && force_closure.size() == n, "score/force_closure sizes");
  for (const QualityColumn& q : qualities) {
    GRASPQ_DEMAND(q.value.size() == n && q.status.size() == n, q.name, ": sizes");
    GRASPQ_DEMAND(q.lower.size() == q.upper.size() && q.lower.size() == (q.bounds ? n : 0), q.name, ": bounds");
  }
  GRASPQ_DEMAND(contact_offsets.size() == n + 1 && contact_offsets.front() == 0, "contact_offsets");
  for (std::size_t i = 0; i < n; ++i) GRASPQ_DEMAND(contact_offsets[i] <= contact_offsets[i + 1], "contact_offsets");
  const auto m = static_cast<std::size_t>(contact_offsets.back());
  GRASPQ_DEMAND(contact_links.size() == m && contact_max_force.size() == m, "contact sizes");
  contact_points.Check("contact_points");
  contact_normals.Check("contact_normals");
  GRASPQ_DEMAND(contact_points.shape == (std::vector<std::size_t>{m, 3}) &&
                contact_normals.shape == (std::vector<std::size_t>{m, 3}), "contact point/normal shapes");
  object_pose.Check("object_pose");
  GRASPQ_DEMAND(object_pose.shape == (std::vector<std::size_t>{4, 4}), "object_pose shape");
}

}  // namespace graspq::dataset
