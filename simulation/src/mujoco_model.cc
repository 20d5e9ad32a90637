// The one translation unit that includes MuJoCo: compiles MJCF text through an in-memory VFS.
#include "graspq/simulation/mujoco_model.h"

#include <mujoco/mujoco.h>

#include <cstring>
#include <regex>

#include "graspq/common/error.h"

namespace graspq::simulation {
namespace {

// MuJoCo's compiler messages end with "Element name 'N', id I, line L" (parser) or
// "Object name = N, id = I, line = L, column = C" (compiler): the generated line, if any.
int ReportedLine(const std::string& message) {
  const std::regex kLine(R"(line\s*=?\s*(\d+))");
  std::smatch m;
  if (!std::regex_search(message, m, kLine)) return -1;
  return std::stoi(m[1].str());
}

// Owns an mjVFS (about 2 MB of fixed arrays: on the heap) and the buffers MuJoCo allocated in it.
struct Vfs {
  Vfs() : vfs(new mjVFS) { mj_defaultVFS(vfs.get()); }
  ~Vfs() { mj_deleteVFS(vfs.get()); }
  Vfs(const Vfs&) = delete;
  Vfs& operator=(const Vfs&) = delete;
  std::unique_ptr<mjVFS> vfs;
};

}  // namespace

void MjModelDeleter::operator()(mjModel_* m) const { mj_deleteModel(m); }
void MjDataDeleter::operator()(mjData_* d) const { mj_deleteData(d); }

MjModelPtr CompileMjcf(const MjcfDocument& doc) {
  const char* const kName = "graspq_hand.xml";
  GRASPQ_DEMAND(doc.xml.size() < static_cast<size_t>(2'000'000'000),
                "MJCF text too large for MuJoCo's VFS");
  Vfs files;
  const int size = static_cast<int>(doc.xml.size());
  GRASPQ_DEMAND(mj_makeEmptyFileVFS(files.vfs.get(), kName, size) == 0, "MuJoCo VFS: cannot add ",
                kName);
  const int index = mj_findFileVFS(files.vfs.get(), kName);
  GRASPQ_DEMAND(index >= 0, "MuJoCo VFS: ", kName, " not found after adding it");
  std::memcpy(files.vfs->filedata[index], doc.xml.data(), doc.xml.size());
  char error[2048] = "";
  mjModel* model = mj_loadXML(kName, files.vfs.get(), error, sizeof(error));
  if (model == nullptr) {
    const std::string message = error;
    const int line = ReportedLine(message);
    const std::string origin = doc.OriginOfLine(line);
    GRASPQ_THROW_UNLESS(
        false, "MuJoCo ", mj_versionString(), " could not compile the MJCF of hand '",
        doc.hand_name, "': ", message,
        origin.empty() ? std::string()
                       : "; generated element at line " + std::to_string(line) + ": " + origin);
  }
  return MjModelPtr(model);
}

MjDataPtr MakeData(const mjModel_& model) {
  mjData* data = mj_makeData(&model);
  GRASPQ_DEMAND(data != nullptr, "mj_makeData failed");
  return MjDataPtr(data);
}

std::string MujocoVersion() { return mj_versionString(); }

}  // namespace graspq::simulation
