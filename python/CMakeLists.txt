# The Python package `graspq`: pybind11 bindings of the C++ libraries (bindings only; the Python API is
# a view of them). Built only in the non-sanitizer build (the Python interpreter is not built with ASan;
# the top-level CMakeLists.txt adds this directory only when GRASPQ_SANITIZE is OFF).
#
# Debian's interpreter is pinned (its numpy/pytest/h5py packages are the ones the tests use; a pyenv
# `python3` earlier on PATH has no numpy): override with -DGRASPQ_PYTHON_EXECUTABLE=... .
set(GRASPQ_PYTHON_EXECUTABLE "/usr/bin/python3" CACHE FILEPATH "Python interpreter of the graspq package")
set(PYTHON_EXECUTABLE "${GRASPQ_PYTHON_EXECUTABLE}" CACHE FILEPATH "Python interpreter (pybind11)" FORCE)
set(Python_EXECUTABLE "${GRASPQ_PYTHON_EXECUTABLE}" CACHE FILEPATH "Python interpreter" FORCE)
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 REQUIRED CONFIG)

# The package directory in the build tree: build/python/graspq/{__init__.py, *.pyi, _graspq*.so}, so
# PYTHONPATH=build/python makes `import graspq` work without installing.
set(GRASPQ_PYTHON_BUILD_DIR "${PROJECT_BINARY_DIR}/python")
set(GRASPQ_PYTHON_PACKAGE_FILES __init__.py __init__.pyi quality.py quality.pyi py.typed)

# NO_EXTRAS: no LTO (link-time cost on a 2-core machine; the hot paths are in the static libraries).
pybind11_add_module(graspq_python MODULE NO_EXTRAS
  src/module.cc
  src/convert.cc
  src/quality.cc
  src/io.cc
  src/kinematics.cc
  src/objects.cc
  src/planner.cc
  src/rank.cc
)
set_target_properties(graspq_python PROPERTIES
  OUTPUT_NAME _graspq
  LIBRARY_OUTPUT_DIRECTORY "${GRASPQ_PYTHON_BUILD_DIR}/graspq")
target_include_directories(graspq_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# graspq_app: the CLI's plan request and plan document (apps/commands/plan_request.h, apps/io/plan_json.h) and
# `graspq rank` (apps/commands/rank.h), so graspq.plan / graspq.rank write the CLI's documents.
target_link_libraries(graspq_python PRIVATE graspq::quality graspq::kinematics graspq::objects graspq_app_io graspq_app)
graspq_warnings(graspq_python)

foreach(f ${GRASPQ_PYTHON_PACKAGE_FILES})
  configure_file(graspq/${f} "${GRASPQ_PYTHON_BUILD_DIR}/graspq/${f}" COPYONLY)
endforeach()

# `cmake --install build --component python --prefix P` puts the package into
# P/lib/python3.11/dist-packages/graspq (Debian: on sys.path for P = /usr/local; else PYTHONPATH).
set(GRASPQ_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages" CACHE PATH
    "Install directory of the graspq Python package, relative to the prefix")
install(TARGETS graspq_python LIBRARY DESTINATION "${GRASPQ_PYTHON_INSTALL_DIR}/graspq" COMPONENT python)
foreach(f ${GRASPQ_PYTHON_PACKAGE_FILES})
  install(FILES graspq/${f} DESTINATION "${GRASPQ_PYTHON_INSTALL_DIR}/graspq" COMPONENT python)
endforeach()
