// The jobs of a manifest, their seeds and the manifest's identity (graspq/dataset/jobs.h).
#include "graspq/dataset/jobs.h"

#include <cstdio>
#include <map>
#include <sstream>

#include "graspq/common/error.h"

namespace graspq::dataset {
namespace {

std::uint64_t SplitMix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t Fnv1a64(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char ch : text) {
    h ^= ch;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::uint64_t DeriveJobSeed(std::uint64_t dataset_seed, const std::string& key) {
  return SplitMix64(SplitMix64(dataset_seed) ^ Fnv1a64(key));
}

std::vector<Job> ExpandJobs(const Manifest& m) {
  std::vector<Job> jobs;
  std::map<std::string, std::size_t> seen;
  for (std::size_t o = 0; o < m.objects.size(); ++o) {
    for (std::size_t h = 0; h < m.hands.size(); ++h) {
      Job j;
      j.index = jobs.size();
      j.object = o;
      j.hand = h;
      j.key = m.objects[o].name + "__" + m.hands[h].name;
      j.seed = DeriveJobSeed(m.seed, j.key);
      const auto [it, fresh] = seen.emplace(j.key, j.index);
      if (!fresh) {
        const Job& other = jobs[it->second];
        throw InputError(m.file + ": duplicate job '" + j.key + "': " + m.objects[other.object].where + " × " +
                         m.hands[other.hand].where + " and " + m.objects[o].where + " × " + m.hands[h].where +
                         " (rename one of them)");
      }
      jobs.push_back(j);
    }
  }
  return jobs;
}

std::vector<Job> ShardJobs(const std::vector<Job>& jobs, const experiments::ShardSpec& shard) {
  std::vector<Job> out;
  for (const Job& j : jobs) {
    if (shard.Contains(j.index)) out.push_back(j);
  }
  return out;
}

std::string ManifestId(const Manifest& m, const std::vector<Job>& jobs) {
  std::ostringstream s;
  s.precision(17);
  s << "graspq_dataset " << kManifestVersion << "\nseed " << m.seed << "\nplanner " << m.planner_json << "\n";
  for (const Job& j : jobs) {
    const ObjectEntry& o = m.objects[j.object];
    const HandEntry& h = m.hands[j.hand];
    s << j.key << '\t' << o.path_as_written << '\t' << o.scale << '\t' << o.size << '\t' << o.repair << '\t'
      << h.urdf_as_written << '\t' << h.sidecar_as_written << '\n';
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(Fnv1a64(s.str())));
  return hex;
}

}  // namespace graspq::dataset
