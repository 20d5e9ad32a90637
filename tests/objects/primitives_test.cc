#include "graspq/objects/primitives.h"

#include <gtest/gtest.h>

#include <cmath>

#include "graspq/objects/mesh_io.h"
#include "test_util.h"

namespace graspq::objects {
namespace {
using testing::DataObject;
using testing::ExpectInputError;

void ExpectCleanSolid(const ObjectModel& o) {
  const MeshReport& r = o.report();
  EXPECT_TRUE(r.closed && r.manifold && r.oriented && r.outward) << o.name();
  EXPECT_TRUE(r.self_intersection_checked) << o.name();
  EXPECT_EQ(r.self_intersecting_pairs, 0u) << o.name();
  EXPECT_EQ(r.components, 1u) << o.name();
}

TEST(Primitives, AnalyticMassPropertiesAreAttachedAndClose) {
  PrimitiveOptions opt;
  opt.segments = 128;
  opt.mass.mass = 0.5;
  const std::vector<ObjectModel> objects = {MakeBox({0.1, 0.2, 0.3}, opt), MakeSphere(0.04, opt),
                                            MakeCylinder(0.03, 0.1, opt), MakeCapsule(0.02, 0.08, opt),
                                            MakeTorus(0.04, 0.012, opt)};
  for (const auto& o : objects) {
    ExpectCleanSolid(o);
    ASSERT_TRUE(o.analytic_mass_properties().has_value()) << o.name();
    const MassProperties& a = *o.analytic_mass_properties();
    const MassProperties& m = o.mass_properties();
    EXPECT_DOUBLE_EQ(m.mass, 0.5) << o.name();
    EXPECT_DOUBLE_EQ(a.density, m.density) << o.name();
    EXPECT_NEAR(m.volume / a.volume, 1.0, 3e-3) << o.name();
    EXPECT_LT((m.I_Cm_O - a.I_Cm_O * (m.volume / a.volume)).norm() / a.I_Cm_O.norm(), 3e-3) << o.name();
  }
  EXPECT_NEAR(objects[1].torque_radius(), 0.04, 1e-12);
  EXPECT_NEAR(objects[3].torque_radius(), 0.06, 1e-12);
  EXPECT_NEAR(objects[4].torque_radius(), 0.052, 1e-12);
}

TEST(Primitives, AnalyticFormulasAgainstIndependentValues) {
  // Solid sphere 2/5 m r², cylinder m(3r²+h²)/12 and m r²/2, torus m(R² + 3r²/4) about its axis.
  const MassSpec unit;
  const MassProperties s = SphereMassProperties(1.0, unit);
  EXPECT_NEAR(s.volume, 4.18879020478639, 1e-13);
  EXPECT_NEAR(s.I_Cm_O(0, 0), 0.4 * s.mass, 1e-10);
  const MassProperties t = TorusMassProperties(2.0, 1.0, unit);
  EXPECT_NEAR(t.volume, 39.4784176043574, 1e-12);
  EXPECT_NEAR(t.I_Cm_O(2, 2), t.mass * 4.75, 1e-9);
  // A capsule of zero-length limit is a sphere; of tiny radius a thin rod (m l²/12).
  const MassProperties c0 = CapsuleMassProperties(1.0, 1e-9, unit);
  EXPECT_NEAR(c0.I_Cm_O(0, 0) / c0.mass, 0.4, 1e-8);
  const MassProperties rod = CapsuleMassProperties(1e-4, 1.0, unit);
  EXPECT_NEAR(rod.I_Cm_O(0, 0) / rod.mass, 1.0 / 12.0, 1e-3);
}

TEST(Primitives, InvalidDimensionsAreRefused) {
  ExpectInputError([] { MakeSphere(-1); }, {"sphere radius", "-1"});
  ExpectInputError([] { MakeTorus(0.01, 0.02); }, {"minor radius", "major radius"});
  ExpectInputError([] { MakeBox({1, 0, 1}); }, {"box size"});
  PrimitiveOptions opt;
  opt.segments = 2;
  ExpectInputError([&] { MakeCylinder(1, 1, opt); }, {"segments = 2"});
  MugParams mug;
  mug.wall = 0.03;
  ExpectInputError([&] { MakeMug(mug); }, {"mug wall"});
  BananaParams banana;
  banana.arc_angle = 4;
  ExpectInputError([&] { MakeBanana(banana); }, {"arc_angle"});
}

TEST(EverydayObjects, AreCleanSolidsWithPlausibleMassProperties) {
  const ObjectModel mug = MakeMug(), bottle = MakeBottle(), banana = MakeBanana();
  for (const ObjectModel* o : {&mug, &bottle, &banana}) ExpectCleanSolid(*o);
  // Mug: more than the cup alone (π(R²H - (R-w)²(H-w))), less than cup + the whole torus.
  const MugParams p;
  const double cup = M_PI * (p.outer_radius * p.outer_radius * p.height -
                             std::pow(p.outer_radius - p.wall, 2) * (p.height - p.wall));
  const double torus = 2 * M_PI * M_PI * p.handle_radius * p.handle_tube * p.handle_tube;
  EXPECT_GT(mug.mass_properties().volume, 0.99 * cup + 0.5 * torus);
  EXPECT_LT(mug.mass_properties().volume, cup + torus);
  EXPECT_GT(mug.mass_properties().p_OCm.x(), 0.003);  // the handle pulls the centre of mass to +x
  EXPECT_GT(mug.bounding_box().max().x(), p.outer_radius + p.handle_radius);
  // The handle has a hole: a point in its middle is outside the solid; the wall is inside.
  const double xc = p.outer_radius - p.wall / 2 + p.handle_tube + p.handle_radius;
  EXPECT_FALSE(mug.Contains({xc, 0, p.height / 2}));
  EXPECT_TRUE(mug.Contains({xc + p.handle_radius, 0, p.height / 2}));
  EXPECT_TRUE(mug.Contains({p.outer_radius - p.wall / 2, 0.0, 0.02}));
  EXPECT_FALSE(mug.Contains({0, 0, p.height / 2}));  // the cavity is empty
  // Bottle: between the body cylinder and the body + shoulder + neck cylinders.
  const BottleParams b;
  const double body = M_PI * b.body_radius * b.body_radius * b.body_height;
  EXPECT_GT(bottle.mass_properties().volume, body);
  EXPECT_LT(bottle.mass_properties().volume, body + M_PI * b.body_radius * b.body_radius *
                                                        (b.shoulder_height + b.neck_height));
  EXPECT_NEAR(bottle.mass_properties().p_OCm.head<2>().norm(), 0.0, 1e-12);
  // Banana: close to the tube volume ∫ π a(s)² ds along the centre line = π a² L · 2/3 (ellipsoidal
  // taper a = a_max sqrt(1 - s²)), with L = arc_radius·arc_angle.
  const BananaParams n;
  const double tube = M_PI * n.max_radius * n.max_radius * n.arc_radius * n.arc_angle * 2.0 / 3.0;
  EXPECT_NEAR(banana.mass_properties().volume / tube, 1.0, 0.03);
  EXPECT_GT(banana.mass_properties().p_OCm.z(), 0.0);  // the ends curve up
}

TEST(BundledData, FilesMatchTheGenerators) {
  // data/objects was written by graspq_generate_objects; the files must still be what the code makes.
  PrimitiveOptions fine;
  fine.segments = 48;
  const std::vector<std::pair<std::string, double>> expected = {
      {"sphere_r40mm.obj", MakeSphere(0.04, fine).mass_properties().volume},
      {"box_60x40x80mm.obj", 0.06 * 0.04 * 0.08},
      {"cylinder_r30mm_h100mm.obj", MakeCylinder(0.03, 0.1, fine).mass_properties().volume},
      {"capsule_r20mm_l80mm.obj", MakeCapsule(0.02, 0.08, fine).mass_properties().volume},
      {"torus_R40mm_r12mm.obj", MakeTorus(0.04, 0.012, fine).mass_properties().volume},
      {"mug.obj", MakeMug({}, fine).mass_properties().volume},
      {"bottle.obj", MakeBottle({}, fine).mass_properties().volume},
  };
  for (const auto& [file, volume] : expected) {
    const ObjectModel o = LoadObject(DataObject(file));
    EXPECT_NEAR(o.mass_properties().volume / volume, 1.0, 1e-6) << file;
    EXPECT_TRUE(o.report().repairs.empty()) << file;
  }
}

}  // namespace
}  // namespace graspq::objects
