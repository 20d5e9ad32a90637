#include "io/reproducer.h"

#include <filesystem>
#include <fstream>

#include "graspq/common/error.h"

namespace graspq::app {

std::string WriteReproducerFile(const nlohmann::json& doc, const std::string& dir, const std::string& file_name) {
  try {
    std::filesystem::create_directories(dir);
    const std::string path = (std::filesystem::path(dir) / file_name).string();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << doc.dump(2) << "\n";
    out.flush();
    return out.good() ? path : std::string();
  } catch (const std::exception&) {
    return std::string();
  }
}

void InjectFailureIfContacts(int n, std::size_t contacts) {
  if (n >= 0 && contacts == static_cast<std::size_t>(n)) {
    throw InternalError("injected failure: a grasp with " + std::to_string(n) + " contacts (--test-fail-contacts)");
  }
}

}  // namespace graspq::app
