#include "oril_learning/ros/msg_conversion.h"

#include <cmath>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace oril_learning {
namespace {

float Finite(double value, const std::string& what) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument("non-finite value " + std::to_string(value) +
                                " in " + what);
  }
  return static_cast<float>(value);
}

// The values as floats; throws naming the first non-finite one.
template <typename T>
std::vector<float> FiniteValues(const std::vector<T>& values) {
  std::vector<float> out;
  out.reserve(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    out.push_back(Finite(values[i], "data[" + std::to_string(i) + "]"));
  }
  return out;
}

// Index of each wanted name in `names`, or throws naming the missing one.
std::vector<size_t> IndicesOf(const std::vector<std::string>& names,
                              const std::vector<std::string>& wanted,
                              const std::string& what) {
  std::vector<size_t> indices;
  indices.reserve(wanted.size());
  for (const std::string& name : wanted) {
    size_t i = 0;
    while (i < names.size() && names[i] != name) ++i;
    if (i == names.size()) {
      std::string present;
      for (const std::string& n : names)
        present += (present.empty() ? "" : ", ") + n;
      throw std::invalid_argument(what + " has no joint '" + name +
                                  "' (it names: " + present + ")");
    }
    indices.push_back(i);
  }
  return indices;
}

const std::vector<double>& JointStateField(const sensor_msgs::JointState& state,
                                           const std::string& field) {
  if (field == "position") return state.position;
  if (field == "velocity") return state.velocity;
  if (field == "effort") return state.effort;
  throw std::invalid_argument("unknown JointState field '" + field + "'");
}

// OpenCV conversion code to RGB for an encoding and its channel count.
struct Encoding {
  int cv_type;
  int to_rgb;  // -1: already rgb8
};

Encoding EncodingOf(const std::string& encoding) {
  if (encoding == "rgb8") return {CV_8UC3, -1};
  if (encoding == "bgr8") return {CV_8UC3, cv::COLOR_BGR2RGB};
  if (encoding == "rgba8") return {CV_8UC4, cv::COLOR_RGBA2RGB};
  if (encoding == "bgra8") return {CV_8UC4, cv::COLOR_BGRA2RGB};
  if (encoding == "mono8") return {CV_8UC1, cv::COLOR_GRAY2RGB};
  throw std::invalid_argument("image encoding '" + encoding +
                              "' is not supported (expected rgb8, bgr8, "
                              "rgba8, bgra8 or mono8)");
}

void AppendPose(double x, double y, double z, double qx, double qy, double qz,
                double qw, const std::string& what, std::vector<float>* out) {
  // q and -q are one rotation: keep the one with qw >= 0, so the network
  // never sees a sign flip of the same orientation.
  const double sign = qw < 0.0 ? -1.0 : 1.0;
  for (const double v : {x, y, z, sign * qx, sign * qy, sign * qz, sign * qw}) {
    out->push_back(Finite(v, what));
  }
}

// rgb8 `rgb` resized to width x height [px] (cv::INTER_AREA; the same for
// raw and compressed images), row-major.
std::vector<uint8_t> SizedRgb(const cv::Mat& rgb, int width, int height) {
  cv::Mat sized;
  if (rgb.cols == width && rgb.rows == height) {
    sized = rgb;
  } else {
    cv::resize(rgb, sized, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  }
  std::vector<uint8_t> out(static_cast<size_t>(width) * height * 3);
  for (int row = 0; row < height; ++row) {
    const uint8_t* line = sized.ptr<uint8_t>(row);
    std::copy(line, line + width * 3, out.begin() + row * width * 3);
  }
  return out;
}

}  // namespace

std::vector<uint8_t> ImageToRgb(const sensor_msgs::Image& image, int width,
                                int height) {
  const Encoding encoding = EncodingOf(image.encoding);
  const size_t channels = CV_MAT_CN(encoding.cv_type);
  if (image.width == 0 || image.height == 0 ||
      image.step < image.width * channels ||
      image.data.size() < static_cast<size_t>(image.step) * image.height) {
    throw std::invalid_argument(
        "image of " + std::to_string(image.width) + "x" +
        std::to_string(image.height) + " " + image.encoding + " with step " +
        std::to_string(image.step) + " holds " +
        std::to_string(image.data.size()) + " bytes: inconsistent");
  }
  // A view of the message's bytes; OpenCV copies only when it converts.
  const cv::Mat source(static_cast<int>(image.height),
                       static_cast<int>(image.width), encoding.cv_type,
                       const_cast<uint8_t*>(image.data.data()), image.step);
  cv::Mat rgb;
  if (encoding.to_rgb < 0) {
    rgb = source;
  } else {
    cv::cvtColor(source, rgb, encoding.to_rgb);
  }
  return SizedRgb(rgb, width, height);
}

std::vector<uint8_t> CompressedImageToRgb(
    const sensor_msgs::CompressedImage& image, int width, int height) {
  if (image.data.empty()) {
    throw std::invalid_argument("compressed image ('" + image.format +
                                "') holds no data");
  }
  // jpeg or png, whatever `format` says (image_transport writes e.g.
  // "bgr8; jpeg compressed bgr8"): the bytes tell.
  const cv::Mat bytes(1, static_cast<int>(image.data.size()), CV_8UC1,
                      const_cast<uint8_t*>(image.data.data()));
  const cv::Mat bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
  if (bgr.empty()) {
    throw std::invalid_argument("compressed image ('" + image.format + "', " +
                                std::to_string(image.data.size()) +
                                " bytes) does not decode as jpeg or png");
  }
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return SizedRgb(rgb, width, height);
}

std::vector<float> JointStateToVector(const sensor_msgs::JointState& state,
                                      const std::vector<std::string>& joints,
                                      const std::vector<std::string>& fields) {
  const std::vector<size_t> indices =
      IndicesOf(state.name, joints, "JointState");
  std::vector<float> out;
  out.reserve(joints.size() * fields.size());
  for (const std::string& field : fields) {
    const std::vector<double>& values = JointStateField(state, field);
    if (values.size() != state.name.size()) {
      throw std::invalid_argument("JointState field '" + field + "' has " +
                                  std::to_string(values.size()) +
                                  " entries for " +
                                  std::to_string(state.name.size()) + " names");
    }
    for (size_t j = 0; j < joints.size(); ++j) {
      out.push_back(Finite(values[indices[j]], field + " of " + joints[j]));
    }
  }
  return out;
}

std::vector<float> PoseArrayToVector(const geometry_msgs::PoseArray& poses) {
  std::vector<float> out;
  out.reserve(poses.poses.size() * 7);
  for (size_t i = 0; i < poses.poses.size(); ++i) {
    const geometry_msgs::Pose& p = poses.poses[i];
    AppendPose(p.position.x, p.position.y, p.position.z, p.orientation.x,
               p.orientation.y, p.orientation.z, p.orientation.w,
               "pose " + std::to_string(i), &out);
  }
  return out;
}

std::vector<float> TransformToVector(
    const geometry_msgs::TransformStamped& transform, bool rotation) {
  const auto& t = transform.transform.translation;
  const auto& q = transform.transform.rotation;
  std::vector<float> out;
  out.reserve(7);
  AppendPose(t.x, t.y, t.z, q.x, q.y, q.z, q.w,
             "transform " + transform.header.frame_id + " -> " +
                 transform.child_frame_id,
             &out);
  if (!rotation) out.resize(3);
  return out;
}

std::vector<float> MultiArrayToVector(
    const std_msgs::Float64MultiArray& array) {
  return FiniteValues(array.data);
}

std::vector<float> MultiArrayToVector(
    const std_msgs::Float32MultiArray& array) {
  return FiniteValues(array.data);
}

std::vector<float> ActionFromCommand(const oril_msgs::ActionCommand& command,
                                     const std::vector<std::string>& joints) {
  if (command.velocity.size() != command.name.size()) {
    throw std::invalid_argument(
        "ActionCommand has " + std::to_string(command.name.size()) +
        " names but " + std::to_string(command.velocity.size()) +
        " velocities");
  }
  const std::vector<size_t> indices =
      IndicesOf(command.name, joints, "ActionCommand");
  std::vector<float> out;
  out.reserve(joints.size());
  for (size_t j = 0; j < joints.size(); ++j) {
    out.push_back(
        Finite(command.velocity[indices[j]], "velocity of " + joints[j]));
  }
  return out;
}

std::vector<float> ActionFromMultiArray(
    const std_msgs::Float64MultiArray& command,
    const std::vector<std::string>& joints) {
  if (command.data.size() != joints.size()) {
    throw std::invalid_argument(
        "Float64MultiArray command has " + std::to_string(command.data.size()) +
        " values for " + std::to_string(joints.size()) + " configured joints");
  }
  return MultiArrayToVector(command);
}

std::vector<float> ActionFromKinovaJointVelocity(
    const std::vector<uint8_t>& serialized, size_t joints) {
  constexpr size_t kValues = 7;
  if (serialized.size() != kValues * sizeof(float) || joints > kValues) {
    throw std::invalid_argument(
        "kinova_msgs/JointVelocity of " + std::to_string(serialized.size()) +
        " bytes (28 expected) for " + std::to_string(joints) + " joints");
  }
  constexpr double kRadPerDeg = M_PI / 180.0;
  std::vector<float> out(joints);
  for (size_t j = 0; j < joints; ++j) {
    float deg = 0.0f;
    std::memcpy(&deg, serialized.data() + j * sizeof(float), sizeof(float));
    if (!std::isfinite(deg)) {
      throw std::invalid_argument("kinova_msgs/JointVelocity joint" +
                                  std::to_string(j + 1) + " is not finite");
    }
    out[j] = static_cast<float>(deg * kRadPerDeg);
  }
  return out;
}

std::vector<float> ActionFromJointState(const sensor_msgs::JointState& command,
                                        const std::vector<std::string>& joints,
                                        const std::string& field) {
  return JointStateToVector(command, joints, {field});
}

oril_msgs::ActionCommand ToActionCommand(
    const std::vector<double>& values, const std::vector<std::string>& joints) {
  if (values.size() != joints.size()) {
    throw std::invalid_argument("action has " + std::to_string(values.size()) +
                                " values for " + std::to_string(joints.size()) +
                                " joints");
  }
  oril_msgs::ActionCommand command;
  command.name = joints;
  command.velocity = values;
  return command;
}

}  // namespace oril_learning
