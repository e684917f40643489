#include "oril_learning/core/data/dataset_config.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "oril_learning/core/config/training_config.h"
#include "oril_learning/core/runtime/csv_field.h"

namespace oril_learning {
namespace {

constexpr char kFull[] = R"(
demonstrations: {bags: ["demos/*.bag"], sources: [teleop]}
unlabeled: {bags: ["all/*.bag"]}
episode_topic: episode
alignment_tolerance: 0.02
reward_topic: task_status
strict: true
observation:
  proprio: {topic: joint_states, joints: [a, b], fields: [position]}
  vectors:
    - {key: object_poses, topic: object_poses, type: geometry_msgs/PoseArray}
  transforms:
    - {key: tool_pose, parent: base_link, child: tool_frame}
  image: {topic: camera/image_raw, width: 32, height: 24}
action:
  topic: joint_group_velocity_controller/command
  type: std_msgs/Float64MultiArray
  joints: [a, b]
)";

TEST(ParseDatasetConfig, ReadsEveryKey) {
  const DatasetConfig c = ParseDatasetConfig(kFull, "full.yaml");
  EXPECT_EQ(c.demonstrations.sources, std::vector<std::string>{"teleop"});
  EXPECT_EQ(c.unlabeled.bags, std::vector<std::string>{"all/*.bag"});
  EXPECT_DOUBLE_EQ(c.alignment_tolerance, 0.02);
  EXPECT_TRUE(c.strict);
  EXPECT_EQ(c.proprio.fields, std::vector<std::string>{"position"});
  ASSERT_EQ(c.vectors.size(), 1u);
  EXPECT_EQ(c.vectors[0].key, "object_poses");
  ASSERT_EQ(c.transforms.size(), 1u);
  EXPECT_EQ(c.transforms[0].child, "tool_frame");
  EXPECT_EQ(c.image.width, 32);
  EXPECT_EQ(c.action.type, "std_msgs/Float64MultiArray");
}

TEST(PrefixTransformFrames, PrefixesParentAndChildOfEveryTransform) {
  DatasetConfig c = ParseDatasetConfig(kFull, "full.yaml");
  c.transforms.push_back({"camera_pose", "/world", "camera_frame"});
  EXPECT_TRUE(PrefixTransformFrames("/robot_1/", &c));
  ASSERT_EQ(c.transforms.size(), 2u);
  EXPECT_EQ(c.transforms[0].parent, "robot_1/base_link");
  EXPECT_EQ(c.transforms[0].child, "robot_1/tool_frame");
  EXPECT_EQ(c.transforms[1].parent, "robot_1/world");
  EXPECT_EQ(c.transforms[1].child, "robot_1/camera_frame");
  // Keys and topics are untouched.
  EXPECT_EQ(c.transforms[0].key, "tool_pose");
  EXPECT_EQ(c.vectors[0].topic, "object_poses");
}

TEST(PrefixTransformFrames, EmptyPrefixChangesNothing) {
  DatasetConfig c = ParseDatasetConfig(kFull, "full.yaml");
  EXPECT_FALSE(PrefixTransformFrames("", &c));
  EXPECT_FALSE(PrefixTransformFrames("/", &c));
  EXPECT_EQ(c.transforms[0].parent, "base_link");
  EXPECT_EQ(c.transforms[0].child, "tool_frame");
}

TEST(DatasetConfigToYaml, RoundTripsThroughTheParser) {
  const DatasetConfig c = ParseDatasetConfig(kFull, "full.yaml");
  const DatasetConfig back =
      ParseDatasetConfig(DatasetConfigToYaml(c), "written");
  EXPECT_EQ(DatasetConfigToYaml(back), DatasetConfigToYaml(c));
  EXPECT_EQ(back.vectors[0].type, "geometry_msgs/PoseArray");
  EXPECT_EQ(back.transforms[0].parent, "base_link");
  EXPECT_EQ(back.image.height, 24);
  EXPECT_EQ(back.action.joints, c.action.joints);
  EXPECT_TRUE(back.strict);
}

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseDatasetConfig(yaml, "bad.yaml");
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(ParseDatasetConfig, UnknownKeyIsNamedWithItsPath) {
  std::string yaml = kFull;
  yaml += "observation_typo: 1\n";
  EXPECT_NE(ErrorOf(yaml).find("observation_typo"), std::string::npos);
  const std::string nested = std::string(kFull).replace(
      std::string(kFull).find("fields"), 6, "feilds");
  const std::string error = ErrorOf(nested);
  EXPECT_NE(error.find("observation.proprio.feilds"), std::string::npos)
      << error;
  EXPECT_NE(error.find("bad.yaml"), std::string::npos) << error;
}

TEST(ParseDatasetConfig, MoreCamerasWidenTheModelsImage) {
  std::string yaml = kFull;
  const std::string one = "image: {topic: camera/image_raw,";
  yaml.replace(yaml.find(one), one.size(),
               "image: {topic: camera/image_raw, more_topics: "
               "[side_camera/image_raw],");
  const DatasetConfig c = ParseDatasetConfig(yaml, "two.yaml");
  EXPECT_EQ(
      c.image.topics(),
      (std::vector<std::string>{"camera/image_raw", "side_camera/image_raw"}));
  EXPECT_EQ(c.image.tiled_width(), 64);
  EXPECT_EQ(
      ParseDatasetConfig(DatasetConfigToYaml(c), "written").image.topics(),
      c.image.topics());
  EXPECT_EQ(ParseDatasetConfig(kFull, "one.yaml").image.tiled_width(), 32);

  std::string twice = kFull;
  twice.replace(twice.find(one), one.size(),
                "image: {topic: camera/image_raw, more_topics: "
                "[camera/image_raw],");
  std::string error = ErrorOf(twice);
  EXPECT_NE(error.find("observation.image.more_topics[0]"), std::string::npos)
      << error;
  EXPECT_NE(error.find("twice"), std::string::npos) << error;
  std::string alone = kFull;
  alone.replace(alone.find(one), one.size(),
                "image: {more_topics: [side_camera/image_raw],");
  error = ErrorOf(alone);
  EXPECT_NE(error.find("needs observation.image.topic"), std::string::npos)
      << error;
}

TEST(ParseDatasetConfig, LabelsSelectByKnownNamesOnly) {
  std::string yaml = kFull;
  yaml.replace(yaml.find("sources: [teleop]"), 17,
               "labels: [demonstration, success]");
  const DatasetConfig c = ParseDatasetConfig(yaml, "labels.yaml");
  EXPECT_EQ(c.demonstrations.labels,
            (std::vector<std::string>{"demonstration", "success"}));
  yaml.replace(yaml.find("demonstration, success"), 22, "expert");
  const std::string error = ErrorOf(yaml);
  EXPECT_NE(error.find("demonstrations.labels"), std::string::npos) << error;
  EXPECT_NE(error.find("'expert'"), std::string::npos) << error;
}

TEST(ParseDatasetConfig, RejectsUnsupportedActionType) {
  std::string yaml = kFull;
  // Cartesian velocities (the driver's in/cartesian_velocity): not joints.
  yaml.replace(yaml.find("std_msgs/Float64MultiArray"), 26,
               "kinova_msgs/PoseVelocity");
  EXPECT_NE(ErrorOf(yaml).find("action.type"), std::string::npos);
}

// Inferred joints must be observed, not also commanded; position-rate
// joints must be inferred ones. Each error names its key.
TEST(ParseDatasetConfig, InferredJointsAreCheckedAgainstTheProprioJoints) {
  std::string yaml = kFull;
  const std::string observed = "joints: [a, b], fields";
  yaml.replace(yaml.find(observed), observed.size(),
               "joints: [a, b, f], fields");
  const std::string fingers = yaml + "  inferred_joints: [f]\n";
  const DatasetConfig ok = ParseDatasetConfig(
      fingers + "  position_rate_joints: [f]\n", "jaco.yaml");
  EXPECT_EQ(ok.action.names(), (std::vector<std::string>{"a", "b", "f"}));
  EXPECT_FALSE(ok.action.inferred());
  EXPECT_NE(
      ErrorOf(yaml + "  inferred_joints: [g]\n").find("action.inferred_joints"),
      std::string::npos);
  EXPECT_NE(ErrorOf(yaml + "  inferred_joints: [a]\n").find("also in"),
            std::string::npos);
  EXPECT_NE(ErrorOf(fingers + "  position_rate_joints: [a]\n")
                .find("action.position_rate_joints"),
            std::string::npos);
  // A whole inferred action: its joints may be position-rate joints.
  std::string joystick = yaml;
  joystick.replace(joystick.find("std_msgs/Float64MultiArray"), 26,
                   "sensor_msgs/JointState");
  joystick +=
      "  joint_state_field: inferred_velocity\n"
      "  position_rate_joints: [b]\n";
  EXPECT_TRUE(ParseDatasetConfig(joystick, "joystick.yaml").action.inferred());
}

TEST(ParseDatasetConfig, RequiresBagsOfBothLabels) {
  EXPECT_NE(
      ErrorOf("observation: {proprio: {joints: [a]}}\naction: {joints: [a]}\n")
          .find("demonstrations.bags"),
      std::string::npos);
}

TEST(LoadTrainingJobConfig, ResolvesPathsAgainstTheConfigFolder) {
  char pattern[] = "/tmp/oril_job_config_XXXXXX";
  ASSERT_NE(mkdtemp(pattern), nullptr);
  const std::string dir = pattern;
  std::ofstream(dir + "/train.yaml")
      << "dataset:\n"
         "  demonstrations: {bags: [bags/demo_*.bag]}\n"
         "  unlabeled: {bags: [/abs/*.bag]}\n"
         "  observation: {proprio: {joints: [a]}}\n"
         "  action: {joints: [a]}\n"
         "agent: {agent: BC_all}\n"
         "training: {output_dir: out, steps: 7}\n";
  const TrainingJobConfig job = LoadTrainingJobConfig(dir + "/train.yaml");
  EXPECT_EQ(job.dataset.demonstrations.bags[0], dir + "/bags/demo_*.bag");
  EXPECT_EQ(job.dataset.unlabeled.bags[0], "/abs/*.bag");
  EXPECT_EQ(job.training.output_dir, dir + "/out");
  EXPECT_EQ(job.training.steps, 7);
  EXPECT_EQ(job.agent.agent, "BC_all");
  std::filesystem::remove_all(dir);
}

TEST(CsvField, QuotesFreeTextOnlyWhenItMustAndDoublesQuotes) {
  EXPECT_EQ(CsvField("scripted/noisy_0.5"), "scripted/noisy_0.5");
  EXPECT_EQ(CsvField("teleop, Alice"), "\"teleop, Alice\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "\"two\nlines\"");
}

}  // namespace
}  // namespace oril_learning
