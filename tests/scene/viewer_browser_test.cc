// The viewer page in a real browser: headless Chromium with WebGL through SwiftShader. The page must load
// with no error, report in its DOM what it drew (matching the result), show the object and the hand in a
// screenshot (pixel checks), and show names from input files as text, never run them.
// Registered only in non-sanitizer builds with the viewer and chromium (tests/scene/CMakeLists.txt).
#include <png.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../apps/cli_runner.h"
#include "glb_check.h"
#include "graspq/scene/grasp_scene.h"
#include "scratch_dir.h"

namespace graspq {
namespace {

using nlohmann::json;

std::string Data(const std::string& f) { return std::string(GRASPQ_DATA_DIR) + "/" + f; }
std::string Quote(const std::string& s) { return "'" + s + "'"; }
std::string Temp(const std::string& name) { return test_support::ScratchDir() + "browser_" + name; }
std::string Slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

struct Browser {
  std::string dom, log;
  int exit_code = -1;
};

/// Runs headless Chromium on file://page: --dump-dom, or --screenshot=png when png is given.
Browser RunChromium(const std::string& page, const std::string& png = "") {
  const std::string out = Temp("chromium.out"), err = Temp("chromium.err");
  const std::string profile = Temp("profile");
  std::string cmd = std::string("'") + GRASPQ_CHROMIUM +
                    "' --headless=new --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader "
                    "--disable-gpu-sandbox --no-first-run --no-default-browser-check --disable-extensions "
                    "--user-data-dir=" + Quote(profile) +
                    " --enable-logging=stderr --v=0 --virtual-time-budget=8000 --window-size=800,600 ";
  cmd += png.empty() ? "--dump-dom " : "--screenshot=" + Quote(png) + " ";
  cmd += Quote("file://" + page) + " >" + Quote(out) + " 2>" + Quote(err);
  Browser b;
  const int status = std::system(cmd.c_str());
  b.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  b.dom = Slurp(out);
  b.log = Slurp(err);
  return b;
}

/// The data-* attributes of #graspq-stats.
std::map<std::string, std::string> Stats(const std::string& dom) {
  std::map<std::string, std::string> out;
  const std::smatch none;
  const auto at = dom.find("id=\"graspq-stats\"");
  if (at == std::string::npos) return out;
  const std::string tag = dom.substr(dom.rfind('<', at), dom.find('>', at) - dom.rfind('<', at));
  const std::regex attr("data-([a-z_]+)=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(tag.begin(), tag.end(), attr); it != std::sregex_iterator(); ++it) {
    out[(*it)[1]] = (*it)[2];
  }
  return out;
}

/// Console errors and uncaught exceptions in Chromium's log.
std::string PageErrors(const std::string& log) {
  std::string errors;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    if (line.find("CONSOLE") != std::string::npos &&
        (line.find("Error") != std::string::npos || line.find("Uncaught") != std::string::npos ||
         line.find("error") != std::string::npos)) {
      errors += line + "\n";
    }
  }
  return errors;
}

/// glTF mesh nodes (one primitive each) below scene s: what three.js turns into Mesh/LineSegments.
int MeshNodes(const json& doc, std::size_t s) {
  int count = 0;
  std::vector<std::size_t> stack;
  for (const auto& r : doc["scenes"][s]["nodes"]) stack.push_back(r);
  while (!stack.empty()) {
    const auto& n = doc["nodes"][stack.back()];
    stack.pop_back();
    if (n.contains("mesh")) ++count;
    for (const auto& c : n.value("children", json::array())) stack.push_back(c);
  }
  return count;
}

const std::string& PlanFile() {
  static const std::string path = [] {
    const std::string p = Temp("plan.json");
    const auto r = testing::RunCli("plan --hand " + Quote(Data("hands/parallel_jaw/parallel_jaw.urdf")) +
                                   " --object box:0.06x0.04x0.08 --samples 200 --grasps 2 --seed 1 --threads 1 "
                                   "--no-refine --quiet --out " + Quote(p));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return p;
  }();
  return path;
}

TEST(ViewerBrowser, PlanPageLoadsWithoutErrorsAndReportsWhatItDrew) {
  const json plan = json::parse(Slurp(PlanFile()));
  ASSERT_GE(plan["grasps"].size(), 1u);
  const std::string page = Temp("plan.html"), glb = Temp("plan.glb");
  ASSERT_EQ(testing::RunCli("view " + Quote(PlanFile()) + " --out " + Quote(page) + " --grasp all").exit_code, 0);
  ASSERT_EQ(testing::RunCli("view " + Quote(PlanFile()) + " --out " + Quote(glb) + " --grasp all").exit_code, 0);
  const json doc = test_support::CheckGlb(Slurp(glb));
  const Browser b = RunChromium(page);
  ASSERT_EQ(b.exit_code, 0) << b.log;
  EXPECT_EQ(PageErrors(b.log), "");
  const auto stats = Stats(b.dom);
  ASSERT_EQ(stats.count("ready"), 1u) << b.dom.substr(0, 2000);
  EXPECT_EQ(stats.at("ready"), "1") << b.log;
  EXPECT_EQ(stats.at("errors"), "0");
  const std::size_t nc = plan["grasps"][0]["hand_contacts"].size();
  EXPECT_EQ(stats.at("contacts"), std::to_string(nc));
  EXPECT_EQ(stats.at("cones"), std::to_string(nc));
  EXPECT_EQ(stats.at("meshes"), std::to_string(MeshNodes(doc, 0)));
  EXPECT_EQ(stats.at("objects"), "1");
  EXPECT_EQ(stats.at("grasps"), std::to_string(plan["grasps"].size()));
  if (plan["grasps"].size() > 1) {
    EXPECT_NE(b.dom.find("id=\"graspq-grasp\""), std::string::npos) << "grasp selector";
  }
  EXPECT_NE(b.dom.find("Q_U"), std::string::npos) << "measures panel";
}

/// Fraction of pixels satisfying `pred` (8-bit sRGB).
template <typename Pred>
double Fraction(const std::vector<unsigned char>& rgb, Pred pred) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) n += pred(rgb[i], rgb[i + 1], rgb[i + 2]) ? 1 : 0;
  return static_cast<double>(n) / static_cast<double>(rgb.size() / 3);
}

TEST(ViewerBrowser, ScreenshotShowsTheObjectAndTheHand) {
  const std::string page = Temp("shot.html"), png = Temp("shot.png");
  ASSERT_EQ(testing::RunCli("view " + Quote(PlanFile()) + " --out " + Quote(page)).exit_code, 0);
  const Browser b = RunChromium(page, png);
  ASSERT_EQ(b.exit_code, 0) << b.log;
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  ASSERT_NE(png_image_begin_read_from_file(&image, png.c_str()), 0) << png;
  image.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> rgb(PNG_IMAGE_SIZE(image));
  ASSERT_NE(png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr), 0);
  png_image_free(&image);
  EXPECT_EQ(image.width, 800u);
  const double drawn = Fraction(rgb, [](int r, int g, int b) { return r < 245 || g < 245 || b < 245; });
  // Object: blue dominant; hand: orange (red well above blue, green between).
  const double object = Fraction(rgb, [](int r, int g, int b) { return b > r + 40 && b > g + 10; });
  const double hand = Fraction(rgb, [](int r, int g, int b) { return r > b + 60 && r > g + 10 && g > b + 20; });
  EXPECT_GT(drawn, 0.05) << "background only";
  EXPECT_GT(object, 0.01) << "no object-coloured pixels";
  EXPECT_GT(hand, 0.002) << "no hand-coloured pixels";
}

TEST(ViewerBrowser, NamesFromInputFilesAreShownNeverRun) {
  // A grasp file whose link and finger labels are markup: they must appear as text in the contact table.
  json grasp = json::parse(Slurp(Data("grasps/fig1_three_contacts.json")));
  grasp["contacts"][0]["link"] = "<script>alert(1)</script>";
  grasp["contacts"][1]["finger"] = "<img src=x onerror=\"document.body.setAttribute('data-pwned','1')\">";
  const std::string file = Temp("evil.json"), page = Temp("evil.html");
  std::ofstream(file) << grasp.dump();
  const auto r = testing::RunCli("view " + Quote(file) + " --out " + Quote(page));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Slurp(page).find("<script>alert(1)"), std::string::npos);
  const Browser b = RunChromium(page);
  ASSERT_EQ(b.exit_code, 0) << b.log;
  EXPECT_EQ(Stats(b.dom)["ready"], "1") << b.log;
  EXPECT_NE(b.dom.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos) << "the name is shown as text";
  EXPECT_EQ(b.dom.find("<script>alert(1)"), std::string::npos);
  EXPECT_EQ(b.dom.find("data-pwned=\"1\""), std::string::npos);
  EXPECT_EQ(b.dom.find("<img src=\"x\""), std::string::npos);
  EXPECT_EQ(PageErrors(b.log), "");
}

}  // namespace
}  // namespace graspq
