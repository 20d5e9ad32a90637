# graspq::scene — glTF scenes of hands, objects and grasps, and the self-contained HTML viewer page (no
# GUI code here). tinygltf (Debian libtinygltf-dev, a shared library) is used only in src/gltf.cc.
#
# The viewer (viewer/: three.js from npm, pinned by viewer/package-lock.json, installed by `npm ci` in
# scripts/install-deps.sh) is bundled by viewer/build.mjs (esbuild) into one page template that is
# compiled into this library (viewer_page_data.cc), so graspq needs no asset files at run time. Without
# viewer/node_modules, HTML output is unavailable (ViewerAvailable() false) and .glb still works.
set(GRASPQ_VIEWER_SRC "${PROJECT_SOURCE_DIR}/viewer")
find_program(GRASPQ_NODE NAMES node nodejs)
if(GRASPQ_NODE AND EXISTS "${GRASPQ_VIEWER_SRC}/node_modules/three/package.json"
   AND EXISTS "${GRASPQ_VIEWER_SRC}/node_modules/esbuild/package.json")
  set(GRASPQ_VIEWER ON CACHE INTERNAL "")
  set(_page "${CMAKE_CURRENT_BINARY_DIR}/viewer_page_data.cc")
  add_custom_command(OUTPUT "${_page}"
    COMMAND "${GRASPQ_NODE}" "${GRASPQ_VIEWER_SRC}/build.mjs" "${_page}"
    DEPENDS "${GRASPQ_VIEWER_SRC}/build.mjs" "${GRASPQ_VIEWER_SRC}/src/viewer.js" "${GRASPQ_VIEWER_SRC}/src/page.html"
            "${GRASPQ_VIEWER_SRC}/package-lock.json" "${GRASPQ_VIEWER_SRC}/node_modules/three/package.json"
    WORKING_DIRECTORY "${GRASPQ_VIEWER_SRC}"
    COMMENT "Bundling the graspq viewer (three.js) into the page template"
    VERBATIM)
else()
  set(GRASPQ_VIEWER OFF CACHE INTERNAL "")
  message(WARNING "graspq: viewer/node_modules not installed (run scripts/install-deps.sh): "
                  "`graspq view --out X.html` will be unavailable; .glb output works")
  set(_page "${CMAKE_CURRENT_SOURCE_DIR}/src/viewer_page_none.cc")
endif()

graspq_add_library(scene
  SOURCES
    src/scene.cc
    src/tessellate.cc
    src/grasp_scene.cc
    src/gltf.cc
    src/viewer_page.cc
    "${_page}"
  PUBLIC_DEPS graspq::kinematics graspq::objects nlohmann_json::nlohmann_json
  PRIVATE_DEPS TinyGLTF::TinyGLTF)
