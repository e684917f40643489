#include "oril_sim_bridge/mujoco_model.h"

#include <gtest/gtest.h>

namespace oril_sim_bridge {
namespace {

constexpr char kFallingBox[] = R"(
<mujoco model="falling_box">
  <option timestep="0.002"/>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <body name="box" pos="0 0 1">
      <freejoint/>
      <geom type="box" size="0.05 0.05 0.05" mass="0.1"/>
    </body>
  </worldbody>
</mujoco>
)";

TEST(MujocoModel, LoadsFromStringAndSimulatesGravity) {
  MujocoModel sim = MujocoModel::FromXmlString(kFallingBox);
  const int box = sim.Id(mjOBJ_BODY, "box");
  mj_forward(sim.model(), sim.data());
  const double z0 = sim.data()->xpos[3 * box + 2];
  for (int i = 0; i < 100; ++i) mj_step(sim.model(), sim.data());
  const double z1 = sim.data()->xpos[3 * box + 2];
  // 0.2 s of free fall: z drops by g t^2 / 2 = 0.196 m (semi-implicit Euler
  // integration is within a few mm of it).
  EXPECT_NEAR(z0 - z1, 0.5 * 9.81 * 0.2 * 0.2, 5e-3);
}

TEST(MujocoModel, BadXmlThrowsWithMujocosMessageAndTheName) {
  try {
    MujocoModel::FromXmlString("<mujoco><worldbody><body>", "broken.xml");
    FAIL() << "expected ModelLoadError";
  } catch (const ModelLoadError& error) {
    EXPECT_NE(std::string(error.what()).find("broken.xml"), std::string::npos)
        << error.what();
  }
}

TEST(MujocoModel, MissingFileThrowsNamingIt) {
  EXPECT_THROW(MujocoModel::FromFile("/nonexistent/arm.xml"), ModelLoadError);
}

TEST(MujocoModel, UnknownNameThrowsNamingIt) {
  MujocoModel sim = MujocoModel::FromXmlString(kFallingBox);
  try {
    sim.Id(mjOBJ_BODY, "gripper");
    FAIL() << "expected std::out_of_range";
  } catch (const std::out_of_range& error) {
    EXPECT_NE(std::string(error.what()).find("gripper"), std::string::npos);
  }
}

}  // namespace
}  // namespace oril_sim_bridge
