// graspq/dataset/manifest.h: parsing, glob expansion, and every bad input named.
#include "graspq/dataset/manifest.h"

#include <gtest/gtest.h>

#include "graspq/common/error.h"
#include "test_util.h"

namespace graspq::dataset {
namespace {

using testing::Hand;
using testing::ManifestText;
using testing::Obj;
using testing::WriteScratch;

std::string ErrorOf(const std::string& text) {
  try {
    ParseManifestText(text, "m.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DatasetManifest, BundledExampleParses) {
  const Manifest m = ParseManifest(GRASPQ_DATA_DIR "/datasets/bundled_small.json");
  ASSERT_EQ(m.objects.size(), 3u);  // sphere, the glob's one box .obj, cylinder
  EXPECT_EQ(m.objects[0].name, "sphere_r40mm");
  EXPECT_EQ(m.objects[1].name, "box_60x40x80mm");
  EXPECT_EQ(m.objects[1].path_as_written, "../objects/box_60x40x80mm.obj");
  EXPECT_NE(m.objects[1].where.find("glob match"), std::string::npos);
  EXPECT_EQ(m.objects[2].name, "cylinder");
  ASSERT_EQ(m.hands.size(), 2u);
  EXPECT_EQ(m.hands[1].name, "adaptive_gripper_3f");
  EXPECT_FALSE(m.hands[1].sidecar.empty());
  EXPECT_EQ(m.seed, 20261217u);
  EXPECT_NE(m.planner_json.find("\"samples\":128"), std::string::npos);
}

TEST(DatasetManifest, GlobIsSortedAndRelativeToTheManifest) {
  const std::string path = WriteScratch(
      "glob.json", ManifestText("{\"glob\": \"" GRASPQ_DATA_DIR "/objects/*.obj\", \"scale\": 2}", Hand("parallel_jaw")));
  const Manifest m = ParseManifest(path);
  ASSERT_GE(m.objects.size(), 5u);
  for (std::size_t i = 1; i < m.objects.size(); ++i) EXPECT_LT(m.objects[i - 1].path, m.objects[i].path);
  for (const auto& o : m.objects) EXPECT_EQ(o.scale, 2.0);
}

TEST(DatasetManifest, BadInputNamesTheEntry) {
  const std::string hand = Hand("parallel_jaw");
  const struct {
    std::string text, expected;
  } cases[] = {
      {"{", "m.json: not valid JSON"},
      {ManifestText(Obj("sphere_r40mm.obj"), hand, ", \"sed\": 1"), "m.json: manifest: unknown key 'sed'"},
      {ManifestText("{\"path\": \"nope.obj\"}", hand), "m.json: objects[0].path: no such file 'nope.obj'"},
      {ManifestText("{\"glob\": \"/nonexistent/*.obj\"}", hand), "m.json: objects[0].glob: '/nonexistent/*.obj' matches no file"},
      {ManifestText(Obj("sphere_r40mm.obj"), "{\"urdf\": \"x.urdf\"}"), "m.json: hands[0].urdf: no such file 'x.urdf'"},
      {ManifestText("{\"path\": \"" GRASPQ_DATA_DIR "/objects/mug.obj\", \"scal\": 1}", hand),
       "m.json: objects[0]: unknown key 'scal'"},
      {ManifestText("{\"path\": \"" GRASPQ_DATA_DIR "/objects/mug.obj\", \"scale\": -1}", hand),
       "m.json: objects[0].scale: expected a positive number, got -1"},
      {ManifestText("{\"path\": \"" GRASPQ_DATA_DIR "/objects/mug.obj\", \"repair\": \"fix\"}", hand),
       "m.json: objects[0].repair: expected auto, topology, wrap or none"},
      {ManifestText(Obj("mug.obj") + "," + Obj("mug.obj"), hand),
       "m.json: duplicate job: objects[0] and objects[1] are both object 'mug'"},
      {ManifestText(Obj("mug.obj") + ",{\"path\": \"" GRASPQ_DATA_DIR "/objects/mug.obj\", \"name\": \"cup\"}", hand),
       "m.json: duplicate job: objects[0] and objects[1] are the same object"},
      {ManifestText(Obj("mug.obj"), hand + "," + hand), "m.json: duplicate job: hands[0] and hands[1] are both hand"},
      {ManifestText("", hand), "m.json: objects: expected a non-empty array"},
      {"{\"graspq_dataset\": 2, \"seed\": 1, \"objects\": [], \"hands\": []}", "m.json: graspq_dataset: expected 1"},
      {"{\"graspq_dataset\": 1, \"objects\": [], \"hands\": []}", "m.json: manifest: missing key \"seed\""},
      {ManifestText(Obj("mug.obj"), hand, ", \"planner\": 3"), "m.json: planner: expected an object"},
  };
  for (const auto& c : cases) {
    const std::string error = ErrorOf(c.text);
    EXPECT_NE(error.find(c.expected), std::string::npos) << c.text << "\n  gave: " << error;
  }
}

TEST(DatasetManifest, UnreadableFileIsNamed) {
  try {
    ParseManifest("/nonexistent/m.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/m.json: cannot read"), std::string::npos);
  }
}

}  // namespace
}  // namespace graspq::dataset
