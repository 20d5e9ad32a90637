// Fuzz-style robustness: every reader gets truncated and corrupted versions of valid files (seeded),
// and must either read them or throw InputError: no crash, no other exception, no huge allocation
// (run under ASan+UBSan in CI).
#include <gtest/gtest.h>

#include <random>

#include "graspq/objects/mesh_io.h"
#include "graspq/objects/object_model.h"
#include "graspq/objects/primitives.h"
#include "test_util.h"

namespace graspq::objects {
namespace {

struct Outcome {
  int ok = 0, refused = 0;
};

/// Loads `bytes` as a file with `mode`: either a usable solid or an InputError naming the file.
void Feed(const std::string& name, const std::string& bytes, Outcome* out,
          RepairMode mode = RepairMode::kTopology) {
  const std::string path = testing::WriteTemp(name, bytes);
  try {
    LoadOptions opt;
    opt.repair.mode = mode;
    const ObjectModel o = LoadObject(path, opt);
    // Whatever loads must be a usable solid.
    EXPECT_GT(o.mass_properties().volume, 0.0) << path;
    ++out->ok;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << "error does not name the file: " << what;
    ++out->refused;
  }
  std::remove(path.c_str());
}

std::string Mutate(std::string s, std::mt19937& rng, int kind) {
  std::uniform_int_distribution<std::size_t> pos(0, s.size() - 1);
  static const std::vector<std::string> tokens = {"nan", "-1", "4294967295", "99999999999", "1e400",
                                                  "\n", " ", "#", "3", "0", "-", "inf", "\xff\xff\xff\x7f"};
  std::uniform_int_distribution<std::size_t> tok(0, tokens.size() - 1);
  switch (kind) {
    case 0:  // truncate
      s.resize(pos(rng));
      break;
    case 1:  // flip random bytes
      for (int i = 0; i < 4; ++i) s[pos(rng)] = static_cast<char>(rng() & 0xff);
      break;
    case 2:  // insert hostile tokens
      for (int i = 0; i < 2; ++i) s.insert(pos(rng), tokens[tok(rng)]);
      break;
    case 3: {  // overwrite a run with a hostile token (counts, indices, lengths)
      const std::size_t p = pos(rng);
      const std::string& t = tokens[tok(rng)];
      s.replace(p, std::min(t.size(), s.size() - p), t);
      break;
    }
    default:  // delete a chunk
      s.erase(pos(rng), 1 + rng() % 16);
      break;
  }
  return s;
}

TEST(Fuzz, TruncatedAndCorruptedFilesNeverCrashAnyReader) {
  const TriangleMesh mesh = TorusMesh(0.04, 0.015, 8);  // 64 triangles: small files, real topology
  std::mt19937 rng(20240611);
  for (const char* ext_name : {"obj", "off", "ply", "stl"}) {
    const std::string ext = ext_name;
    const std::string path = testing::TempPath("seed." + ext);
    WriteMesh(path, mesh);
    std::vector<std::string> seeds = {testing::ReadAll(path)};
    if (ext == "stl") {  // ASCII STL as well (our writer makes binary)
      std::string ascii = "solid t\n";
      for (const auto& t : mesh.triangles) {
        ascii += "facet normal 0 0 0\nouter loop\n";
        for (int k = 0; k < 3; ++k) {
          const auto& v = mesh.vertices[t[k]];
          ascii += "vertex " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
        }
        ascii += "endloop\nendfacet\n";
      }
      seeds.push_back(ascii + "endsolid t\n");
    }
    if (ext == "ply") {  // binary PLY as well
      std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(mesh.vertices.size()) +
                        "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                        std::to_string(mesh.triangles.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
      for (const auto& v : mesh.vertices) {
        for (int k = 0; k < 3; ++k) {
          const float f = static_cast<float>(v[k]);
          bin.append(reinterpret_cast<const char*>(&f), 4);
        }
      }
      for (const auto& t : mesh.triangles) {
        bin.push_back(3);
        for (int k = 0; k < 3; ++k) bin.append(reinterpret_cast<const char*>(&t[k]), 4);
      }
      seeds.push_back(bin);
    }
    for (std::size_t s = 0; s < seeds.size(); ++s) {
      Outcome outcome;
      Feed("seed." + ext, seeds[s], &outcome);
      ASSERT_EQ(outcome.ok, 1) << ext << " seed " << s << " must load unmodified";
      // kTopology: the readers' and the checks' error paths; every 10th corruption also through the
      // whole kAuto pipeline (welding, hole filling, alpha wrap, Hausdorff distances).
      // kAuto starts with kTopology's steps, so it loads every file kTopology loads (and more).
      Outcome auto_outcome, same_inputs;
      for (int i = 0; i < 150; ++i) {
        const std::string bytes = Mutate(seeds[s], rng, i % 5);
        Feed("fuzz." + ext, bytes, &outcome);
        if (i % 10 == 0) {
          Feed("fuzz_same." + ext, bytes, &same_inputs);
          Feed("fuzz_auto." + ext, bytes, &auto_outcome, RepairMode::kAuto);
        }
      }
      EXPECT_GE(auto_outcome.ok, same_inputs.ok) << ext << " seed " << s;
      RecordProperty(ext + std::to_string(s) + "_auto_loaded", auto_outcome.ok);
      // The corruptions must actually exercise the error paths.
      EXPECT_GT(outcome.refused, 30) << ext << " seed " << s;
      RecordProperty(ext + std::to_string(s) + "_loaded", outcome.ok);
      RecordProperty(ext + std::to_string(s) + "_refused", outcome.refused);
    }
  }
}

TEST(Fuzz, CorruptedMeshesThroughEveryRepairMode) {
  // Seeded structural corruptions of a small torus (64 triangles): faces deleted, duplicated, flipped,
  // re-indexed; vertices moved, collapsed, sent far away. Every mode must give a usable solid or an
  // InputError; kAuto and kWrap give a closed, manifold, outward one whenever they succeed.
  const TriangleMesh base = TorusMesh(0.04, 0.015, 8);
  std::mt19937 rng(12);
  int wrapped = 0, refused = 0;
  for (int iter = 0; iter < 24; ++iter) {
    TriangleMesh m = base;
    const int nv = static_cast<int>(m.vertices.size());
    for (int k = 0; k < 1 + iter % 4; ++k) {
      const int f = static_cast<int>(rng() % m.triangles.size());
      switch ((iter + k) % 7) {
        case 0: m.triangles.erase(m.triangles.begin() + f); break;
        case 1: m.triangles.push_back(m.triangles[f]); break;
        case 2: std::swap(m.triangles[f][0], m.triangles[f][1]); break;
        case 3: m.triangles[f][rng() % 3] = static_cast<int>(rng() % nv); break;
        case 4: m.vertices[rng() % nv] += Eigen::Vector3d(0.01, -0.02, 0.005); break;
        case 5: m.vertices[rng() % nv] = m.vertices[rng() % nv]; break;
        default: m.vertices[rng() % nv] *= 1e3; break;
      }
    }
    for (RepairMode mode : {RepairMode::kNone, RepairMode::kTopology, RepairMode::kAuto, RepairMode::kWrap}) {
      RepairOptions opt;
      opt.mode = mode;
      try {
        const ObjectModel o = ObjectModel::FromMesh(m, "fuzz", {}, opt);
        EXPECT_GT(o.mass_properties().volume, 0.0);
        if (o.report().repair.wrapped) {
          ++wrapped;
          EXPECT_TRUE(o.report().closed && o.report().manifold && o.report().outward);
        }
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("fuzz"), std::string::npos) << e.what();
        if (mode == RepairMode::kAuto || mode == RepairMode::kWrap) ++refused;
      }
    }
  }
  EXPECT_GT(wrapped, 24);  // every kWrap, and the kAuto runs that needed it
  RecordProperty("auto_or_wrap_refused", refused);
}

TEST(Fuzz, EmptyAndGarbageFiles) {
  for (const char* ext_name : {"obj", "off", "ply", "stl"}) {
    const std::string ext = ext_name;
    for (const std::string& content : {std::string(), std::string("\n\n"), std::string(200, '\0'),
                                      std::string("solid"), std::string("ply\nend_header\n"),
                                      std::string("OFF\n1 1 0\n"), std::string("f 1 2 3\n")}) {
      const std::string path = testing::WriteTemp("garbage." + ext, content);
      EXPECT_THROW(LoadObject(path), InputError) << ext << " '" << content << "'";
      std::remove(path.c_str());
    }
  }
}

}  // namespace
}  // namespace graspq::objects
