// The dataset manifest (graspq/dataset/manifest.h): JSON, checked field by field against tables of the
// keys each section allows.
#include "graspq/dataset/manifest.h"

#include <glob.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "graspq/common/error.h"

namespace graspq::dataset {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The keys each section allows; anything else is an error naming the key (a typo never silently means the
// default).
const std::set<std::string> kTopKeys = {"graspq_dataset", "name", "seed", "objects", "hands", "planner"};
const std::set<std::string> kObjectKeys = {"path", "glob", "name", "scale", "size", "repair"};
const std::set<std::string> kHandKeys = {"urdf", "sidecar", "name"};
const std::set<std::string> kRepairModes = {"auto", "topology", "wrap", "none"};

struct Context {
  std::string file;
  fs::path dir;
  std::string At(const std::string& where) const { return file + ": " + where; }
};

void CheckKeys(const json& j, const std::set<std::string>& allowed, const Context& c, const std::string& where) {
  GRASPQ_THROW_UNLESS(j.is_object(), c.At(where), ": expected an object, got ", j.dump());
  for (const auto& [key, value] : j.items()) {
    if (allowed.count(key) == 0) {
      std::string list;
      for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
      throw InputError(c.At(where) + ": unknown key '" + key + "' (allowed: " + list + ")");
    }
  }
}

std::string GetString(const json& j, const std::string& key, const Context& c, const std::string& where) {
  const json& v = j.at(key);
  GRASPQ_THROW_UNLESS(v.is_string() && !v.get<std::string>().empty(), c.At(where), ".", key,
                      ": expected a non-empty string, got ", v.dump());
  return v.get<std::string>();
}

double GetPositive(const json& j, const std::string& key, const Context& c, const std::string& where) {
  const json& v = j.at(key);
  GRASPQ_THROW_UNLESS(v.is_number() && v.get<double>() > 0 && std::isfinite(v.get<double>()), c.At(where), ".",
                      key, ": expected a positive number, got ", v.dump());
  return v.get<double>();
}

bool IsRegularFile(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

fs::path Resolve(const Context& c, const std::string& p) {
  const fs::path path(p);
  return path.is_absolute() ? path : c.dir / path;
}

// A job-key part: letters, digits, '.', '-', '_' (anything else becomes '_'), so that a key is a file name.
std::string Sanitise(const std::string& s) {
  std::string out = s;
  for (char& ch : out) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '.' ||
                    ch == '-' || ch == '_';
    if (!ok) ch = '_';
  }
  return out;
}

std::vector<std::string> Glob(const fs::path& pattern) {
  glob_t g{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
  std::vector<std::string> out;
  if (rc == 0) {
    for (std::size_t i = 0; i < g.gl_pathc; ++i) out.emplace_back(g.gl_pathv[i]);
  }
  ::globfree(&g);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<ObjectEntry> ParseObject(const json& j, const Context& c, const std::string& where) {
  CheckKeys(j, kObjectKeys, c, where);
  const bool has_path = j.contains("path"), has_glob = j.contains("glob");
  GRASPQ_THROW_UNLESS(has_path != has_glob, c.At(where), ": give exactly one of \"path\" and \"glob\"");
  ObjectEntry base;
  if (j.contains("scale")) base.scale = GetPositive(j, "scale", c, where);
  if (j.contains("size")) base.size = GetPositive(j, "size", c, where);
  if (j.contains("repair")) {
    base.repair = GetString(j, "repair", c, where);
    GRASPQ_THROW_UNLESS(kRepairModes.count(base.repair) != 0, c.At(where), ".repair: expected auto, topology, "
                        "wrap or none, got \"", base.repair, "\"");
  }
  std::vector<ObjectEntry> out;
  if (has_path) {
    ObjectEntry e = base;
    e.path_as_written = GetString(j, "path", c, where);
    e.path = Resolve(c, e.path_as_written).lexically_normal().string();
    GRASPQ_THROW_UNLESS(IsRegularFile(e.path), c.At(where), ".path: no such file '", e.path_as_written,
                        "' (resolved to ", e.path, ")");
    e.name = Sanitise(j.contains("name") ? GetString(j, "name", c, where) : fs::path(e.path).stem().string());
    e.where = where;
    out.push_back(e);
    return out;
  }
  GRASPQ_THROW_UNLESS(!j.contains("name"), c.At(where), ".name: a glob entry takes its names from the file stems");
  const std::string pattern = GetString(j, "glob", c, where);
  for (const std::string& match : Glob(Resolve(c, pattern))) {
    if (!IsRegularFile(match)) continue;
    ObjectEntry e = base;
    e.path = fs::path(match).lexically_normal().string();
    e.path_as_written = fs::path(e.path).lexically_relative(c.dir.lexically_normal()).string();
    e.name = Sanitise(fs::path(e.path).stem().string());
    e.where = where + " (glob match '" + e.path_as_written + "')";
    out.push_back(e);
  }
  GRASPQ_THROW_UNLESS(!out.empty(), c.At(where), ".glob: '", pattern, "' matches no file");
  return out;
}

HandEntry ParseHand(const json& j, const Context& c, const std::string& where) {
  CheckKeys(j, kHandKeys, c, where);
  GRASPQ_THROW_UNLESS(j.contains("urdf"), c.At(where), ": missing key \"urdf\"");
  HandEntry h;
  h.where = where;
  h.urdf_as_written = GetString(j, "urdf", c, where);
  h.urdf = Resolve(c, h.urdf_as_written).lexically_normal().string();
  GRASPQ_THROW_UNLESS(IsRegularFile(h.urdf), c.At(where), ".urdf: no such file '", h.urdf_as_written,
                      "' (resolved to ", h.urdf, ")");
  if (j.contains("sidecar")) {
    h.sidecar_as_written = GetString(j, "sidecar", c, where);
    h.sidecar = Resolve(c, h.sidecar_as_written).lexically_normal().string();
    GRASPQ_THROW_UNLESS(IsRegularFile(h.sidecar), c.At(where), ".sidecar: no such file '", h.sidecar_as_written,
                        "' (resolved to ", h.sidecar, ")");
  }
  h.name = Sanitise(j.contains("name") ? GetString(j, "name", c, where) : fs::path(h.urdf).stem().string());
  return h;
}

// Two entries that would give the same job: the same key part, or the same file with the same loading.
template <typename Entry, typename Identity>
void CheckDistinct(const std::vector<Entry>& entries, const Context& c, const std::string& what, Identity identity) {
  std::map<std::string, const Entry*> by_name, by_identity;
  for (const Entry& e : entries) {
    const auto [it, fresh] = by_name.emplace(e.name, &e);
    GRASPQ_THROW_UNLESS(fresh, c.file, ": duplicate job: ", it->second->where, " and ", e.where, " are both ", what,
                        " '", e.name, "' (give one of them a distinct \"name\")");
    const auto [jt, fresh_identity] = by_identity.emplace(identity(e), &e);
    GRASPQ_THROW_UNLESS(fresh_identity, c.file, ": duplicate job: ", jt->second->where, " and ", e.where,
                        " are the same ", what, " (", identity(e), ")");
  }
}

}  // namespace

Manifest ParseManifestText(const std::string& text, const std::string& file) {
  Context c{file, fs::absolute(fs::path(file)).parent_path()};
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(file + ": not valid JSON: " + e.what());
  }
  CheckKeys(doc, kTopKeys, c, "manifest");
  for (const char* key : {"graspq_dataset", "seed", "objects", "hands"}) {
    GRASPQ_THROW_UNLESS(doc.contains(key), c.At("manifest"), ": missing key \"", key, "\"");
  }
  GRASPQ_THROW_UNLESS(doc["graspq_dataset"] == kManifestVersion, c.At("graspq_dataset"), ": expected ",
                      kManifestVersion, " (the manifest format version), got ", doc["graspq_dataset"].dump());
  GRASPQ_THROW_UNLESS(doc["seed"].is_number_unsigned(), c.At("seed"), ": expected a non-negative integer, got ",
                      doc["seed"].dump());
  Manifest m;
  m.file = file;
  m.seed = doc["seed"].get<std::uint64_t>();
  if (doc.contains("name")) m.name = GetString(doc, "name", c, "manifest");
  for (const char* key : {"objects", "hands"}) {
    GRASPQ_THROW_UNLESS(doc[key].is_array() && !doc[key].empty(), c.At(key), ": expected a non-empty array, got ",
                        doc[key].dump());
  }
  for (std::size_t i = 0; i < doc["objects"].size(); ++i) {
    for (ObjectEntry& e : ParseObject(doc["objects"][i], c, "objects[" + std::to_string(i) + "]")) {
      m.objects.push_back(std::move(e));
    }
  }
  for (std::size_t i = 0; i < doc["hands"].size(); ++i) {
    m.hands.push_back(ParseHand(doc["hands"][i], c, "hands[" + std::to_string(i) + "]"));
  }
  CheckDistinct(m.objects, c, "object", [](const ObjectEntry& e) {
    std::ostringstream s;
    s.precision(17);
    s << e.path << " scale " << e.scale << " size " << e.size << " repair " << e.repair;
    return s.str();
  });
  CheckDistinct(m.hands, c, "hand", [](const HandEntry& h) { return h.urdf + " sidecar " + h.sidecar; });
  if (doc.contains("planner")) {
    GRASPQ_THROW_UNLESS(doc["planner"].is_object(), c.At("planner"), ": expected an object, got ",
                        doc["planner"].dump());
    m.planner_json = doc["planner"].dump();  // nlohmann's objects are sorted: canonical
  }
  return m;
}

Manifest ParseManifest(const std::string& path) {
  std::ifstream in(path);
  GRASPQ_THROW_UNLESS(in.good() && IsRegularFile(path), path, ": cannot read the manifest (no such file?)");
  std::stringstream text;
  text << in.rdbuf();
  return ParseManifestText(text.str(), path);
}

}  // namespace graspq::dataset
