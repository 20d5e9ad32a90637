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
graspq_add_bench(bench_robustness SOURCES robustness_bench.cc LIBS graspq::quality nlohmann_json::nlohmann_json)
graspq_add_bench(bench_uncertainty SOURCES uncertainty_bench.cc LIBS graspq::quality)
# `graspq dataset plan` vs a loop of `graspq plan` processes (runs the graspq binary).
graspq_add_bench(bench_dataset SOURCES dataset_bench.cc LIBS graspq::dataset)
target_compile_definitions(bench_dataset PRIVATE GRASPQ_CLI="$<TARGET_FILE:graspq_cli>")
add_dependencies(bench_dataset graspq_cli)
# Not a timing benchmark: the measured effect of force_limits paper vs statics on the planner's
# objective (docs/measures.md, issue 22); a plain program.
add_executable(force_limits_effect force_limits_effect.cc)
target_link_libraries(force_limits_effect PRIVATE graspq::planner nlohmann_json::nlohmann_json)
set_target_properties(force_limits_effect PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
graspq_warnings(force_limits_effect)
