#pragma once
// A scratch directory of the test process's own. CTest runs every test case as its own process, several at
// a time (-j), so a fixed file name under ::testing::TempDir() would be shared by concurrent tests.
#include <string>

#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>

namespace graspq::test_support {

/// ::testing::TempDir() + "graspq_<pid>/", created on first use; ends with '/'.
inline std::string ScratchDir() {
  const std::string dir = ::testing::TempDir() + "graspq_" + std::to_string(::getpid()) + "/";
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace graspq::test_support
