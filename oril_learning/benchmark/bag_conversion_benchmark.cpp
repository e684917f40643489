// Prints bag -> dataset conversion throughput against plain rosbag::View
// iteration over the same bags in the same run, and the cache load rate
// (keyed by file identity, and with --verify-cache's full content check).
// Bags: synthetic episodes like the simulator's (64x64 rgb8 camera and
// commands at 20 Hz, joint states at 100 Hz, tf at 50 Hz), or --bags.
//
//   rosrun oril_learning bag_conversion_benchmark [--episodes 40 --steps 400]
#include <ATen/ATen.h>
#include <rosbag/view.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "../test/synthetic_bags.h"
#include "oril_learning/ros/bag_dataset.h"

namespace {

namespace fs = std::filesystem;
using namespace oril_learning;  // NOLINT: benchmark program
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Reads every byte of a (mapped) tensor: pages it in, as training would.
uint64_t TouchBytes(const at::Tensor& t) {
  const auto* p = static_cast<const uint8_t*>(t.data_ptr());
  const size_t n = static_cast<size_t>(t.numel()) * t.element_size();
  uint64_t sum = 0;
  for (size_t i = 0; i < n; ++i) sum += p[i];
  return sum;
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bag -> dataset conversion benchmark"};
  int episodes = 40, steps = 400, repeats = 5;
  app.add_option("--episodes", episodes, "synthetic episodes (bags)");
  app.add_option("--steps", steps, "control steps per episode");
  app.add_option("--repeats", repeats, "timed repetitions (median reported)");
  CLI11_PARSE(app, argc, argv);

  char pattern[] = "/tmp/oril_conversion_benchmark_XXXXXX";
  if (!mkdtemp(pattern)) return 1;
  const std::string dir = pattern;
  testing_bags::BagOptions options;
  options.steps = steps;
  options.image_width = options.image_height = 64;
  options.image_encoding = "rgb8";
  std::vector<std::string> bags;
  double bytes = 0;
  for (int e = 0; e < episodes; ++e) {
    options.episode_id = "ep" + std::to_string(e);
    bags.push_back(dir + "/" + (e == 0 ? "demo_" : "u_") + std::to_string(e) +
                   ".bag");
    testing_bags::WriteBag(bags.back(), options);
    bytes += fs::file_size(bags.back());
  }
  DatasetConfig config = testing_bags::Config(dir);
  config.image.width = config.image.height = 64;
  const double megabytes = bytes / 1e6;
  std::printf("%d bags, %d steps each, %.1f MB\n", episodes, steps, megabytes);

  std::vector<double> view_s, convert_s, map_s, touch_s, verified_s;
  DatasetConfig verify = config;
  verify.verify_cache = true;
  DatasetConfig serial = config;
  serial.conversion_threads = 1;
  std::vector<double> serial_s;
  for (int r = 0; r < repeats; ++r) {
    // 1. Plain iteration: read and deserialise every message.
    Clock::time_point start = Clock::now();
    size_t messages = 0;
    for (const std::string& path : bags) {
      rosbag::Bag bag(path, rosbag::bagmode::Read);
      rosbag::View view(bag);
      for (const rosbag::MessageInstance& m : view) {
        if (m.getDataType() == "sensor_msgs/Image") {
          messages += m.instantiate<sensor_msgs::Image>()->data.size() > 0;
        } else if (m.getDataType() == "sensor_msgs/JointState") {
          messages += m.instantiate<sensor_msgs::JointState>()->name.size() > 0;
        } else {
          ++messages;
        }
      }
    }
    view_s.push_back(Seconds(start));

    // 2. Conversion into a fresh cache (alignment, tf, images, writing):
    // one bag at a time, then one per core (the default).
    fs::remove_all(dir + "/cache");
    start = Clock::now();
    LoadBagDataset(serial, [](const std::string&) {});
    serial_s.push_back(Seconds(start));
    fs::remove_all(dir + "/cache");
    start = Clock::now();
    const CachedDataset converted =
        LoadBagDataset(config, [](const std::string&) {});
    convert_s.push_back(Seconds(start));

    // 3. Restart: find and map the cache (the key: file identities), then
    // touch every byte of it (what training pages in anyway).
    start = Clock::now();
    const CachedDataset loaded =
        LoadBagDataset(config, [](const std::string&) {});
    map_s.push_back(Seconds(start));
    start = Clock::now();
    const double checksum =
        static_cast<double>(TouchBytes(loaded.dataset.state()) +
                            TouchBytes(loaded.dataset.image()));
    touch_s.push_back(Seconds(start));

    // 4. The same restart with a full content check (--verify-cache, the
    // key before issue #18): its own key, so its cache is written once.
    if (r == 0) LoadBagDataset(verify, [](const std::string&) {});
    start = Clock::now();
    const CachedDataset verified =
        LoadBagDataset(verify, [](const std::string&) {});
    verified_s.push_back(Seconds(start));
    if (verified.dataset.num_steps() != loaded.dataset.num_steps()) return 1;
    if (r == 0) {
      std::printf(
          "%zu messages, %lld steps converted, checksum %.0f\n", messages,
          static_cast<long long>(converted.dataset.num_steps()), checksum);
    }
  }
  const double view = Median(view_s), convert = Median(convert_s),
               map = Median(map_s), touch = Median(touch_s),
               verified = Median(verified_s), one = Median(serial_s);
  std::printf("median of %d runs              seconds    MB/s (bag bytes)\n",
              repeats);
  std::printf("rosbag::View iteration        %8.3f  %8.1f\n", view,
              megabytes / view);
  std::printf(
      "conversion, 1 thread          %8.3f  %8.1f   (%.2fx the iteration "
      "time)\n",
      one, megabytes / one, one / view);
  std::printf(
      "conversion, %u threads         %8.3f  %8.1f   (%.2fx the iteration "
      "time, %.2fx faster than 1)\n",
      std::max(1u, std::thread::hardware_concurrency()), convert,
      megabytes / convert, convert / view, one / convert);
  std::printf(
      "restart: map the cache        %8.3f  %8.1f   (%.1fx faster than "
      "converting; key: path, size, time, inode)\n",
      map, megabytes / map, convert / map);
  std::printf(
      "restart: map + touch all      %8.3f  %8.1f   (%.1fx faster than "
      "converting)\n",
      map + touch, megabytes / (map + touch), convert / (map + touch));
  std::printf(
      "restart, --verify-cache       %8.3f  %8.1f   (%.1fx faster than "
      "converting; every bag's bytes hashed)\n",
      verified, megabytes / verified, convert / verified);
  fs::remove_all(dir);
  return 0;
}
