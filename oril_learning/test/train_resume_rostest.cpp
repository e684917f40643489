// Resume through the real entry points: `train` stopped by Ctrl-C (SIGINT)
// and run again, and `learner_node` shut down and started again, each end
// with exactly the metrics and weights of one uninterrupted run; and
// train.launch ends cleanly when its run is done. The
// fixture writes the bags; the binaries run as child processes.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "oril_learning/core/agents/agent.h"
#include "oril_learning/core/agents/policy.h"
#include "oril_learning/core/data/dataset_config.h"
#include "synthetic_bags.h"

namespace oril_learning {
namespace {

namespace fs = std::filesystem;
using namespace testing_bags;  // NOLINT: test helpers

// Long enough that the first metrics line comes well before the end.
constexpr int kSteps = 600;
constexpr int kLogEvery = 10;
constexpr double kRunTimeoutS = 300.0;

std::string ReadAll(const fs::path& path) {
  std::ifstream file(path);
  return std::string(std::istreambuf_iterator<char>(file), {});
}

// A child process with its output in `log`.
class Child {
 public:
  Child(std::vector<std::string> args, const std::string& log) {
    pid_ = fork();
    if (pid_ == 0) {
      if (freopen(log.c_str(), "w", stdout) == nullptr ||
          dup2(fileno(stdout), STDERR_FILENO) < 0) {
        _exit(127);
      }
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  void Signal(int signal) { kill(pid_, signal); }
  // Exit code, or -1 on a timeout or a death by signal.
  int Wait(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::duration<double>(timeout_s);
    int status = 0;
    while (std::chrono::steady_clock::now() < end) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return -1;
  }
  bool Running() { return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }

 private:
  pid_t pid_ = -1;
};

// The last step in `metrics.csv` (0 before the first line).
int64_t LastLoggedStep(const fs::path& metrics) {
  std::ifstream in(metrics);
  std::string line;
  int64_t last = 0;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    try {
      last = std::stoll(line.substr(0, line.find(',')));
    } catch (const std::exception&) {
    }
  }
  return last;
}

class TrainResume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char pattern[] = "/tmp/oril_train_resume_XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
    BagOptions demo;
    demo.episode_id = "d0";
    demo.steps = 30;
    WriteBag(dir_ + "/demo_0.bag", demo);
    BagOptions unlabeled = demo;
    unlabeled.episode_id = "u1";
    unlabeled.source = "scripted/random";
    WriteBag(dir_ + "/u_1.bag", unlabeled);
    unlabeled.episode_id = "u2";
    unlabeled.source = "scripted/noisy_0.5";
    WriteBag(dir_ + "/u_2.bag", unlabeled);
    std::ofstream(dir_ + "/dataset.yaml") << DatasetConfigToYaml(Config(dir_));
    // Tiny networks: the test checks resumption, not learning.
    std::ofstream(dir_ + "/train.yaml")
        << "dataset: " << dir_
        << "/dataset.yaml\n"
           "agent:\n"
           "  agent: ORIL_P\n"
           "  seed: 3\n"
           "  network: {preset: cpu, state_embedding: 8, cnn_channels: [4, 4, "
           "4], image_embedding: 8, torso_width: 16, torso_blocks: 1, "
           "atoms: 11}\n"
           "  batch: {expert: 4, unlabeled_1: 4, unlabeled_2: 4, early: 2}\n"
           "training: {steps: "
        << kSteps << ", log_every: " << kLogEvery
        << ", checkpoint_every: 200}\n"
           "annotate_bags: false\n";
    // The uninterrupted reference. A failure here must fail every test:
    // gtest reports a failed SetUpTestSuite as skipped tests, which a run's
    // count would take for passes.
    Child reference(Train("reference"), dir_ + "/reference.log");
    const int exit_code = reference.Wait(kRunTimeoutS);
    if (exit_code != 0) {
      setup_error_ = "the reference run exited with " +
                     std::to_string(exit_code) + " (-1: timed out):\n" +
                     ReadAll(dir_ + "/reference.log");
    }
  }
  void SetUp() override { ASSERT_TRUE(setup_error_.empty()) << setup_error_; }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::vector<std::string> Train(const std::string& out) {
    return {ORIL_TRAIN_PATH, "-c", dir_ + "/train.yaml", "-o",
            dir_ + "/" + out};
  }
  static std::vector<std::string> Learner(const std::string& out) {
    return {ORIL_LEARNER_NODE_PATH, "__name:=learner_" + out,
            "_config:=" + dir_ + "/train.yaml",
            "_output_dir:=" + dir_ + "/" + out};
  }

  // Starts `args`, stops it with SIGINT after its first metrics line, and
  // checks that it stopped mid-run with a checkpoint.
  void InterruptMidRun(const std::vector<std::string>& args,
                       const std::string& out, int expected_exit) {
    const fs::path metrics = fs::path(dir_) / out / "metrics.csv";
    Child run(args, dir_ + "/" + out + "_1.log");
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::duration<double>(kRunTimeoutS);
    while (run.Running() && LastLoggedStep(metrics) == 0 &&
           std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    run.Signal(SIGINT);
    EXPECT_EQ(run.Wait(kRunTimeoutS), expected_exit)
        << ReadAll(dir_ + "/" + out + "_1.log");
    const int64_t stopped_at = LastLoggedStep(metrics);
    EXPECT_GT(stopped_at, 0);
    EXPECT_LT(stopped_at, kSteps) << "the run ended before the interruption";
    EXPECT_TRUE(
        fs::exists(fs::path(dir_) / out / "checkpoint" / kCheckpointFile));
  }

  // Same metrics and weights as the uninterrupted reference.
  void ExpectSameAsReference(const std::string& out) {
    const fs::path run = fs::path(dir_) / out;
    const fs::path reference = fs::path(dir_) / "reference";
    EXPECT_EQ(LastLoggedStep(run / "metrics.csv"), kSteps);
    EXPECT_EQ(ReadAll(run / "metrics.csv"), ReadAll(reference / "metrics.csv"));
    const std::string weights = ReadAll(run / "policy" / kPolicyWeightsFile);
    EXPECT_FALSE(weights.empty());
    EXPECT_TRUE(weights == ReadAll(reference / "policy" / kPolicyWeightsFile))
        << "resumed weights differ from the uninterrupted run's";
  }

  static std::string dir_;
  static std::string setup_error_;
};

std::string TrainResume::dir_;
std::string TrainResume::setup_error_;

TEST_F(TrainResume, TrainCtrlCThenTheSameCommandEqualsAnUninterruptedRun) {
  InterruptMidRun(Train("cli"), "cli", /*expected_exit=*/130);
  Child rerun(Train("cli"), dir_ + "/cli_2.log");
  ASSERT_EQ(rerun.Wait(kRunTimeoutS), 0) << ReadAll(dir_ + "/cli_2.log");
  EXPECT_NE(ReadAll(dir_ + "/cli_2.log").find("resum"), std::string::npos)
      << ReadAll(dir_ + "/cli_2.log");
  ExpectSameAsReference("cli");
}

TEST_F(TrainResume, LearnerNodeShutdownThenRestartEqualsAnUninterruptedRun) {
  InterruptMidRun(Learner("node"), "node", /*expected_exit=*/0);
  Child restart(Learner("node"), dir_ + "/node_2.log");
  ASSERT_EQ(restart.Wait(kRunTimeoutS), 0) << ReadAll(dir_ + "/node_2.log");
  ExpectSameAsReference("node");
}

// train.launch ends by itself when the run is done, cleanly: exit 0 and no
// "REQUIRED process has died" (the learner ends its launch).
TEST_F(TrainResume, TrainLaunchEndsCleanlyWhenTheRunIsDone) {
  const std::string log = dir_ + "/launch.log";
  Child launch(
      {"/usr/bin/roslaunch", ORIL_TRAIN_LAUNCH,
       "config:=" + dir_ + "/train.yaml", "output_dir:=" + dir_ + "/launch"},
      log);
  EXPECT_EQ(launch.Wait(kRunTimeoutS), 0) << ReadAll(log);
  EXPECT_EQ(ReadAll(log).find("has died"), std::string::npos) << ReadAll(log);
  ExpectSameAsReference("launch");
}

}  // namespace
}  // namespace oril_learning

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "train_resume_rostest");
  ros::NodeHandle nh;  // the master is up for learner_node
  return RUN_ALL_TESTS();
}
