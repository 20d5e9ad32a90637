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

MjModelPtr MjcfCompiler::Compile(const MjcfDocument& doc) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return CompileMjcf(doc);
}

namespace {

// Names of MuJoCo 2.2's warnings (mjtWarning, mjdata.h), in enum order.
const char* const kWarningNames[] = {"mjWARN_INERTIA",  "mjWARN_CONTACTFULL", "mjWARN_CNSTRFULL",
                                     "mjWARN_VGEOMFULL", "mjWARN_BADQPOS",     "mjWARN_BADQVEL",
                                     "mjWARN_BADQACC",   "mjWARN_BADCTRL"};
static_assert(sizeof(kWarningNames) / sizeof(kWarningNames[0]) == mjNWARNING,
              "MuJoCo's warning list changed: update kWarningNames");

std::string NameOf(const mjModel* m, int type, int id) {
  const char* name = mj_id2name(m, type, id);
  return name == nullptr ? std::string() : std::string(name);
}

bool IsHingeOrSlide(const mjModel* m, int j) {
  return m->jnt_type[j] == mjJNT_HINGE || m->jnt_type[j] == mjJNT_SLIDE;
}

int IdOf(const mjModel* m, int type, const std::string& name, const char* what) {
  const int id = mj_name2id(m, type, name.c_str());
  GRASPQ_DEMAND(id >= 0, "MuJoCo model has no ", what, " named '", name, "'");
  return id;
}

}  // namespace

MujocoSim::MujocoSim(MjModelPtr model) : model_(std::move(model)) {
  GRASPQ_DEMAND(model_ != nullptr, "MujocoSim: null model");
  data_ = MakeData(*model_);
  mj_forward(model_.get(), data_.get());
}
MujocoSim::~MujocoSim() = default;
MujocoSim::MujocoSim(MujocoSim&&) noexcept = default;
MujocoSim& MujocoSim::operator=(MujocoSim&&) noexcept = default;

int MujocoSim::BodyId(const std::string& name) const {
  return IdOf(model_.get(), mjOBJ_BODY, name, "body");
}
int MujocoSim::JointId(const std::string& name) const {
  return IdOf(model_.get(), mjOBJ_JOINT, name, "joint");
}

void MujocoSim::SetJointPosition(int joint, double value) {
  GRASPQ_DEMAND(joint >= 0 && joint < model_->njnt && IsHingeOrSlide(model_.get(), joint),
                "SetJointPosition: not a hinge or slide joint: ", joint);
  data_->qpos[model_->jnt_qposadr[joint]] = value;
}

void MujocoSim::Forward() { mj_forward(model_.get(), data_.get()); }

int MujocoSim::nu() const { return model_->nu; }

std::vector<std::string> MujocoSim::ActuatorNames() const {
  std::vector<std::string> names;
  for (int i = 0; i < model_->nu; ++i) names.push_back(NameOf(model_.get(), mjOBJ_ACTUATOR, i));
  return names;
}

void MujocoSim::SetControls(const Eigen::VectorXd& ctrl) {
  GRASPQ_DEMAND(ctrl.size() == model_->nu, "SetControls: expected ", model_->nu, " values, got ",
                ctrl.size());
  for (int i = 0; i < model_->nu; ++i) data_->ctrl[i] = ctrl[i];
}

void MujocoSim::SetGravity(const Eigen::Vector3d& g_W) {
  for (int k = 0; k < 3; ++k) model_->opt.gravity[k] = g_W[k];
}

void MujocoSim::SetExternalForce(int body, const Eigen::Vector3d& f_W) {
  GRASPQ_DEMAND(body >= 0 && body < model_->nbody, "SetExternalForce: bad body ", body);
  mju_zero(data_->xfrc_applied, 6 * model_->nbody);
  for (int k = 0; k < 3; ++k) data_->xfrc_applied[6 * body + k] = f_W[k];
}

void MujocoSim::SetBodyCollisions(int body, bool enabled) {
  GRASPQ_DEMAND(body >= 0 && body < model_->nbody, "SetBodyCollisions: bad body ", body);
  const int first = model_->body_geomadr[body];
  for (int g = first; first >= 0 && g < first + model_->body_geomnum[body]; ++g) {
    model_->geom_contype[g] = enabled ? 1 : 0;
    model_->geom_conaffinity[g] = enabled ? 1 : 0;
  }
}

void MujocoSim::SetJointSpring(int joint, double stiffness, double reference) {
  GRASPQ_DEMAND(joint >= 0 && joint < model_->njnt, "SetJointSpring: bad joint ", joint);
  GRASPQ_DEMAND(model_->jnt_type[joint] == mjJNT_HINGE || model_->jnt_type[joint] == mjJNT_SLIDE,
                "SetJointSpring: joint ", joint, " is not a hinge or slide");
  model_->jnt_stiffness[joint] = stiffness;
  model_->qpos_spring[model_->jnt_qposadr[joint]] = reference;
}

void MujocoSim::Step(long n) {
  for (long i = 0; i < n; ++i) mj_step(model_.get(), data_.get());
  steps_ += n;
}

Eigen::Isometry3d MujocoSim::BodyPose(int body) const {
  GRASPQ_DEMAND(body >= 0 && body < model_->nbody, "BodyPose: bad body ", body);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    X.translation()[r] = data_->xpos[3 * body + r];
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = data_->xmat[9 * body + 3 * r + c];
  }
  return X;
}

Eigen::Vector3d MujocoSim::BodyCenterOfMass(int body) const {
  GRASPQ_DEMAND(body >= 0 && body < model_->nbody, "BodyCenterOfMass: bad body ", body);
  return Eigen::Vector3d(data_->xipos[3 * body], data_->xipos[3 * body + 1],
                         data_->xipos[3 * body + 2]);
}

double MujocoSim::BodyMass(int body) const {
  GRASPQ_DEMAND(body >= 0 && body < model_->nbody, "BodyMass: bad body ", body);
  return model_->body_mass[body];
}

std::vector<SimContact> MujocoSim::Contacts() const {
  std::vector<SimContact> out;
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    SimContact s;
    s.geom1 = NameOf(model_.get(), mjOBJ_GEOM, c.geom1);
    s.geom2 = NameOf(model_.get(), mjOBJ_GEOM, c.geom2);
    s.body1 = NameOf(model_.get(), mjOBJ_BODY, model_->geom_bodyid[c.geom1]);
    s.body2 = NameOf(model_.get(), mjOBJ_BODY, model_->geom_bodyid[c.geom2]);
    s.p_W = Eigen::Vector3d(c.pos[0], c.pos[1], c.pos[2]);
    s.n_W = Eigen::Vector3d(c.frame[0], c.frame[1], c.frame[2]);
    s.distance = c.dist;
    mjtNum f[6];
    mj_contactForce(model_.get(), data_.get(), i, f);
    s.normal_force = f[0];
    // The contact frame's rows are (normal, tangent 1, tangent 2) in world.
    for (int k = 0; k < 3; ++k) s.f_W[k] = c.frame[k] * f[0] + c.frame[3 + k] * f[1] + c.frame[6 + k] * f[2];
    out.push_back(s);
  }
  return out;
}

Eigen::VectorXd MujocoSim::ActuatorForces() const {
  Eigen::VectorXd f(model_->nu);
  for (int i = 0; i < model_->nu; ++i) f[i] = data_->actuator_force[i];
  return f;
}

std::vector<std::pair<std::string, double>> MujocoSim::JointActuatorForces() const {
  std::vector<std::pair<std::string, double>> out;
  for (int j = 0; j < model_->njnt; ++j) {
    if (!IsHingeOrSlide(model_.get(), j)) continue;
    out.emplace_back(NameOf(model_.get(), mjOBJ_JOINT, j), data_->qfrc_actuator[model_->jnt_dofadr[j]]);
  }
  return out;
}

std::vector<std::pair<std::string, double>> MujocoSim::JointPositions() const {
  std::vector<std::pair<std::string, double>> out;
  for (int j = 0; j < model_->njnt; ++j) {
    if (!IsHingeOrSlide(model_.get(), j)) continue;
    out.emplace_back(NameOf(model_.get(), mjOBJ_JOINT, j), data_->qpos[model_->jnt_qposadr[j]]);
  }
  return out;
}

std::vector<std::string> MujocoSim::Warnings() const {
  std::vector<std::string> out;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (data_->warning[i].number > 0)
      out.push_back(std::string(kWarningNames[i]) + " (" + std::to_string(data_->warning[i].number) + ")");
  }
  return out;
}

double MujocoSim::time() const { return data_->time; }
double MujocoSim::timestep() const { return model_->opt.timestep; }

MjDataPtr MujocoSim::Save() const {
  mjData* copy = mj_copyData(nullptr, model_.get(), data_.get());
  GRASPQ_DEMAND(copy != nullptr, "mj_copyData failed");
  return MjDataPtr(copy);
}

void MujocoSim::Restore(const MjDataPtr& state) {
  GRASPQ_DEMAND(state != nullptr, "MujocoSim::Restore: null state");
  mj_copyData(data_.get(), model_.get(), state.get());
}

MjDataPtr MakeData(const mjModel_& model) {
  mjData* data = mj_makeData(&model);
  GRASPQ_DEMAND(data != nullptr, "mj_makeData failed");
  return MjDataPtr(data);
}

std::string MujocoVersion() { return mj_versionString(); }

}  // namespace graspq::simulation
