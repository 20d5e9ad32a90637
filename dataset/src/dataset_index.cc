// DIR/dataset.json (graspq/dataset/dataset_index.h).
#include "graspq/dataset/dataset_index.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "graspq/common/error.h"

namespace graspq::dataset {

std::string IndexPath(const std::string& out_dir) { return (std::filesystem::path(out_dir) / "dataset.json").string(); }

DatasetIndex MakeIndex(const Manifest& m, const std::vector<Job>& jobs) {
  DatasetIndex index;
  index.manifest_id = ManifestId(m, jobs);
  index.manifest_file = m.file;
  index.name = m.name;
  index.seed = m.seed;
  index.planner_json = m.planner_json;
  for (const Job& j : jobs) {
    index.jobs.push_back({j.index, j.key, j.seed, m.objects[j.object].path_as_written, m.hands[j.hand].urdf_as_written});
  }
  return index;
}

std::string IndexToJson(const DatasetIndex& index) {
  nlohmann::json j;
  j["format"] = "graspq-dataset-index";
  j["version"] = 1;
  j["manifest_id"] = index.manifest_id;
  j["manifest_file"] = index.manifest_file;
  j["name"] = index.name;
  j["seed"] = index.seed;
  j["planner"] = nlohmann::json::parse(index.planner_json);
  j["jobs"] = nlohmann::json::array();
  for (const IndexedJob& job : index.jobs) {
    j["jobs"].push_back(
        {{"index", job.index}, {"key", job.key}, {"seed", job.seed}, {"object", job.object}, {"hand", job.hand}});
  }
  return j.dump(2) + "\n";
}

DatasetIndex ReadIndex(const std::string& out_dir) {
  const std::string path = IndexPath(out_dir);
  std::ifstream in(path);
  GRASPQ_THROW_UNLESS(in.good(), path, ": missing: '", out_dir,
                      "' is not a dataset directory (run `graspq dataset plan MANIFEST --out ", out_dir, "` first)");
  std::stringstream text;
  text << in.rdbuf();
  try {
    const nlohmann::json j = nlohmann::json::parse(text.str());
    GRASPQ_THROW_UNLESS(j.at("format") == "graspq-dataset-index" && j.at("version") == 1, path,
                        ": not a graspq dataset index of version 1");
    DatasetIndex index;
    index.manifest_id = j.at("manifest_id").get<std::string>();
    index.manifest_file = j.at("manifest_file").get<std::string>();
    index.name = j.at("name").get<std::string>();
    index.seed = j.at("seed").get<std::uint64_t>();
    index.planner_json = j.at("planner").dump();
    for (const auto& job : j.at("jobs")) {
      index.jobs.push_back({job.at("index").get<std::size_t>(), job.at("key").get<std::string>(),
                            job.at("seed").get<std::uint64_t>(), job.at("object").get<std::string>(),
                            job.at("hand").get<std::string>()});
    }
    return index;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": malformed dataset index: " + e.what());
  }
}

}  // namespace graspq::dataset
