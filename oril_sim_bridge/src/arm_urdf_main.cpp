// Prints the URDF of the simulated arm (see arm_urdf.h), for
// robot_description:
//   rosrun oril_sim_bridge arm_urdf [--frame-prefix=robot_1] > jaco_sim.urdf
#include <iostream>
#include <string>

#include "oril_sim_bridge/arm_urdf.h"
#include "oril_sim_bridge/mujoco_model.h"
#include "oril_sim_bridge/scene.h"

int main(int argc, char** argv) {
  std::string prefix;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const std::string flag = "--frame-prefix=";
    if (arg.rfind(flag, 0) == 0) {
      prefix = arg.substr(flag.size());
    } else if (arg == "--frame-prefix" && i + 1 < argc) {
      prefix = argv[++i];
    } else {
      std::cerr << "usage: arm_urdf [--frame-prefix=<robot id>]\n"
                   "unknown argument: "
                << arg << "\n";
      return 2;
    }
  }
  try {
    namespace sim = oril_sim_bridge;
    // The arm is the same in every task's scene.
    const sim::MujocoModel scene = sim::MujocoModel::FromXmlString(
        sim::BuildSceneXml(sim::Task::kReach), "reach scene");
    std::cout << sim::ArmUrdf(scene.model(), prefix);
  } catch (const std::exception& error) {
    std::cerr << "arm_urdf: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
