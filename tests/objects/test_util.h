#pragma once
// Helpers shared by the objects tests.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "graspq/common/error.h"

namespace graspq::objects::testing {

/// A fresh path in the test temp dir.
inline std::string TempPath(const std::string& name) {
  static int counter = 0;
  return ::testing::TempDir() + "graspq_objects_" + std::to_string(::getpid()) + "_" +
         std::to_string(counter++) + "_" + name;
}

/// Writes text (or bytes) to a temp file and returns its path.
inline std::string WriteTemp(const std::string& name, const std::string& content) {
  const std::string path = TempPath(name);
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

inline std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline std::string CgalMesh(const std::string& name) { return std::string(GRASPQ_CGAL_MESHES_DIR) + "/" + name; }
inline std::string AssimpModel(const std::string& name) {
  return std::string(GRASPQ_ASSIMP_MODELS_DIR) + "/" + name;
}
inline std::string DataObject(const std::string& name) { return std::string(GRASPQ_DATA_DIR) + "/objects/" + name; }

/// Expects `f()` to throw InputError whose message contains every one of `parts`.
template <typename F>
void ExpectInputError(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "expected InputError";
  } catch (const graspq::InputError& e) {
    const std::string what = e.what();
    for (const auto& p : parts) EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
  }
}

}  // namespace graspq::objects::testing
