#include "oril_recorder/signal_stats.h"

#include <oril_msgs/ActionCommand.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>

#include <cmath>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "oril_recorder/kinova_bytes.h"

namespace oril_recorder {
namespace {

void AddValues(const std::vector<std::string>& names,
               const std::vector<double>& values, const std::string& field,
               TopicSignals* topic) {
  for (size_t i = 0; i < values.size(); ++i) {
    const std::string name =
        i < names.size() ? names[i] : "[" + std::to_string(i) + "]";
    if (std::isfinite(values[i])) {
      topic->Dimension(name + " " + field).Add(values[i]);
    } else {
      // A NaN or inf would poison the mean: count it apart.
      topic->Dimension(name + " " + field + " NOT FINITE").Add(1.0);
    }
  }
}

uint32_t BigEndian32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) << 24 | static_cast<uint32_t>(p[1]) << 16 |
         static_cast<uint32_t>(p[2]) << 8 | static_cast<uint32_t>(p[3]);
}

}  // namespace

Spread& TopicSignals::Dimension(const std::string& name) {
  for (auto& [n, spread] : dimensions) {
    if (n == name) return spread;
  }
  dimensions.emplace_back(name, Spread{});
  return dimensions.back().second;
}

std::string CompressedImageSize(const std::vector<uint8_t>& d) {
  static const uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (d.size() >= 24 && std::memcmp(d.data(), kPng, 8) == 0) {
    // IHDR: width and height, big-endian, at bytes 16 and 20.
    return std::to_string(BigEndian32(&d[16])) + "x" +
           std::to_string(BigEndian32(&d[20]));
  }
  if (d.size() < 4 || d[0] != 0xff || d[1] != 0xd8) return "";
  // JPEG: walk the segments to a start-of-frame (SOF0..SOF15 but DHT, JPG,
  // DAC): length, precision, height, width.
  size_t i = 2;
  while (i + 9 < d.size()) {
    if (d[i] != 0xff) return "";
    const uint8_t marker = d[i + 1];
    const size_t length = static_cast<size_t>(d[i + 2]) << 8 | d[i + 3];
    if (marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 &&
        marker != 0xcc) {
      const int height = d[i + 5] << 8 | d[i + 6];
      const int width = d[i + 7] << 8 | d[i + 8];
      return std::to_string(width) + "x" + std::to_string(height);
    }
    i += 2 + length;
  }
  return "";
}

void AddBagSignals(const std::string& bag_path, SignalStats* stats) {
  try {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
    rosbag::View view(bag);
    for (const rosbag::MessageInstance& m : view) {
      TopicSignals& topic = stats->topics[m.getTopic()];
      topic.type = m.getDataType();
      ++topic.messages;
      if (topic.type == "sensor_msgs/JointState") {
        const auto msg = m.instantiate<sensor_msgs::JointState>();
        AddValues(msg->name, msg->position, "position", &topic);
        AddValues(msg->name, msg->velocity, "velocity", &topic);
      } else if (topic.type == "oril_msgs/ActionCommand") {
        const auto msg = m.instantiate<oril_msgs::ActionCommand>();
        AddValues(msg->name, msg->velocity, "velocity", &topic);
      } else if (topic.type == "std_msgs/Float64MultiArray") {
        const auto msg = m.instantiate<std_msgs::Float64MultiArray>();
        AddValues({}, msg->data, "value", &topic);
      } else if (const auto deg = KinovaJointVelocityDeg(m)) {
        AddValues({"joint1", "joint2", "joint3", "joint4", "joint5", "joint6",
                   "joint7"},
                  *deg, "velocity [deg/s]", &topic);
      } else if (topic.type == "sensor_msgs/Image") {
        const auto msg = m.instantiate<sensor_msgs::Image>();
        ++topic.image_sizes[std::to_string(msg->width) + "x" +
                            std::to_string(msg->height) + " " + msg->encoding];
      } else if (topic.type == "sensor_msgs/CompressedImage") {
        const auto msg = m.instantiate<sensor_msgs::CompressedImage>();
        const std::string size = CompressedImageSize(msg->data);
        ++topic.image_sizes[(size.empty() ? "undecodable" : size) + " " +
                            msg->format];
      }
    }
  } catch (const rosbag::BagException& error) {
    throw std::runtime_error(bag_path + ": " + error.what());
  }
  ++stats->bags;
}

std::string FormatSignals(const SignalStats& stats) {
  std::ostringstream out;
  out << "signals over " << stats.bags << " bags (min / mean / max, count):\n";
  for (const auto& [name, topic] : stats.topics) {
    out << "  " << name << " (" << topic.type << "): " << topic.messages
        << " messages\n";
    size_t width = 0;
    for (const auto& [dimension, spread] : topic.dimensions) {
      width = std::max(width, dimension.size());
    }
    for (const auto& [dimension, spread] : topic.dimensions) {
      out << "    " << std::left << std::setw(static_cast<int>(width))
          << dimension << std::right << std::fixed << std::setprecision(4)
          << std::setw(12) << spread.min << std::setw(12) << spread.mean
          << std::setw(12) << spread.max << std::setw(10) << spread.n << "\n";
    }
    for (const auto& [size, count] : topic.image_sizes) {
      out << "    " << size << ": " << count << "\n";
    }
  }
  return out.str();
}

}  // namespace oril_recorder
