// The camera "front" of the scene: its default view, and a view aimed at a
// point with a narrower field (SceneOptions camera_*); its light's shadows;
// the optional camera "side".
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "oril_sim_bridge/mujoco_model.h"
#include "oril_sim_bridge/scene.h"

namespace oril_sim_bridge {
namespace {

TEST(SceneCamera, TheDefaultViewIsUnchanged) {
  const std::string xml = BuildSceneXml(Task::kReach);
  EXPECT_NE(xml.find("<camera name=\"front\" pos=\"0.85 0 0.45\" "
                     "xyaxes=\"0 1 0 -0.681 0 0.732\" fovy=\"45\"/>"),
            std::string::npos);
}

TEST(SceneCamera, AxesLookAtTheTarget) {
  // The default view looks at about (0.366, 0, 0) on the table.
  std::istringstream axes(CameraAxes({0.85, 0.0, 0.45}, {0.366, 0.0, 0.0}));
  double a[6];
  for (double& v : a) axes >> v;
  const double y_norm = std::sqrt(a[3] * a[3] + a[4] * a[4] + a[5] * a[5]);
  const double expected[6] = {0, 1, 0, -0.681, 0, 0.732};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], expected[i], 1e-3) << i;
  for (int i = 3; i < 6; ++i) {
    EXPECT_NEAR(a[i] / y_norm, expected[i], 5e-3) << i;
  }
  EXPECT_THROW(CameraAxes({0, 0, 1}, {0, 0, 0}), std::invalid_argument);
}

TEST(SceneCamera, AnAimedNarrowViewCompilesAndPointsThere) {
  SceneOptions options;
  options.camera_fovy = 20.0;
  options.camera_target_x = 0.45;
  options.camera_target_y = 0.0;
  options.camera_target_z = 0.1;
  MujocoModel model =
      MujocoModel::FromXmlString(BuildSceneXml(Task::kReach, options));
  const int cam = mj_name2id(model.model(), mjOBJ_CAMERA, "front");
  ASSERT_GE(cam, 0);
  EXPECT_DOUBLE_EQ(model.model()->cam_fovy[cam], 20.0);
  // The camera looks along its -z axis: towards the target.
  mjData* d = mj_makeData(model.model());
  mj_forward(model.model(), d);
  const double* m = d->cam_xmat + 9 * cam;
  const double look[3] = {-m[2], -m[5], -m[8]};
  const double to[3] = {0.45 - 0.85, 0.0, 0.1 - 0.45};
  const double n = std::sqrt(to[0] * to[0] + to[1] * to[1] + to[2] * to[2]);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(look[i], to[i] / n, 1e-6) << i;
  mj_deleteData(d);
  options.camera_fovy = 0.0;
  EXPECT_THROW(BuildSceneXml(Task::kReach, options), std::invalid_argument);
}

// Shadows are off by default (the scene as before); shadow_size turns on the
// light's shadow and sizes its map.
TEST(SceneShadows, OffByDefaultOnWithAShadowMapSize) {
  const std::string plain = BuildSceneXml(Task::kReach);
  EXPECT_NE(plain.find("castshadow=\"false\""), std::string::npos);
  EXPECT_NE(plain.find("shadowsize=\"0\""), std::string::npos);
  SceneOptions options;
  options.shadow_size = 512;
  for (const bool fast : {true, false}) {
    options.fast_render = fast;
    const std::string xml = BuildSceneXml(Task::kReach, options);
    EXPECT_NE(xml.find("castshadow=\"true\""), std::string::npos) << fast;
    EXPECT_NE(xml.find("shadowsize=\"512\""), std::string::npos) << fast;
    MujocoModel model = MujocoModel::FromXmlString(xml);
    EXPECT_EQ(model.model()->vis.quality.shadowsize, 512);
    ASSERT_EQ(model.model()->nlight, 1);
    EXPECT_EQ(model.model()->light_castshadow[0], 1);
  }
  options.shadow_size = -1;
  EXPECT_THROW(BuildSceneXml(Task::kReach, options), std::invalid_argument);
}

// The side camera is there only when asked for (the default scene as
// before), and looks across the front camera's view at the basket.
TEST(SceneSideCamera, OnlyWhenAskedLookingAtTheBasketFromItsSide) {
  EXPECT_EQ(BuildSceneXml(Task::kReach).find("\"side\""), std::string::npos);
  SceneOptions options;
  options.side_camera = true;
  MujocoModel model =
      MujocoModel::FromXmlString(BuildSceneXml(Task::kReach, options));
  const int cam = mj_name2id(model.model(), mjOBJ_CAMERA, "side");
  ASSERT_GE(cam, 0);
  mjData* d = mj_makeData(model.model());
  mj_forward(model.model(), d);
  const double* m = d->cam_xmat + 9 * cam;
  const double look[3] = {-m[2], -m[5], -m[8]};
  // Mostly along -y: at right angles to the front camera's view (-x).
  EXPECT_LT(look[1], -0.9);
  EXPECT_NEAR(look[0], 0.0, 1e-6);
  mj_deleteData(d);
}

}  // namespace
}  // namespace oril_sim_bridge
