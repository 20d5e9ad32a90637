// Writes the bundled objects of data/objects (see data/objects/README.md):
//   graspq_generate_objects <output-dir>
// Every file is made by the generators in graspq/objects/primitives.h, so the files can be
// regenerated exactly; tests/objects/bundled_data_test.cc checks that they still match.
#include <iostream>
#include <string>

#include "graspq/objects/mesh_io.h"
#include "graspq/objects/primitives.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: graspq_generate_objects <output-dir>\n";
    return 2;
  }
  namespace o = graspq::objects;
  const std::string dir = argv[1];
  try {
    o::PrimitiveOptions fine;
    fine.segments = 48;
    o::PrimitiveOptions banana;
    banana.segments = 32;
    o::WriteMesh(dir + "/sphere_r40mm.obj", o::MakeSphere(0.04, fine).mesh());
    o::WriteMesh(dir + "/box_60x40x80mm.obj", o::MakeBox({0.06, 0.04, 0.08}).mesh());
    o::WriteMesh(dir + "/cylinder_r30mm_h100mm.obj", o::MakeCylinder(0.03, 0.1, fine).mesh());
    o::WriteMesh(dir + "/capsule_r20mm_l80mm.obj", o::MakeCapsule(0.02, 0.08, fine).mesh());
    o::WriteMesh(dir + "/torus_R40mm_r12mm.obj", o::MakeTorus(0.04, 0.012, fine).mesh());
    o::WriteMesh(dir + "/mug.obj", o::MakeMug({}, fine).mesh());
    o::WriteMesh(dir + "/bottle.obj", o::MakeBottle({}, fine).mesh());
    o::WriteMesh(dir + "/banana.obj", o::MakeBanana({}, banana).mesh());
    // The same box in millimetres as binary STL, to exercise --scale 0.001.
    o::WriteMesh(dir + "/box_60x40x80mm_in_mm.stl", o::MakeBox({0.06, 0.04, 0.08}).mesh(), 0.001);
  } catch (const std::exception& e) {
    std::cerr << "graspq_generate_objects: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
