#include "oril_sim_bridge/mujoco_model.h"

#include <array>
#include <cstring>
#include <mutex>

namespace oril_sim_bridge {
namespace {

constexpr int kErrorBufferSize = 1024;

struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

// MuJoCo's error callback: it must not return (MuJoCo exits after it).
void ThrowMujocoError(const char* message) {
  throw SimulationError(std::string("MuJoCo error: ") + message);
}

}  // namespace

void InstallMujocoErrorHandler() {
  static std::once_flag installed;
  std::call_once(installed, [] { mju_user_error = &ThrowMujocoError; });
}

MujocoModel::MujocoModel(mjModel* model)
    : model_(model), data_(mj_makeData(model)) {
  if (!data_) throw ModelLoadError("MuJoCo could not allocate mjData");
}

MujocoModel MujocoModel::FromFile(const std::string& path) {
  std::array<char, kErrorBufferSize> error{};
  mjModel* model = mj_loadXML(path.c_str(), nullptr, error.data(),
                              static_cast<int>(error.size()));
  if (!model) {
    throw ModelLoadError("cannot load MJCF '" + path + "': " + error.data());
  }
  return MujocoModel(model);
}

MujocoModel MujocoModel::FromXmlString(const std::string& xml,
                                       const std::string& name) {
  // mjVFS holds thousands of file slots: keep it off the stack.
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(),
                          static_cast<int>(xml.size())) != 0) {
    throw ModelLoadError("cannot stage MJCF '" + name + "' in MuJoCo's VFS");
  }
  const int index = mj_findFileVFS(vfs.get(), name.c_str());
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());

  std::array<char, kErrorBufferSize> error{};
  mjModel* model = mj_loadXML(name.c_str(), vfs.get(), error.data(),
                              static_cast<int>(error.size()));
  if (!model) {
    throw ModelLoadError("cannot load MJCF '" + name + "': " + error.data());
  }
  return MujocoModel(model);
}

int MujocoModel::Id(mjtObj type, const std::string& name) const {
  const int id = mj_name2id(model_.get(), type, name.c_str());
  if (id < 0) {
    throw std::out_of_range("model has no " + std::string(mju_type2Str(type)) +
                            " named '" + name + "'");
  }
  return id;
}

}  // namespace oril_sim_bridge
