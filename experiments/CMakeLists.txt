# graspq::experiments — studies and benchmarks built on the libraries: the paper's simulated study,
# ranking of candidate grasps, and the actuation-scheme benchmark. Depends on everything below it.
graspq_add_library(experiments
  SOURCES
    src/actuation_benchmark.cc
    src/csv.cc
    src/external_sort.cc
    src/hand_candidates.cc
    src/line_reader.cc
    src/link_contacts.cc
    src/object_spec.cc
    src/paper_study.cc
    src/paper_observations.cc
    src/progress.cc
    src/rank_correlation.cc
    src/resources.cc
    src/shard.cc
    src/validation_measures.cc
    src/validation_summary.cc
  PUBLIC_DEPS graspq::quality graspq::kinematics graspq::objects graspq::planner
  # Header-only and used in .cc files only: kept out of the exported interface (the installed package
  # config does not look for nlohmann_json).
  PRIVATE_DEPS $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> yaml-cpp Threads::Threads)
# Where bundled data and scripts are found from a build tree and from an installed prefix (resources.h).
target_compile_definitions(graspq_experiments PRIVATE
  GRASPQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GRASPQ_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}")
install(FILES ${PROJECT_SOURCE_DIR}/scripts/plot_study.gp ${PROJECT_SOURCE_DIR}/scripts/plot_actuation.gp
        ${PROJECT_SOURCE_DIR}/scripts/plot_validation.gp
        DESTINATION ${CMAKE_INSTALL_DATADIR}/graspq/scripts)
