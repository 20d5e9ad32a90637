#include "graspq/quality/convex_hull.h"

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "graspq/common/error.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace graspq::quality {
namespace {

// Qhull options: plain hull, no joggle (QJ), qhull's default merging of nearly coplanar facets
// ('Qx' exact pre-merges is qhull's default in 5-D and above). 'Q12' lets qhull keep a wide facet
// (vertices far from its fitted plane after merging, as thin near-degenerate wrench sets produce)
// instead of failing with "wide merge error": graspq's bounds never use the fitted plane's offset,
// only the facet's vertices (CertifiedNearestFacet), so a wide facet costs accuracy, not validity.
constexpr char kQhullCommand[] = "qhull Q12";

// Qhull writes its diagnostics to a FILE*: give it an in-memory stream so that the library never
// prints and the message can be put into the exception.
class MessageStream {
 public:
  MessageStream() { file_ = open_memstream(&buffer_, &size_); }
  ~MessageStream() {
    if (file_ != nullptr) std::fclose(file_);
    std::free(buffer_);
  }
  MessageStream(const MessageStream&) = delete;
  MessageStream& operator=(const MessageStream&) = delete;
  FILE* file() const { return file_; }
  std::string Text() {
    if (file_ == nullptr) return "(qhull message unavailable)";
    std::fflush(file_);
    return buffer_ != nullptr ? std::string(buffer_, size_) : std::string();
  }

 private:
  FILE* file_ = nullptr;
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
};

std::string DescribePoints(const double* coords, int dim, int count) {
  std::ostringstream out;
  out.precision(17);
  const int shown = std::min(count, 2000);
  out << count << " points in " << dim << "-D" << (shown < count ? " (first 2000 shown)" : "")
      << ":";
  for (int i = 0; i < shown; ++i) {
    out << "\n ";
    for (int k = 0; k < dim; ++k) out << ' ' << coords[i * dim + k];
  }
  return out.str();
}

void CheckPoints(const Eigen::MatrixXd& points) {
  GRASPQ_THROW_UNLESS(points.rows() >= 2, "convex hull: dimension must be >= 2, got ",
                      points.rows());
  GRASPQ_THROW_UNLESS(points.cols() >= points.rows() + 1,
                      "convex hull: need at least d + 1 = ", points.rows() + 1, " points, got ",
                      points.cols());
  GRASPQ_THROW_UNLESS(points.allFinite(), "convex hull: a point coordinate is not finite");
  GRASPQ_THROW_UNLESS(points.cols() < std::numeric_limits<int>::max() / points.rows(),
                      "convex hull: too many points (", points.cols(), ")");
}

// Runs a qhull call under qhull's error handler. Qhull reports errors by longjmp to qh->errexit;
// the frames it jumps over are qhull's C frames and this function, whose locals are all trivially
// destructible, so no C++ destructor is skipped.
int GuardedNewQhull(qhT* qh, int dim, int count, double* coords, FILE* err) {
  char command[sizeof(kQhullCommand)];
  for (std::size_t i = 0; i < sizeof(kQhullCommand); ++i) command[i] = kQhullCommand[i];
  return qh_new_qhull(qh, dim, count, coords, False, command, nullptr, err);
}

int GuardedAddPoint(qhT* qh, double* point, int* added) {
  *added = 0;
  const int exitcode = setjmp(qh->errexit);
  if (exitcode == 0) {
    qh->NOerrexit = False;
    boolT isoutside = False;
    realT bestdist = 0.0;
    facetT* facet = qh_findbestfacet(qh, point, !qh_ALL, &bestdist, &isoutside);
    if (isoutside && facet != nullptr) {
      if (qh_addpoint(qh, point, facet, False)) *added = 1;
    }
  }
  qh->NOerrexit = True;
  return exitcode;
}

}  // namespace

namespace {

// VertexOffsetBound over `count` vertices whose coordinates vertex(i) returns (a pointer to d
// values), so that qhull's vertex sets are read in place.
template <typename VertexAt>
double VertexOffsetBoundOf(const double* normal, int count, int dim, const VertexAt& vertex) {
  // Rounding model (IEEE double, round to nearest, unit roundoff u = eps/2): a computed sum of d
  // products is within γ_d·Σ|n_k v_k| of the exact one, γ_d = d·u/(1 − d·u) < (d + 1)·u; the
  // computed Σ|n_k v_k| and ‖n‖ are within (d + 1)·u relative of theirs. The slack below uses
  // twice these factors, so the bound also absorbs the rounding of its own evaluation.
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const double factor = 2.0 * (dim + 2) * kEps;
  double norm2 = 0.0;
  for (int k = 0; k < dim; ++k) norm2 += normal[k] * normal[k];
  const double norm = std::sqrt(norm2);
  if (!(norm > 0.0) || count <= 0) return -std::numeric_limits<double>::infinity();
  double lowest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count; ++i) {
    const double* v = vertex(i);
    double dot = 0.0;
    double magnitude = 0.0;
    for (int k = 0; k < dim; ++k) {
      const double p = normal[k] * v[k];
      dot += p;
      magnitude += std::abs(p);
    }
    lowest = std::min(lowest, dot - factor * magnitude);
  }
  // Divide by an over-estimate of ‖n‖ when the bound is positive, an under-estimate otherwise.
  const double bound =
      lowest > 0.0 ? lowest / (norm * (1.0 + factor)) : lowest / (norm * (1.0 - factor));
  return bound > 0.0 ? bound * (1.0 - 2.0 * kEps) : bound * (1.0 + 2.0 * kEps);
}

}  // namespace

double VertexOffsetBound(const double* normal, const double* vertices, int count, int dim) {
  return VertexOffsetBoundOf(normal, count, dim, [&](int i) {
    return vertices + static_cast<std::size_t>(i) * dim;
  });
}

struct IncrementalHull::Impl {
  int dim = 0;
  qhT qh_storage;
  qhT* qh = &qh_storage;
  bool built = false;
  MessageStream messages;
  std::vector<double> initial;                   // initial points, row-major per point
  std::vector<std::unique_ptr<double[]>> added;  // points added later (qhull keeps pointers)
  unsigned int next_unseen_id = 0;  // facets with id >= this are "new" (VisitNewFacets)

  explicit Impl(const Eigen::MatrixXd& points) {
    CheckPoints(points);
    dim = static_cast<int>(points.rows());
    const int count = static_cast<int>(points.cols());
    initial.resize(static_cast<std::size_t>(dim) * count);
    for (int i = 0; i < count; ++i) {
      for (int k = 0; k < dim; ++k) initial[static_cast<std::size_t>(i) * dim + k] = points(k, i);
    }
    qh_zero(qh, messages.file());
    const int exitcode = GuardedNewQhull(qh, dim, count, initial.data(), messages.file());
    built = true;
    if (exitcode != 0) {
      // The destructor does not run when the constructor throws: free qhull's memory here.
      Free();
      const std::string text = messages.Text();
      throw InternalError("qhull failed (exit code " + std::to_string(exitcode) + "): " + text +
                          "\n" + DescribePoints(initial.data(), dim, count));
    }
  }

  ~Impl() { Free(); }

  void Free() {
    if (!built) return;
    built = false;
    qh_freeqhull(qh, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(qh, &curlong, &totlong);
  }

  Hyperplane Nearest() const {
    Hyperplane best;
    best.normal = Eigen::VectorXd::Zero(dim);
    best.offset = std::numeric_limits<double>::infinity();
    facetT* facet;
    FORALLfacet_(qh->facet_list) {
      if (facet->visible || facet->normal == nullptr) continue;
      const double offset = -facet->offset;  // qhull: normal·x + offset = 0, inside < 0
      if (offset < best.offset) {
        best.offset = offset;
        for (int k = 0; k < dim; ++k) best.normal[k] = facet->normal[k];
      }
    }
    return best;
  }

  Hyperplane CertifiedNearest() const {
    Hyperplane best;
    best.normal = Eigen::VectorXd::Zero(dim);
    best.offset = std::numeric_limits<double>::infinity();
    facetT* facet;
    FORALLfacet_(qh->facet_list) {
      if (facet->visible || facet->normal == nullptr) continue;
      auto** vertices = reinterpret_cast<vertexT**>(&facet->vertices->e[0].p);
      const int count = qh_setsize(qh, facet->vertices);
      const double bound = VertexOffsetBoundOf(facet->normal, count, dim,
                                               [&](int i) -> const double* { return vertices[i]->point; });
      if (bound < best.offset) {
        best.offset = bound;
        for (int k = 0; k < dim; ++k) best.normal[k] = facet->normal[k];
      }
    }
    return best;
  }

  HullSummary Summarize(bool certified) const {
    HullSummary s;
    s.dimension = dim;
    s.num_points = qh->num_points + qh_setsize(qh, qh->other_points);
    s.num_vertices = qh->num_vertices;
    s.num_facets = qh->num_facets;
    s.nearest_facet = Nearest();
    s.origin_strictly_inside = s.nearest_facet.offset > 0.0;
    if (certified) s.certified_inradius = CertifiedNearest().offset;
    return s;
  }
};

IncrementalHull::IncrementalHull(const Eigen::MatrixXd& initial_points)
    : impl_(std::make_unique<Impl>(initial_points)) {}
IncrementalHull::~IncrementalHull() = default;
IncrementalHull::IncrementalHull(IncrementalHull&&) noexcept = default;
IncrementalHull& IncrementalHull::operator=(IncrementalHull&&) noexcept = default;

int IncrementalHull::dimension() const { return impl_->dim; }

bool IncrementalHull::AddPoint(const Eigen::VectorXd& point) {
  GRASPQ_THROW_UNLESS(point.size() == impl_->dim, "convex hull: point of size ", point.size(),
                      " added to a ", impl_->dim, "-D hull");
  GRASPQ_THROW_UNLESS(point.allFinite(), "convex hull: a point coordinate is not finite");
  auto coords = std::make_unique<double[]>(static_cast<std::size_t>(impl_->dim));
  for (int k = 0; k < impl_->dim; ++k) coords[k] = point[k];
  double* raw = coords.get();
  impl_->added.push_back(std::move(coords));
  int added = 0;
  const int exitcode = GuardedAddPoint(impl_->qh, raw, &added);
  if (exitcode != 0) {
    std::ostringstream pts;
    pts.precision(17);
    pts << DescribePoints(impl_->initial.data(), impl_->dim,
                          static_cast<int>(impl_->initial.size() / impl_->dim))
        << "\nthen added, in order:";
    for (const auto& p : impl_->added) {
      pts << "\n ";
      for (int k = 0; k < impl_->dim; ++k) pts << ' ' << p[k];
    }
    throw InternalError("qhull failed while adding a point (exit code " + std::to_string(exitcode) +
                        "): " + impl_->messages.Text() + "\n" + pts.str());
  }
  return added != 0;
}

std::vector<int> IncrementalHull::VertexIndices() const {
  std::vector<int> ids;
  qhT* qh = impl_->qh;
  const int initial = static_cast<int>(impl_->initial.size() / impl_->dim);
  vertexT* vertex;
  FORALLvertex_(qh->vertex_list) {
    int id = qh_pointid(qh, vertex->point);
    if (id < 0 || id >= initial) {  // an added point: find it
      id = -1;
      for (std::size_t k = 0; k < impl_->added.size(); ++k) {
        if (impl_->added[k].get() == vertex->point) id = initial + static_cast<int>(k);
      }
    }
    if (id >= 0) ids.push_back(id);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<int> HullVertexIndices(const Eigen::MatrixXd& points) {
  IncrementalHull hull(points);
  return hull.VertexIndices();
}

Hyperplane IncrementalHull::NearestFacet() const { return impl_->Nearest(); }

Hyperplane IncrementalHull::CertifiedNearestFacet() const { return impl_->CertifiedNearest(); }

void IncrementalHull::VisitFacets(
    const std::function<void(const double* normal, double offset)>& visit) const {
  facetT* facet;
  FORALLfacet_(impl_->qh->facet_list) {
    if (facet->visible || facet->normal == nullptr) continue;
    visit(facet->normal, -facet->offset);  // qhull: normal·x + offset = 0, inside < 0
  }
}

void IncrementalHull::VisitNewFacets(
    const std::function<void(const double* normal, double offset)>& visit) {
  // qhull appends new facets at the end of its facet list (before the facet_tail sentinel), with
  // increasing ids: walk back from the tail over the ids not seen yet.
  qhT* qh = impl_->qh;
  for (facetT* facet = qh->facet_tail->previous; facet != nullptr; facet = facet->previous) {
    if (facet->id < impl_->next_unseen_id) break;
    if (facet->visible || facet->normal == nullptr) continue;
    visit(facet->normal, -facet->offset);
  }
  impl_->next_unseen_id = qh->facet_id;
}

std::vector<Hyperplane> IncrementalHull::Facets() const {
  std::vector<Hyperplane> out;
  const int dim = impl_->dim;
  VisitFacets([&](const double* normal, double offset) {
    out.push_back(Hyperplane{Eigen::Map<const Eigen::VectorXd>(normal, dim), offset});
  });
  return out;
}

std::vector<Hyperplane> IncrementalHull::TakeNewFacets() {
  std::vector<Hyperplane> out;
  const int dim = impl_->dim;
  VisitNewFacets([&](const double* normal, double offset) {
    out.push_back(Hyperplane{Eigen::Map<const Eigen::VectorXd>(normal, dim), offset});
  });
  return out;
}

HullSummary IncrementalHull::Summary() const { return impl_->Summarize(true); }

int IncrementalHull::num_vertices() const { return impl_->qh->num_vertices; }

int IncrementalHull::num_facets() const { return impl_->qh->num_facets; }

HullSummary ComputeHull(const Eigen::MatrixXd& points) {
  IncrementalHull hull(points);
  return hull.Summary();
}

}  // namespace graspq::quality
