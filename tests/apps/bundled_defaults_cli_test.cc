// Every bundled hand plans every bundled object with `graspq plan --hand H --object O` and nothing else
// changed but the sample budget: the defaults (pre-shape, synergy count, objective, table, refinement,
// approach check) must suit every hand. Hands and objects are discovered from data/, so a new bundled
// hand or object is covered without editing this file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace graspq {
namespace {

namespace fs = std::filesystem;
using graspq::testing::RunCli;
using json = nlohmann::json;

/// Every bundled hand URDF: data/hands/<h>/<h>.urdf, or <h>/urdf/*.urdf for ROS-like packages.
std::vector<std::string> BundledHands() {
  std::vector<std::string> hands;
  for (const auto& d : fs::directory_iterator(fs::path(GRASPQ_DATA_DIR) / "hands")) {
    if (!d.is_directory()) continue;
    const fs::path flat = d.path() / (d.path().filename().string() + ".urdf");
    if (fs::is_regular_file(flat)) hands.push_back(flat.string());
    if (fs::is_directory(d.path() / "urdf")) {
      for (const auto& f : fs::directory_iterator(d.path() / "urdf")) {
        if (f.path().extension() == ".urdf") hands.push_back(f.path().string());
      }
    }
  }
  std::sort(hands.begin(), hands.end());
  return hands;
}

/// Every bundled object mesh of data/objects (with the scale its README states: `_in_mm` files are mm).
std::vector<std::string> BundledObjects() {
  std::vector<std::string> objects;
  for (const auto& f : fs::directory_iterator(fs::path(GRASPQ_DATA_DIR) / "objects")) {
    const std::string ext = f.path().extension().string();
    if (ext == ".obj" || ext == ".stl" || ext == ".off" || ext == ".ply") objects.push_back(f.path().string());
  }
  std::sort(objects.begin(), objects.end());
  return objects;
}

std::string ObjectArgs(const std::string& path) {
  const bool mm = fs::path(path).stem().string().find("_in_mm") != std::string::npos;
  return "--object '" + path + "'" + (mm ? " --object-scale 0.001" : "");
}

std::string Stem(const std::string& path) { return fs::path(path).stem().string(); }

TEST(BundledDefaults, DataHasHandsAndObjects) {
  EXPECT_GE(BundledHands().size(), 6u);
  EXPECT_GE(BundledObjects().size(), 9u);
}

/// The complete hand x object matrix; with GRASPQ_REDUCED_MATRIX (sanitizer builds, ~10x slower) a cover in
/// which every hand and every object still appears: pairs (hand[i mod nh], object[i mod no]).
std::vector<std::tuple<std::string, std::string>> Matrix() {
  const auto hands = BundledHands();
  const auto objects = BundledObjects();
  std::vector<std::tuple<std::string, std::string>> pairs;
#ifdef GRASPQ_REDUCED_MATRIX
  for (std::size_t i = 0; i < std::max(hands.size(), objects.size()); ++i) {
    pairs.emplace_back(hands[i % hands.size()], objects[i % objects.size()]);
  }
#else
  for (const auto& h : hands) {
    for (const auto& o : objects) pairs.emplace_back(h, o);
  }
#endif
  return pairs;
}

// The matrix with a small sample budget (the only option changed from the defaults).
class EveryHandEveryObject : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(EveryHandEveryObject, PlansWithTheDefaults) {
  const auto& [hand, object] = GetParam();
  const auto r = RunCli("plan --hand '" + hand + "' " + ObjectArgs(object) + " --samples 48");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  const std::string status = doc["status"];
  EXPECT_TRUE(status == "success" || status == "partial" || status == "no_grasp_found") << status;
  EXPECT_EQ(doc["summary"]["samples"], 48);
  for (const json& g : doc["grasps"]) EXPECT_TRUE(g["force_closure"].get<bool>());
}

INSTANTIATE_TEST_SUITE_P(Bundled, EveryHandEveryObject,
                         ::testing::ValuesIn(Matrix()),
                         [](const auto& info) {
                           std::string name = Stem(std::get<0>(info.param)) + "_" + Stem(std::get<1>(info.param));
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

#ifndef GRASPQ_REDUCED_MATRIX
// Nothing but --hand and --object, full default budget, on the object of the original bug report (the
// SoftHand-like hand with a one-column synergy basis failed here): every hand finds force-closure grasps.
// Not in sanitizer builds: the default budget includes a 30 s time limit that a 10x slower build may hit.
class EveryHandFullDefaults : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryHandFullDefaults, FindsForceClosureOnTheCylinder) {
  const auto r = RunCli("plan --hand '" + GetParam() + "' --object '" + GRASPQ_DATA_DIR +
                        "/objects/cylinder_r30mm_h100mm.obj'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  // success (the 5 default grasps) or partial (fewer, e.g. barrett_like finds 3 of 5): at least one.
  const std::string status = doc["status"];
  EXPECT_TRUE(status == "success" || status == "partial") << r.out.substr(0, 2000);
  ASSERT_FALSE(doc["grasps"].empty());
  EXPECT_TRUE(doc["grasps"][0]["force_closure"].get<bool>());
}

INSTANTIATE_TEST_SUITE_P(Bundled, EveryHandFullDefaults, ::testing::ValuesIn(BundledHands()),
                         [](const auto& info) { return Stem(info.param); });
#endif

}  // namespace
}  // namespace graspq
