#include "oril_recorder/episode_preview.h"

#include <oril_msgs/ActionCommand.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float32.h>
#include <std_msgs/Float64MultiArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "oril_recorder/kinova_bytes.h"

namespace oril_recorder {
namespace {

constexpr int kPanelHeight = 180;  // [px] one trace panel
constexpr int kMargin = 60;        // [px] left of a panel: its value labels
const cv::Scalar kBackground(255, 255, 255);
const cv::Scalar kInk(40, 40, 40);

// Named series of (time [s], value), in the order first seen.
struct Series {
  std::vector<std::string> names;
  std::map<std::string, std::vector<std::pair<double, double>>> points;
  void Add(const std::string& name, double t, double value) {
    if (!std::isfinite(value)) return;
    auto& p = points[name];
    if (p.empty()) names.push_back(name);
    p.emplace_back(t, value);
  }
};

struct Frame {
  double t = 0.0;
  cv::Mat bgr;
};

// Tableau-like distinct colours (BGR).
cv::Scalar Colour(size_t i) {
  static const cv::Scalar kColours[] = {
      {180, 119, 31},  {14, 127, 255}, {44, 160, 44},   {40, 39, 214},
      {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {127, 127, 127},
      {34, 189, 188},  {207, 190, 23}};
  return kColours[i % (sizeof(kColours) / sizeof(kColours[0]))];
}

std::string Label(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g", v);
  return text;
}

cv::Mat Decode(const rosbag::MessageInstance& m) {
  if (m.getDataType() == "sensor_msgs/CompressedImage") {
    const auto msg = m.instantiate<sensor_msgs::CompressedImage>();
    return cv::imdecode(msg->data, cv::IMREAD_COLOR);
  }
  const auto msg = m.instantiate<sensor_msgs::Image>();
  const std::string& e = msg->encoding;
  const bool rgb = e == "rgb8", bgr = e == "bgr8", mono = e == "mono8";
  if ((!rgb && !bgr && !mono) || msg->width == 0 || msg->height == 0 ||
      msg->data.size() < static_cast<size_t>(msg->step) * msg->height) {
    return {};
  }
  const cv::Mat view(static_cast<int>(msg->height),
                     static_cast<int>(msg->width), mono ? CV_8UC1 : CV_8UC3,
                     msg->data.data(), msg->step);
  cv::Mat out;
  if (rgb) {
    cv::cvtColor(view, out, cv::COLOR_RGB2BGR);
  } else if (mono) {
    cv::cvtColor(view, out, cv::COLOR_GRAY2BGR);
  } else {
    out = view.clone();
  }
  return out;
}

// One panel: every series against time over [t0, t1], on one value scale.
void DrawPanel(cv::Mat* canvas, int top, const std::string& title,
               const Series& series, double t0, double t1) {
  const int width = canvas->cols;
  const cv::Rect box(kMargin, top + 22, width - kMargin - 170,
                     kPanelHeight - 40);
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const auto& [name, points] : series.points) {
    for (const auto& [t, v] : points) {
      low = std::min(low, v);
      high = std::max(high, v);
    }
  }
  if (!(high > low)) {
    low -= 1.0;
    high += 1.0;
  }
  cv::putText(*canvas, title, {kMargin, top + 16}, cv::FONT_HERSHEY_SIMPLEX,
              0.5, kInk, 1, cv::LINE_AA);
  cv::rectangle(*canvas, box, kInk, 1);
  cv::putText(*canvas, Label(high), {4, box.y + 10}, cv::FONT_HERSHEY_SIMPLEX,
              0.4, kInk, 1, cv::LINE_AA);
  cv::putText(*canvas, Label(low), {4, box.y + box.height},
              cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  if (low < 0 && high > 0) {  // the zero line
    const int y = box.y + static_cast<int>((high / (high - low)) * box.height);
    cv::line(*canvas, {box.x, y}, {box.x + box.width, y},
             cv::Scalar(200, 200, 200), 1);
  }
  const double span = std::max(t1 - t0, 1e-9);
  for (size_t i = 0; i < series.names.size(); ++i) {
    std::vector<cv::Point> line;
    for (const auto& [t, v] : series.points.at(series.names[i])) {
      line.emplace_back(
          box.x + static_cast<int>((t - t0) / span * box.width),
          box.y + static_cast<int>((high - v) / (high - low) * box.height));
    }
    cv::polylines(*canvas, line, false, Colour(i), 1, cv::LINE_AA);
    // Legend to the right of the box.
    const int y = box.y + 10 + 13 * static_cast<int>(i);
    if (y < box.y + box.height) {
      cv::putText(*canvas, series.names[i], {box.x + box.width + 8, y},
                  cv::FONT_HERSHEY_SIMPLEX, 0.35, Colour(i), 1, cv::LINE_AA);
    }
  }
  cv::putText(*canvas, Label(0.0) + " s", {box.x, box.y + box.height + 14},
              cv::FONT_HERSHEY_SIMPLEX, 0.35, kInk, 1, cv::LINE_AA);
  cv::putText(*canvas, Label(t1 - t0) + " s",
              {box.x + box.width - 40, box.y + box.height + 14},
              cv::FONT_HERSHEY_SIMPLEX, 0.35, kInk, 1, cv::LINE_AA);
}

}  // namespace

PreviewContents WriteEpisodePreview(const std::string& bag_path,
                                    const std::string& png_path,
                                    const PreviewOptions& options) {
  std::vector<Frame> frames;
  Series joints, command, reward;
  std::string image_topic = options.image_topic,
              joints_topic = options.joints_topic,
              command_topic = options.command_topic;
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
  try {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
    rosbag::View view(bag);
    // The first topic of each kind, unless named.
    for (const rosbag::ConnectionInfo* c : view.getConnections()) {
      const std::string& type = c->datatype;
      if (image_topic.empty() && (type == "sensor_msgs/Image" ||
                                  type == "sensor_msgs/CompressedImage"))
        image_topic = c->topic;
      if (joints_topic.empty() && type == "sensor_msgs/JointState")
        joints_topic = c->topic;
      if (command_topic.empty() && (type == "oril_msgs/ActionCommand" ||
                                    type == "kinova_msgs/JointVelocity" ||
                                    type == "std_msgs/Float64MultiArray"))
        command_topic = c->topic;
    }
    // Camera frames: keep every image's time, decode only the chosen ones.
    std::vector<double> image_times;
    for (const rosbag::MessageInstance& m : view) {
      const double t = m.getTime().toSec();
      const std::string& topic = m.getTopic();
      if (topic == image_topic) {
        image_times.push_back(t);
      } else if (topic == joints_topic) {
        const auto msg = m.instantiate<sensor_msgs::JointState>();
        for (size_t j = 0; j < msg->name.size() && j < msg->position.size();
             ++j) {
          joints.Add(msg->name[j], t, msg->position[j]);
        }
      } else if (topic == command_topic) {
        if (m.getDataType() == "oril_msgs/ActionCommand") {
          const auto msg = m.instantiate<oril_msgs::ActionCommand>();
          for (size_t j = 0; j < msg->name.size() && j < msg->velocity.size();
               ++j) {
            command.Add(msg->name[j], t, msg->velocity[j]);
          }
        } else if (m.getDataType() == "std_msgs/Float64MultiArray") {
          const auto msg = m.instantiate<std_msgs::Float64MultiArray>();
          for (size_t j = 0; j < msg->data.size(); ++j) {
            command.Add("data[" + std::to_string(j) + "]", t, msg->data[j]);
          }
        } else if (const auto deg = KinovaJointVelocityDeg(m)) {
          for (size_t j = 0; j < deg->size(); ++j) {
            command.Add("joint" + std::to_string(j + 1) + " [deg/s]", t,
                        (*deg)[j]);
          }
        }
      } else if ((topic == "reward" || topic == "/reward") &&
                 m.getDataType() == "std_msgs/Float32") {
        reward.Add("R", t, m.instantiate<std_msgs::Float32>()->data);
      } else {
        continue;
      }
      t0 = std::min(t0, t);
      t1 = std::max(t1, t);
    }
    const int wanted = std::max(1, options.frames);
    for (int k = 0; k < wanted && !image_times.empty(); ++k) {
      const double t =
          image_times.front() + (image_times.back() - image_times.front()) *
                                    (wanted == 1 ? 0.0 : k / (wanted - 1.0));
      rosbag::View at(bag, rosbag::TopicQuery(image_topic),
                      ros::Time(std::max(0.0, t)));
      for (const rosbag::MessageInstance& m : at) {
        cv::Mat bgr = Decode(m);
        if (!bgr.empty()) frames.push_back({m.getTime().toSec(), bgr});
        break;
      }
    }
  } catch (const rosbag::BagException& error) {
    throw std::runtime_error(bag_path + ": " + error.what());
  }
  if (frames.empty() && joints.names.empty() && command.names.empty()) {
    throw std::runtime_error(bag_path +
                             ": no camera, joint state or command to preview");
  }
  PreviewContents contents;
  const int width = std::max(400, options.width);
  const int tile = frames.empty() ? 0 : width / static_cast<int>(frames.size());
  int strip = 0;
  if (!frames.empty()) {
    strip =
        tile * frames.front().bgr.rows / std::max(1, frames.front().bgr.cols);
  }
  const int panels = (joints.names.empty() ? 0 : 1) +
                     (command.names.empty() ? 0 : 1) +
                     (reward.names.empty() ? 0 : 1);
  cv::Mat canvas(40 + strip + panels * kPanelHeight, width, CV_8UC3,
                 kBackground);
  cv::putText(canvas, bag_path, {8, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kInk, 1,
              cv::LINE_AA);
  for (size_t k = 0; k < frames.size(); ++k) {
    cv::Mat resized;
    cv::resize(frames[k].bgr, resized, {tile, strip}, 0, 0,
               tile < frames[k].bgr.cols ? cv::INTER_AREA : cv::INTER_NEAREST);
    resized.copyTo(
        canvas(cv::Rect(static_cast<int>(k) * tile, 40, tile, strip)));
    cv::putText(canvas, Label(frames[k].t - t0) + " s",
                {static_cast<int>(k) * tile + 4, 40 + strip - 6},
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
  }
  int top = 40 + strip;
  if (!joints.names.empty()) {
    DrawPanel(&canvas, top, "joint positions (" + joints_topic + ")", joints,
              t0, t1);
    top += kPanelHeight;
  }
  if (!command.names.empty()) {
    DrawPanel(&canvas, top, "commands (" + command_topic + ")", command, t0,
              t1);
    top += kPanelHeight;
  }
  if (!reward.names.empty()) {
    DrawPanel(&canvas, top, "learned reward (reward)", reward, t0, t1);
  }
  bool written = false;
  try {
    written = cv::imwrite(png_path, canvas);
  } catch (const cv::Exception&) {
    written = false;  // e.g. no PNG extension: named below
  }
  if (!written) {
    throw std::runtime_error(png_path + ": cannot write the preview PNG");
  }
  contents.frames = static_cast<int>(frames.size());
  contents.joints = static_cast<int>(joints.names.size());
  contents.command_dimensions = static_cast<int>(command.names.size());
  contents.reward = !reward.names.empty();
  contents.height = canvas.rows;
  return contents;
}

}  // namespace oril_recorder
