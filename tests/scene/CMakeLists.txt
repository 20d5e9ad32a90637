# Tests of graspq::scene (one file per header under test; glb_check.h validates .glb bytes independently).
graspq_add_test(scene_tessellate_test SOURCES tessellate_test.cc LIBS graspq::scene)
graspq_add_test(scene_gltf_test SOURCES gltf_test.cc LIBS graspq::scene TinyGLTF::TinyGLTF)
# The Khronos glTF-Validator (npm gltf-validator, viewer/package-lock.json) runs offline under node.
if(GRASPQ_NODE AND EXISTS "${PROJECT_SOURCE_DIR}/viewer/node_modules/gltf-validator/package.json")
  target_compile_definitions(scene_gltf_test PRIVATE GRASPQ_NODE="${GRASPQ_NODE}"
    GRASPQ_GLTF_VALIDATE="${PROJECT_SOURCE_DIR}/viewer/validate-glb.mjs")
endif()

# The viewer page in a real browser (headless Chromium, WebGL through SwiftShader). Release builds only:
# Chromium is not built with the sanitizers, so these tests are not registered when GRASPQ_SANITIZE is
# on; nor without the viewer (viewer/node_modules) or without chromium.
find_program(GRASPQ_CHROMIUM NAMES chromium chromium-browser)
find_package(PNG)
if(NOT GRASPQ_SANITIZE AND GRASPQ_VIEWER AND GRASPQ_CHROMIUM AND PNG_FOUND)
  graspq_add_test(scene_viewer_browser_test SOURCES viewer_browser_test.cc LIBS graspq::scene PNG::PNG)
  target_compile_definitions(scene_viewer_browser_test PRIVATE GRASPQ_CHROMIUM="${GRASPQ_CHROMIUM}")
  add_dependencies(scene_viewer_browser_test graspq_cli)
else()
  message(STATUS "graspq: browser tests of the viewer not registered (sanitizer build, no viewer, chromium or libpng)")
endif()
graspq_add_test(scene_viewer_page_test SOURCES viewer_page_test.cc LIBS graspq::scene)
