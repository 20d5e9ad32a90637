# Tests of graspq::objects (one file per header under test).
#
# Real meshes no one here made: CGAL's demo data (Debian libcgal-demo, installed by
# scripts/install-deps.sh) is extracted at configure time into the build tree (never committed);
# assimp's test models (assimp-testmodels) are read in place.
set(GRASPQ_CGAL_DATA_TAR "/usr/share/doc/libcgal-dev/data.tar.gz")
set(GRASPQ_CGAL_MESHES_DIR "${CMAKE_CURRENT_BINARY_DIR}/cgal_data/data/meshes")
set(GRASPQ_CGAL_MESHES
  bunny00.off elephant.off elephant-with-holes.off cube.off cube-shuffled.off tet-shuffled.off
  tetrahedron.off blobby.off blobby-shuffled.off cube-ouvert.off cow.off knot1.off
  tetra_intersected_by_triangle.off bull.off mushroom.off sphere.off sphere.ply sphere.stl
  cube_quad.off quads_to_stitch.off colored_tetra.ply b9.ply torus_quad.off octahedron.off
  # corpus_test.cc (issue 12)
  anchor.off femur.off handle.off sphere966.off homer.off cactus.off elk.off pinion_small.off spool.off
  pig.off camel.off man.off blobby_3cc.off)
if(EXISTS "${GRASPQ_CGAL_DATA_TAR}")
  set(_members "")
  foreach(m ${GRASPQ_CGAL_MESHES})
    list(APPEND _members "data/meshes/${m}")
  endforeach()
  file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/cgal_data")
  execute_process(COMMAND tar xzf "${GRASPQ_CGAL_DATA_TAR}" ${_members}
                  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/cgal_data"
                  RESULT_VARIABLE _tar_result)
  if(NOT _tar_result EQUAL 0)
    message(WARNING "extracting CGAL demo meshes from ${GRASPQ_CGAL_DATA_TAR} failed: ${_tar_result}")
  endif()
else()
  message(WARNING "${GRASPQ_CGAL_DATA_TAR} missing (install libcgal-demo): the real-mesh tests will fail")
endif()

graspq_add_test(objects_tests
  SOURCES
    mesh_io_test.cc
    dae_io_test.cc
    validation_test.cc
    repair_test.cc
    mass_properties_test.cc
    surface_bvh_test.cc
    ray_exit_test.cc
    object_model_test.cc
    primitives_test.cc
    real_meshes_test.cc
    fuzz_test.cc
  LIBS graspq::objects)
target_compile_definitions(objects_tests PRIVATE
  GRASPQ_CGAL_MESHES_DIR="${GRASPQ_CGAL_MESHES_DIR}"
  GRASPQ_ASSIMP_MODELS_DIR="/usr/share/assimp/models")

# Every object-like mesh of both corpora through the repair pipeline (issue 12). Its own executable so
# that ctest runs it in parallel with the rest; under the sanitizer build only a small subset (one mesh
# per defect class, all small).
graspq_add_test(objects_corpus_tests
  SOURCES
    corpus_test.cc
  LIBS graspq::objects)
target_compile_definitions(objects_corpus_tests PRIVATE
  GRASPQ_CGAL_MESHES_DIR="${GRASPQ_CGAL_MESHES_DIR}"
  GRASPQ_ASSIMP_MODELS_DIR="/usr/share/assimp/models")
if(GRASPQ_SANITIZE)
  target_compile_definitions(objects_corpus_tests PRIVATE GRASPQ_CORPUS_SUBSET=1)
endif()
