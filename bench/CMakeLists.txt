# Google Benchmark programs; bench/README.md says how to run and read them.
find_package(benchmark REQUIRED)
function(graspq_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE GRASPQ_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  graspq_warnings(${name})
endfunction()

graspq_add_bench(bench_quality SOURCES quality_bench.cc LIBS graspq::quality)
graspq_add_bench(bench_objects SOURCES objects_bench.cc LIBS graspq::objects)
graspq_add_bench(bench_kinematics SOURCES kinematics_bench.cc LIBS graspq::kinematics)
graspq_add_bench(bench_planner SOURCES planner_bench.cc LIBS graspq::planner)
# CGAL's bunny and elephant (Debian's libcgal-demo data) for BM_PlanYield, extracted once into the build tree.
set(GRASPQ_BENCH_CGAL_TAR "/usr/share/doc/libcgal-dev/data.tar.gz")
set(GRASPQ_BENCH_CGAL_DIR "${CMAKE_CURRENT_BINARY_DIR}/cgal_data")
if(EXISTS "${GRASPQ_BENCH_CGAL_TAR}" AND NOT EXISTS "${GRASPQ_BENCH_CGAL_DIR}/data/meshes/elephant.off")
  file(MAKE_DIRECTORY "${GRASPQ_BENCH_CGAL_DIR}")
  execute_process(COMMAND tar xzf "${GRASPQ_BENCH_CGAL_TAR}" data/meshes/bunny00.off data/meshes/elephant.off
                  WORKING_DIRECTORY "${GRASPQ_BENCH_CGAL_DIR}")
endif()
target_compile_definitions(bench_planner PRIVATE GRASPQ_CGAL_MESH_DIR="${GRASPQ_BENCH_CGAL_DIR}/data/meshes")
graspq_add_bench(bench_robustness SOURCES robustness_bench.cc LIBS graspq::quality nlohmann_json::nlohmann_json)
graspq_add_bench(bench_uncertainty SOURCES uncertainty_bench.cc LIBS graspq::quality)
# `graspq dataset plan` vs a loop of `graspq plan` processes (runs the graspq binary).
graspq_add_bench(bench_dataset SOURCES dataset_bench.cc LIBS graspq::dataset)
target_compile_definitions(bench_dataset PRIVATE GRASPQ_CLI="$<TARGET_FILE:graspq_cli>")
add_dependencies(bench_dataset graspq_cli)
# Fixed-step closing vs conservative advancement on the same CGAL bunny.
graspq_add_bench(bench_closing SOURCES closing_bench.cc LIBS graspq::planner graspq::objects)
target_compile_definitions(bench_closing PRIVATE GRASPQ_BUNNY_MESH="${GRASPQ_BENCH_CGAL_DIR}/data/meshes/bunny00.off")
# Simulated grasps per second per core in MuJoCo (docs/simulation.md).
graspq_add_bench(bench_simulation SOURCES simulation_bench.cc LIBS graspq::simulation graspq::objects)
# Not a timing benchmark: the measured effect of force_limits paper vs statics on the planner's
# objective (docs/measures.md, issue 22); a plain program.
add_executable(force_limits_effect force_limits_effect.cc)
target_link_libraries(force_limits_effect PRIVATE graspq::planner graspq::experiments nlohmann_json::nlohmann_json)
set_target_properties(force_limits_effect PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
graspq_warnings(force_limits_effect)
