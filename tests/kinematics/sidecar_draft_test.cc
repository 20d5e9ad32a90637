// DraftSidecar against the hand-written sidecars of the bundled hands (an independent reference: their
// fingers, tips and closing directions were designed by hand), plus transmissions and errors.
#include "graspq/kinematics/sidecar_draft.h"

#include <gtest/gtest.h>

#include <map>

#include "graspq/common/error.h"
#include "test_util.h"

namespace graspq::kinematics {
namespace {

using testing::FreshDir;
using testing::HandPath;
using testing::LoadBundled;
using testing::WriteFile;

HandModel LoadDraft(const std::string& urdf, const SidecarDraft& draft, const std::string& tag) {
  const auto dir = FreshDir(tag);
  LoadOptions o;
  o.sidecar_path = WriteFile(dir / "draft.actuation.yaml", draft.yaml);
  return LoadHand(urdf, o);
}

// Sign of the closing motion of each coordinate: sign(Σ_a closing_sign_a · ratio_a,k).
std::map<std::string, int> ClosingSigns(const HandModel& m) {
  std::map<std::string, int> out;
  for (int k = 0; k < m.nq(); ++k) {
    double s = 0;
    for (const Actuator& a : m.actuators) s += a.closing_sign * a.ratios[k];
    out[m.QName(k)] = s > 1e-12 ? 1 : (s < -1e-12 ? -1 : 0);
  }
  return out;
}

std::map<std::string, std::string> TipLinks(const HandModel& m) {
  std::map<std::string, std::string> out;  // base link -> tip link
  for (const Finger& f : m.fingers) {
    out[m.links[static_cast<std::size_t>(f.base_link)].name] = m.links[static_cast<std::size_t>(f.tip_link)].name;
  }
  return out;
}

TEST(DraftSidecar, GrippersMatchTheirHandWrittenSidecars) {
  for (const std::string name : {"parallel_jaw", "adaptive_gripper_3f", "barrett_like"}) {
    SCOPED_TRACE(name);
    const HandModel ref = LoadBundled(name);
    const SidecarDraft draft = DraftSidecar(HandPath(name), {});
    const HandModel m = LoadDraft(HandPath(name), draft, "draft_" + name);
    EXPECT_EQ(m.palm_link, ref.palm_link);
    EXPECT_LT((m.approach_H - ref.approach_H).norm(), 1e-9) << m.approach_H.transpose();
    EXPECT_EQ(TipLinks(m), TipLinks(ref));
    const auto signs = ClosingSigns(m), ref_signs = ClosingSigns(ref);
    EXPECT_EQ(signs, ref_signs);
    EXPECT_TRUE(WithinLimits(m, m.open_posture));
  }
}

TEST(DraftSidecar, AnthropomorphicHandWithTheApproachGiven) {
  // The extended human-like hand at q = 0 has its fingertips in the palm plane: the approach cannot be
  // guessed from them (docs/hands.md), so it is given. Then every flexion joint closes as designed.
  DraftOptions o;
  o.approach_H = Eigen::Vector3d(0, 0, -1);
  const std::string urdf = HandPath("anthropomorphic20");
  const HandModel ref = LoadBundled("anthropomorphic20");
  const HandModel m = LoadDraft(urdf, DraftSidecar(urdf, o), "draft_anthro");
  EXPECT_EQ(TipLinks(m), TipLinks(ref));
  EXPECT_EQ(m.fingers.size(), 5u);
  const auto signs = ClosingSigns(m), ref_signs = ClosingSigns(ref);
  int agreed = 0;
  for (const char* f : {"index", "middle", "ring", "little"}) {
    for (const char* j : {"_j2", "_j3", "_j4"}) {
      const std::string q = std::string(f) + j;
      EXPECT_EQ(signs.at(q), ref_signs.at(q)) << q;
      agreed += signs.at(q) == ref_signs.at(q);
    }
  }
  EXPECT_EQ(agreed, 12);
}

TEST(DraftSidecar, TransmissionsMimicsAndTipPointsOnASmallHand) {
  const auto dir = FreshDir("draft_small");
  // Base link joined by a fixed joint (the palm is guessed below it); two fingers along +z at x = ±0.04,
  // closing about ±y; a sideways joint about x; a <transmission> on the left proximal joint.
  const std::string urdf = WriteFile(dir / "h.urdf", R"(<robot name="small">
  <link name="base"/>
  <link name="palm"><collision><origin xyz="0 0 -0.01"/><geometry><box size="0.1 0.04 0.02"/></geometry></collision></link>
  <link name="l1"><collision><origin xyz="0 0 0.025"/><geometry><box size="0.01 0.01 0.05"/></geometry></collision></link>
  <link name="l2"><collision><origin xyz="0 0 0.02"/><geometry><cylinder radius="0.005" length="0.04"/></geometry></collision></link>
  <link name="r1"><collision><origin xyz="0 0 0.025"/><geometry><box size="0.01 0.01 0.05"/></geometry></collision></link>
  <joint name="mount" type="fixed"><parent link="base"/><child link="palm"/><origin xyz="0 0 0.1"/></joint>
  <joint name="lj1" type="revolute"><parent link="palm"/><child link="l1"/><origin xyz="-0.04 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="1.2" effort="4" velocity="1"/></joint>
  <joint name="lj2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.05"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="rj1" type="revolute"><parent link="palm"/><child link="r1"/><origin xyz="0.04 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="0.1" effort="4" velocity="1"/><mimic joint="lj1" multiplier="-1"/></joint>
  <transmission name="t_left">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="lj1"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="motor"><mechanicalReduction>50</mechanicalReduction></actuator>
  </transmission>
  <transmission name="t_old" type="pr2_mechanism_model/SimpleTransmission">
    <joint name="rj1"/><actuator name="motor"/><mechanicalReduction>50</mechanicalReduction>
  </transmission>
</robot>
)");
  const HandModel plain = LoadHand(urdf);
  const std::vector<Transmission> t = ReadTransmissions(urdf, plain);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].actuator, "motor");
  EXPECT_EQ(t[0].joint, "lj1");
  EXPECT_EQ(t[0].reduction, 50);
  EXPECT_EQ(t[1].type, "pr2_mechanism_model/SimpleTransmission");
  EXPECT_EQ(t[1].joint, "rj1");

  const SidecarDraft draft = DraftSidecar(urdf, {});
  const HandModel m = LoadDraft(urdf, draft, "draft_small_load");
  EXPECT_EQ(m.links[static_cast<std::size_t>(m.palm_link)].name, "palm");
  EXPECT_LT((m.approach_H - Eigen::Vector3d::UnitZ()).norm(), 1e-9);
  ASSERT_EQ(m.fingers.size(), 2u);
  EXPECT_EQ(m.fingers[0].name, "l1");
  EXPECT_EQ(m.links[static_cast<std::size_t>(m.fingers[0].tip_link)].name, "l2");
  // The far end of the cylinder along the phalanx: its cap centre.
  EXPECT_LT((m.fingers[0].p_tip_L - Eigen::Vector3d(0, 0, 0.04)).norm(), 1e-9) << m.fingers[0].p_tip_L.transpose();
  EXPECT_LT((m.fingers[1].p_tip_L - Eigen::Vector3d(0, 0, 0.05)).norm(), 1e-9) << m.fingers[1].p_tip_L.transpose();
  // motor: both transmissions (rj1 mimics lj1: the same coordinate, driven once).
  ASSERT_EQ(m.na(), 2);
  EXPECT_EQ(m.actuators[0].name, "motor");
  EXPECT_EQ(m.actuators[0].closing_sign, 1);
  EXPECT_EQ(m.actuators[1].name, "lj2");
  EXPECT_EQ(m.actuators[0].ratios[m.QIndex("lj1")], 1.0);
  EXPECT_EQ(m.actuators[1].closing_sign, 0);  // the sideways joint moves the tip tangentially
  EXPECT_EQ(m.open_posture[m.QIndex("lj1")], -0.1);  // opening limited by the lower limit
  EXPECT_EQ(m.open_posture[m.QIndex("lj2")], 0.0);
  EXPECT_NE(draft.yaml.find("mechanicalReduction 50 not applied"), std::string::npos) << draft.yaml;
  EXPECT_NE(draft.yaml.find("rj1 = -1 * lj1 + 0"), std::string::npos) << draft.yaml;
  EXPECT_TRUE(draft.unresolved.empty());
  EXPECT_TRUE(DraftTodos(WriteFile(dir / "d.yaml", draft.yaml)).empty());

  // --palm, errors.
  DraftOptions bad;
  bad.palm_link = "nope";
  try {
    DraftSidecar(urdf, bad);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--palm 'nope' is not a <link> of the URDF (links: base, palm, l1, l2, r1)"),
              std::string::npos)
        << e.what();
  }
  bad.palm_link = "l2";  // a leaf: no finger below it
  EXPECT_THROW(DraftSidecar(urdf, bad), InputError);
  DraftOptions zero;
  zero.approach_H = Eigen::Vector3d::Zero();
  EXPECT_THROW(DraftSidecar(urdf, zero), InputError);
}

TEST(ReadTransmissions, BadTransmissionsNameTheElement) {
  const auto dir = FreshDir("trans_bad");
  auto urdf = [&](const std::string& transmission) {
    return WriteFile(dir / "t.urdf", R"(<robot name="t">
  <link name="palm"/><link name="a"/>
  <joint name="j" type="revolute"><parent link="palm"/><child link="a"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>
  <joint name="f" type="fixed"><parent link="a"/><child link="b"/></joint><link name="b"/>
)" + transmission + "</robot>\n");
  };
  auto expect = [&](const std::string& transmission, const std::string& fragment) {
    const std::string path = urdf(transmission);
    try {
      ReadTransmissions(path, LoadHand(path));
      ADD_FAILURE() << transmission;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("t.urdf:5: <transmission name='x'>"), std::string::npos) << e.what();
    }
  };
  expect(R"(<transmission name="x"><type>transmission_interface/DifferentialTransmission</type><joint name="j"/></transmission>)",
         "unsupported transmission type 'transmission_interface/DifferentialTransmission'");
  expect(R"(<transmission name="x"><joint name="j"/></transmission>)", "no <type>");
  expect(R"(<transmission name="x"><type>SimpleTransmission</type><joint name="zz"/></transmission>)", "unknown joint 'zz'");
  expect(R"(<transmission name="x"><type>SimpleTransmission</type><joint name="f"/></transmission>)", "'f' is fixed");
  expect(R"(<transmission name="x"><type>SimpleTransmission</type></transmission>)", "one <joint>, found 0");
  expect(R"(<transmission name="x"><type>SimpleTransmission</type><joint name="j"/><actuator name="m"><mechanicalReduction>0</mechanicalReduction></actuator></transmission>)",
         "<mechanicalReduction> '0'");
}

}  // namespace
}  // namespace graspq::kinematics
