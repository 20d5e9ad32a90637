#include "graspq/experiments/object_spec.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "graspq/common/error.h"
#include "graspq/objects/primitives.h"

namespace graspq::experiments {
namespace {

const char* const kUsage =
    "sphere:R, box:XxYxZ, cylinder:RxH, capsule:RxL (metres), mug, bottle, banana, or a mesh file";

std::string Kind(const std::string& spec) { return spec.substr(0, spec.find(':')); }

std::vector<double> Sizes(const std::string& spec, const std::string& what) {
  const auto colon = spec.find(':');
  const std::string params = colon == std::string::npos ? "" : spec.substr(colon + 1);
  std::vector<double> v;
  std::istringstream in(params);
  std::string token;
  while (std::getline(in, token, 'x')) {
    size_t used = 0;
    double x = 0;
    try {
      x = std::stod(token, &used);
    } catch (const std::logic_error&) {
      used = 0;
    }
    GRASPQ_THROW_UNLESS(used == token.size() && !token.empty() && std::isfinite(x) && x > 0, what, " '", spec,
                        "': '", token, "' is not a positive size in metres (sizes are separated by 'x')");
    v.push_back(x);
  }
  return v;
}

bool IsMeshExtension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".obj" || ext == ".stl" || ext == ".off" || ext == ".ply";
}

}  // namespace

bool IsGeneratedObjectSpec(const std::string& spec) {
  const std::string k = Kind(spec);
  if (spec.find(':') != std::string::npos) return k == "sphere" || k == "box" || k == "cylinder" || k == "capsule";
  return spec == "mug" || spec == "bottle" || spec == "banana";
}

objects::ObjectModel LoadObjectSpec(const std::string& spec, double scale, const std::string& what) {
  objects::LoadOptions options;
  options.scale = scale;
  return LoadObjectSpec(spec, options, what);
}

objects::ObjectModel LoadObjectSpec(const std::string& spec, const objects::LoadOptions& options,
                                    const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(spec, ec) && IsGeneratedObjectSpec(spec)) {
    const std::string k = Kind(spec);
    if (spec == "mug") return objects::MakeMug();
    if (spec == "bottle") return objects::MakeBottle();
    if (spec == "banana") return objects::MakeBanana();
    const std::vector<double> v = Sizes(spec, what);
    const size_t want = k == "sphere" ? 1 : k == "box" ? 3 : 2;
    GRASPQ_THROW_UNLESS(v.size() == want, what, " '", spec, "': ", k, " needs ", want, " size(s); expected ", kUsage);
    if (k == "sphere") return objects::MakeSphere(v[0]);
    if (k == "box") return objects::MakeBox({v[0], v[1], v[2]});
    if (k == "cylinder") return objects::MakeCylinder(v[0], v[1]);
    return objects::MakeCapsule(v[0], v[1]);
  }
  GRASPQ_THROW_UNLESS(std::filesystem::is_regular_file(spec, ec), what, " '", spec,
                      "' is neither a mesh file nor a generated object (", kUsage, ")");
  return objects::LoadObject(spec, options);
}

std::vector<std::string> ExpandObjectList(const std::string& dir_or_list, const std::string& what) {
  std::error_code ec;
  std::vector<std::string> out;
  if (std::filesystem::is_directory(dir_or_list, ec)) {
    for (const auto& e : std::filesystem::directory_iterator(dir_or_list, ec)) {
      if (e.is_regular_file() && IsMeshExtension(e.path())) out.push_back(e.path().string());
    }
    std::sort(out.begin(), out.end());
    GRASPQ_THROW_UNLESS(!out.empty(), what, " '", dir_or_list, "': directory holds no mesh file (.obj .stl .off .ply)");
    return out;
  }
  std::istringstream in(dir_or_list);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  GRASPQ_THROW_UNLESS(!out.empty(), what, ": no objects given");
  return out;
}

std::string ObjectLabel(const std::string& spec) {
  if (IsGeneratedObjectSpec(spec)) return spec;
  return std::filesystem::path(spec).stem().string();
}

}  // namespace graspq::experiments
