#pragma once
/// \file
/// The self-contained HTML viewer page: viewer/ (three.js from npm, bundled by esbuild at build time by
/// viewer/build.mjs) is compiled into the library as one page template, so the graspq binary needs no
/// asset files at run time, from the build tree or after install. The page embeds the .glb (base64) and
/// opens offline from file:// (no network: its Content-Security-Policy allows only its own script).
///
/// Escaping: the title is HTML-escaped; the JSON data block has '<', '>' and '&' written as \u003c,
/// \u003e, \u0026 so that no text from an input file can end the script element; the viewer shows text
/// through textContent only.

#include <string>

#include <nlohmann/json.hpp>

namespace graspq::scene {

/// True if this build embeds the viewer (viewer/node_modules was installed, scripts/install-deps.sh).
bool ViewerAvailable();

/// The three.js version bundled into the viewer ("" if none).
std::string ViewerThreeVersion();

/// What the page shows besides the scene.
struct ViewerPageInput {
  std::string title = "graspq";  ///< Page title and panel heading (escaped).
  std::string source;            ///< Where the scene came from (e.g. the result file), shown under it.
  int initial_grasp = 0;         ///< Grasp (glTF scene) shown first.
};

/// The HTML page for the .glb bytes `glb` (scene/gltf.h). Throws InputError if the viewer is not built
/// in (ViewerAvailable() false), naming what to run.
std::string ViewerPage(const std::string& glb, const ViewerPageInput& input);

/// `text` with &, <, >, " and ' replaced by HTML character references.
std::string HtmlEscape(const std::string& text);

/// JSON text safe inside an HTML <script> element: '<', '>' and '&' as \u escapes.
std::string JsonForScript(const nlohmann::json& value);

/// Standard base64 (RFC 4648, with padding).
std::string Base64(const std::string& bytes);

}  // namespace graspq::scene
