// Owns a compiled MuJoCo model and its simulation data, loaded from an MJCF
// file or an in-memory MJCF string. Load errors become exceptions carrying
// MuJoCo's own message and the file name. ROS-free.
#ifndef ORIL_SIM_BRIDGE_MUJOCO_MODEL_H_
#define ORIL_SIM_BRIDGE_MUJOCO_MODEL_H_

#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace oril_sim_bridge {

// Thrown when MuJoCo cannot parse or compile a model.
class ModelLoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Thrown when MuJoCo reports an internal error (mju_error) or the state
// diverges (bad acceleration, NaN). The episode is lost; the next Reset
// restores a valid state, so a node that catches it stays alive.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Makes MuJoCo's fatal errors throw SimulationError instead of ending the
// process (MuJoCo's default handler calls exit). Idempotent, process-wide.
void InstallMujocoErrorHandler();

class MujocoModel {
 public:
  // Parses and compiles an MJCF file.
  static MujocoModel FromFile(const std::string& path);
  // Parses and compiles MJCF held in memory; `name` appears in errors.
  static MujocoModel FromXmlString(const std::string& xml,
                                   const std::string& name = "model.xml");

  const mjModel* model() const { return model_.get(); }
  mjModel* model() { return model_.get(); }
  const mjData* data() const { return data_.get(); }
  mjData* data() { return data_.get(); }

  // Index of a named object, or throws std::out_of_range naming it.
  int Id(mjtObj type, const std::string& name) const;

 private:
  struct ModelDeleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  struct DataDeleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };

  explicit MujocoModel(mjModel* model);

  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
};

}  // namespace oril_sim_bridge

#endif  // ORIL_SIM_BRIDGE_MUJOCO_MODEL_H_
