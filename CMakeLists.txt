cmake_minimum_required(VERSION 3.16)
project(graspq VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Grasp planning and quality measures for underactuated and synergy-driven hands")

option(GRASPQ_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRASPQ_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GRASPQ_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(GRASPQ_BUILD_PYTHON "Build the graspq Python package (pybind11; never in the sanitizer build)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GraspqTarget)

if(GRASPQ_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  # Eigen trusts glibc's 16-byte-aligned malloc except under ASan, where it switches to its own offset
  # ("handmade") allocation. OMPL and FCL were built without ASan, so Eigen templates instantiated in
  # both (e.g. JacobiSVD::allocate inside ompl::base::ProjectionMatrix) would allocate one way and free
  # the other (ASan: bad-free). ASan's malloc is 16-byte aligned as well, so keep Eigen's glibc path.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

# ---- Dependencies (all from Debian 12 packages; scripts/install-deps.sh installs them) ----
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Qhull REQUIRED)                       # Qhull::qhull_r (reentrant C API)
find_package(urdfdom REQUIRED)                     # urdfdom_INCLUDE_DIRS / urdfdom_LIBRARIES
find_package(PkgConfig REQUIRED)
pkg_check_modules(GRASPQ_URDFDOM_PC QUIET urdfdom)  # only for its version string
find_package(fcl REQUIRED)                         # target: fcl
find_package(CGAL REQUIRED)                        # CGAL::CGAL
find_package(ompl REQUIRED)                        # OMPL 1.5.2: no imported target
find_package(Boost REQUIRED COMPONENTS filesystem serialization system)
set(NLopt_DIR "/usr/lib/x86_64-linux-gnu/cmake/nlopt" CACHE PATH "NLopt C library package config")
find_package(NLopt REQUIRED CONFIG)                # NLopt::nlopt
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(assimp REQUIRED CONFIG)             # assimp::assimp: COLLADA meshes (objects/src/assimp_reader.cc)
find_package(Threads REQUIRED)
# GLPK (libglpk-dev) ships no CMake config: one imported target, used only by quality/src/lp_glpk.cc.
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
if(NOT TARGET GLPK::glpk)
  add_library(GLPK::glpk UNKNOWN IMPORTED)
  set_target_properties(GLPK::glpk PROPERTIES IMPORTED_LOCATION ${GLPK_LIBRARY}
                        INTERFACE_INCLUDE_DIRECTORIES ${GLPK_INCLUDE_DIR})
endif()

find_package(TinyGLTF REQUIRED)                    # TinyGLTF::TinyGLTF (Debian libtinygltf-dev; scene/ only)
# HDF5 (Debian libhdf5-dev, C API; dataset/ only) through its pkg-config file: FindHDF5 needs the C language.
pkg_check_modules(GRASPQ_HDF5 REQUIRED IMPORTED_TARGET hdf5)  # PkgConfig::GRASPQ_HDF5
find_package(mujoco 2.2 REQUIRED CONFIG)           # mujoco::mujoco (Debian libmujoco-dev 2.2.2; simulation/ only)

# OMPL 1.5.2 ships no imported target: wrap it once here.
if(NOT TARGET graspq_ompl)
  add_library(graspq_ompl INTERFACE)
  target_include_directories(graspq_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(graspq_ompl INTERFACE ${OMPL_LIBRARIES} Boost::filesystem Boost::serialization Boost::system)
endif()

# ---- Modules (dependencies point one way: common <- quality, kinematics, objects <- planner <- apps) ----
add_subdirectory(common)
add_subdirectory(quality)
add_subdirectory(kinematics)
add_subdirectory(objects)
add_subdirectory(planner)
add_subdirectory(experiments)
add_subdirectory(scene)
add_subdirectory(dataset)
add_subdirectory(simulation)

add_library(graspq INTERFACE)
add_library(graspq::graspq ALIAS graspq)
target_link_libraries(graspq INTERFACE graspq_quality graspq_kinematics graspq_objects graspq_planner graspq_experiments graspq_scene graspq_dataset graspq_simulation)
set_target_properties(graspq PROPERTIES EXPORT_NAME graspq)

add_subdirectory(apps)
# The Python interpreter is not built with ASan: no Python module (nor its tests) in the sanitizer build.
if(GRASPQ_BUILD_PYTHON AND NOT GRASPQ_SANITIZE)
  add_subdirectory(python)
endif()

if(GRASPQ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRASPQ_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---- Install and package config: find_package(graspq) gives graspq::quality ... ----
include(CMakePackageConfigHelpers)
install(TARGETS graspq_common graspq_quality graspq_kinematics graspq_objects graspq_planner graspq_experiments graspq_scene graspq_dataset graspq_simulation graspq graspq_ompl
        EXPORT graspqTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT graspqTargets NAMESPACE graspq:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/graspq)
configure_package_config_file(cmake/graspqConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/graspqConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/graspq)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/graspqConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/graspqConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/graspqConfigVersion.cmake"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/graspq)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/graspq)
