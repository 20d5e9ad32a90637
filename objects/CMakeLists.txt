# graspq::objects — Eigen + CGAL + FCL: meshes, validation and repair, mass properties, surface queries,
# collision geometry. CGAL code stays in three translation units (each ~45 s / 1.6 GB to compile):
# src/cgal_backend.cc (I/O, triangulation, degeneracies, self-intersections), src/cgal_boolean.cc (union)
# and src/cgal_repair.cc (hole filling, alpha wrapping, Hausdorff distances).
graspq_add_library(objects
  SOURCES
    src/backend.cc
    src/cgal_backend.cc
    src/cgal_boolean.cc
    src/cgal_repair.cc
    src/mesh_io.cc
    src/assimp_reader.cc
    src/validation.cc
    src/mass_properties.cc
    src/surface_bvh.cc
    src/ray_exit.cc
    src/object_model.cc
    src/primitives.cc
  PUBLIC_DEPS graspq::common Eigen3::Eigen fcl
  PRIVATE_DEPS CGAL::CGAL assimp::assimp)

# Writes the bundled objects of data/objects (not installed): graspq_generate_objects <dir>.
add_executable(graspq_generate_objects tools/generate_objects.cc)
target_link_libraries(graspq_generate_objects PRIVATE graspq_objects)
graspq_warnings(graspq_generate_objects)

# GCC 12 reports a -Wmaybe-uninitialized false positive inside CGAL's Epic_converter.h (std::pair of a
# default-constructed Ray_3) when cgal_boolean.cc is optimised with sanitizers; it is not in our code.
set_source_files_properties(src/cgal_boolean.cc PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
