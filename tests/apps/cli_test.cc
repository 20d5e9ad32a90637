#include <gtest/gtest.h>
#include <unistd.h>

#include "cli_runner.h"

namespace graspq::testing {
namespace {

TEST(Cli, VersionPrintsLibraryAndBackendVersions) {
  const CliResult r = RunCli("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("graspq 0.1.0"), std::string::npos) << r.out;
  for (const char* dep : {"eigen", "qhull", "urdfdom", "cgal", "fcl", "ompl", "nlopt"}) {
    EXPECT_NE(r.out.find(dep), std::string::npos) << dep << " missing in:\n" << r.out;
  }
}

TEST(Cli, NoSubcommandIsUsageError) {
  const CliResult r = RunCli("");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
}

TEST(Cli, UnknownSubcommandIsUsageError) {
  const CliResult r = RunCli("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("frobnicate"), std::string::npos) << r.err;
}

TEST(Cli, HelpListsSubcommands) {
  const CliResult r = RunCli("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("score"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace graspq::testing
