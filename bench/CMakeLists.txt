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
