// graspq::objects benchmarks: load + validate + BVH build vs triangle count, closest-point and FCL
// collision queries. Meshes are UV spheres written to temporary OBJ files once per size.
//   build/bench/bench_objects --benchmark_filter=Load
//   build/bench/bench_objects --benchmark_filter='Repair|WrapAlpha'   (repair pipeline, issue 12)
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <fcl/narrowphase/collision.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "graspq/objects/mesh_io.h"
#include "graspq/objects/object_model.h"
#include "graspq/objects/primitives.h"
#include "graspq/objects/validation.h"

namespace {
namespace o = graspq::objects;

/// Sphere segments giving ~1k, 10k, 100k triangles (n(n-2) triangles).
int Segments(int triangles) { return triangles <= 1000 ? 33 : (triangles <= 10000 ? 101 : 318); }

const std::string& MeshFile(int triangles) {
  static std::map<int, std::string> files;  // benchmark-process cache, written once per size
  auto it = files.find(triangles);
  if (it == files.end()) {
    const std::string path = "/tmp/graspq_bench_sphere_" + std::to_string(::getpid()) + "_" +
                             std::to_string(triangles) + ".obj";
    o::WriteMesh(path, o::SphereMesh(0.05, Segments(triangles)));
    it = files.emplace(triangles, path).first;
  }
  return it->second;
}

const o::ObjectModel& Model(int triangles) {
  static std::map<int, o::ObjectModel> models;
  auto it = models.find(triangles);
  if (it == models.end()) it = models.emplace(triangles, o::LoadObject(MeshFile(triangles))).first;
  return it->second;
}

void BM_LoadObject(benchmark::State& state) {  // read + validate + self-intersection + mass + BVH + FCL
  const std::string& path = MeshFile(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(o::LoadObject(path));
  state.counters["triangles"] = static_cast<double>(Model(static_cast<int>(state.range(0))).triangle_count());
}
BENCHMARK(BM_LoadObject)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_ReadOnly(benchmark::State& state) {
  const std::string& path = MeshFile(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(o::ReadPolygonSoup(path));
}
BENCHMARK(BM_ReadOnly)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_Validate(benchmark::State& state) {
  const o::PolygonSoup soup = o::ReadPolygonSoup(MeshFile(static_cast<int>(state.range(0))));
  o::RepairOptions opt;
  opt.check_self_intersections = state.range(1) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(o::CheckAndRepairMesh(soup, opt, "bench"));
}
BENCHMARK(BM_Validate)->ArgsProduct({{1000, 10000, 100000}, {0, 1}})->ArgNames({"tris", "selfint"})->Unit(benchmark::kMillisecond);

void BM_BuildSurfaceBvh(benchmark::State& state) {
  const o::TriangleMesh& mesh = Model(static_cast<int>(state.range(0))).mesh();
  for (auto _ : state) benchmark::DoNotOptimize(o::SurfaceBvh(mesh));
}
BENCHMARK(BM_BuildSurfaceBvh)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_BuildFcl(benchmark::State& state) {
  const o::TriangleMesh& mesh = Model(static_cast<int>(state.range(0))).mesh();
  for (auto _ : state) benchmark::DoNotOptimize(o::BuildCollisionMesh(mesh));
}
BENCHMARK(BM_BuildFcl)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

// ---- Repair pipeline (issue 12): time per mode and the proxy's size vs input triangles ----

/// Sphere segments for ~1k, 10k, 100k, 1M triangles.
int RepairSegments(int triangles) {
  return triangles <= 1000 ? 33 : triangles <= 10000 ? 101 : triangles <= 100000 ? 318 : 1001;
}

/// The input of each repair case: 0 a valid sphere (auto: checked, left as it is), 1 the sphere with
/// the faces around its pole removed (auto: hole filled), 2 the sphere again for --repair wrap.
const o::TriangleMesh& RepairInput(int triangles, int kind) {
  static std::map<std::pair<int, int>, o::TriangleMesh> meshes;
  auto it = meshes.find({triangles, kind});
  if (it == meshes.end()) {
    o::TriangleMesh m = o::SphereMesh(0.05, RepairSegments(triangles));
    if (kind == 1) {
      int pole = 0;
      for (int i = 0; i < static_cast<int>(m.vertices.size()); ++i) {
        if (m.vertices[i].z() > m.vertices[pole].z()) pole = i;
      }
      std::vector<Eigen::Vector3i> kept;
      for (const auto& t : m.triangles) {
        if (t[0] != pole && t[1] != pole && t[2] != pole) kept.push_back(t);
      }
      m.triangles = kept;
    }
    it = meshes.emplace(std::make_pair(triangles, kind), std::move(m)).first;
  }
  return it->second;
}

/// Arg 0: input triangles; arg 1: 0 auto on a valid mesh, 1 auto filling a hole, 2 wrap (alpha = d/20).
void BM_Repair(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(1));
  const o::TriangleMesh& mesh = RepairInput(static_cast<int>(state.range(0)), kind);
  o::RepairOptions opt;
  opt.mode = kind == 2 ? o::RepairMode::kWrap : o::RepairMode::kAuto;
  opt.max_hole_edges = 2000;
  std::size_t out = 0;
  double wrap_s = 0;
  for (auto _ : state) {
    const o::CheckedMesh c = o::CheckAndRepairMesh(mesh, opt, "bench");
    out = c.mesh.triangles.size();
    wrap_s = c.report.repair.wrap_seconds;
    benchmark::DoNotOptimize(out);
  }
  state.counters["in_tris"] = static_cast<double>(mesh.triangles.size());
  state.counters["out_tris"] = static_cast<double>(out);
  state.counters["wrap_s"] = wrap_s;
}
BENCHMARK(BM_Repair)
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {0, 1, 2}})
    ->ArgNames({"tris", "case"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

/// Wrap of the 10k-triangle sphere vs alpha = d / ratio (the proxy grows ~ratio²).
void BM_WrapAlpha(benchmark::State& state) {
  const o::TriangleMesh& mesh = RepairInput(10000, 2);
  o::RepairOptions opt;
  opt.mode = o::RepairMode::kWrap;
  const double d = 0.1 * std::sqrt(3.0);
  opt.wrap_alpha = d / static_cast<double>(state.range(0));
  std::size_t out = 0;
  for (auto _ : state) {
    const o::CheckedMesh c = o::CheckAndRepairMesh(mesh, opt, "bench");
    out = c.mesh.triangles.size();
    benchmark::DoNotOptimize(out);
  }
  state.counters["out_tris"] = static_cast<double>(out);
}
BENCHMARK(BM_WrapAlpha)->Arg(20)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond)->Iterations(1);

std::vector<Eigen::Vector3d> QueryPoints() {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.08, 0.08);
  std::vector<Eigen::Vector3d> p(1024);
  for (auto& q : p) q = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return p;
}

void BM_ClosestPoint(benchmark::State& state) {
  const o::ObjectModel& m = Model(static_cast<int>(state.range(0)));
  const auto points = QueryPoints();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(m.ClosestPoint(points[i++ & 1023]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClosestPoint)->Arg(1000)->Arg(10000)->Arg(100000);

void BM_ClosestPointNearSurface(benchmark::State& state) {  // the planner's case: within 1 mm of the surface
  const o::ObjectModel& m = Model(static_cast<int>(state.range(0)));
  const o::SurfaceSamples s = m.SampleSurface(1024, 3);
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < s.p_OS.size(); ++i) points.push_back(s.p_OS[i] + ((i % 2) ? 1e-3 : -1e-3) * s.n_O[i]);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(m.ClosestPoint(points[i++ & 1023]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClosestPointNearSurface)->Arg(1000)->Arg(10000)->Arg(100000);

void BM_ClosestPointBruteForce(benchmark::State& state) {  // the ratio to BM_ClosestPoint is the BVH gain
  const o::ObjectModel& m = Model(static_cast<int>(state.range(0)));
  const auto points = QueryPoints();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(m.surface_bvh().ClosestPointBruteForce(points[i++ & 1023]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClosestPointBruteForce)->Arg(1000)->Arg(10000);

void BM_FclCollide(benchmark::State& state) {  // two spheres of the same mesh, touching / apart
  const o::ObjectModel& m = Model(static_cast<int>(state.range(0)));
  auto g = std::const_pointer_cast<o::CollisionMesh>(m.collision_geometry());
  fcl::CollisionObjectd a(g, Eigen::Isometry3d::Identity());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().x() = state.range(1) ? 0.099 : 0.12;  // radius 0.05: overlap vs 2 cm gap
  fcl::CollisionObjectd b(g, X);
  fcl::CollisionRequestd req;
  for (auto _ : state) {
    fcl::CollisionResultd res;
    benchmark::DoNotOptimize(fcl::collide(&a, &b, req, res));
  }
}
BENCHMARK(BM_FclCollide)->ArgsProduct({{1000, 10000, 100000}, {0, 1}})->ArgNames({"tris", "touching"});

}  // namespace
