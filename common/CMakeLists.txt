# graspq::common: header-only error tiers, the diagnostics sink and ParallelFor, shared by every module.
add_library(graspq_common INTERFACE)
add_library(graspq::common ALIAS graspq_common)
set_target_properties(graspq_common PROPERTIES EXPORT_NAME common)
target_compile_features(graspq_common INTERFACE cxx_std_17)
# graspq/common/parallel.h (header-only ParallelFor) uses std::thread.
target_link_libraries(graspq_common INTERFACE Threads::Threads)
target_include_directories(graspq_common INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/graspq/common/version.h @ONLY)
target_include_directories(graspq_common INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
install(DIRECTORY include/ ${CMAKE_CURRENT_BINARY_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
