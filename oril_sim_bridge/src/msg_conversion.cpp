#include "oril_sim_bridge/msg_conversion.h"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace oril_sim_bridge {
namespace {

// A frame of the tf tree: position and rotation (row-major) in the world.
struct Frame {
  std::string name;
  double pos[3];
  double mat[9];
};

Frame BodyFrame(const mjModel* m, const mjData* d, const char* body) {
  const int id = mj_name2id(m, mjOBJ_BODY, body);
  Frame f{body, {}, {}};
  for (int i = 0; i < 3; ++i) f.pos[i] = d->xpos[3 * id + i];
  for (int i = 0; i < 9; ++i) f.mat[i] = d->xmat[9 * id + i];
  return f;
}

geometry_msgs::TransformStamped Relative(const Frame& parent,
                                         const Frame& child,
                                         const ros::Time& stamp) {
  // R = Rp^T Rc, t = Rp^T (pc - pp).
  double r[9], t[3], diff[3];
  for (int i = 0; i < 3; ++i) diff[i] = child.pos[i] - parent.pos[i];
  mju_mulMatTVec(t, parent.mat, diff, 3, 3);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k)
        s += parent.mat[3 * k + i] * child.mat[3 * k + j];
      r[3 * i + j] = s;
    }
  }
  double q[4];
  mju_mat2Quat(q, r);
  geometry_msgs::TransformStamped out;
  out.header.stamp = stamp;
  out.header.frame_id = parent.name;
  out.child_frame_id = child.name;
  out.transform.translation.x = t[0];
  out.transform.translation.y = t[1];
  out.transform.translation.z = t[2];
  out.transform.rotation.w = q[0];
  out.transform.rotation.x = q[1];
  out.transform.rotation.y = q[2];
  out.transform.rotation.z = q[3];
  return out;
}

}  // namespace

sensor_msgs::JointState ToJointState(const AgentObservation& obs,
                                     const ros::Time& stamp,
                                     const std::string& frame_prefix) {
  sensor_msgs::JointState msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = oril_msgs::RobotFrame(frame_prefix, kBaseFrame);
  msg.name.assign(kJointNames.begin(), kJointNames.end());
  msg.position.assign(obs.position.begin(), obs.position.end());
  msg.velocity.assign(obs.velocity.begin(), obs.velocity.end());
  return msg;
}

geometry_msgs::PoseArray ToPoseArray(const std::vector<Pose>& objects,
                                     const ros::Time& stamp,
                                     const std::string& frame_prefix) {
  geometry_msgs::PoseArray msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = oril_msgs::RobotFrame(frame_prefix, kWorldFrame);
  for (const Pose& p : objects) {
    geometry_msgs::Pose pose;
    pose.position.x = p.position[0];
    pose.position.y = p.position[1];
    pose.position.z = p.position[2];
    pose.orientation.w = p.orientation[0];
    pose.orientation.x = p.orientation[1];
    pose.orientation.y = p.orientation[2];
    pose.orientation.z = p.orientation[3];
    msg.poses.push_back(pose);
  }
  return msg;
}

std::string FromMessages(Task task, int step,
                         const sensor_msgs::JointState& joints,
                         const geometry_msgs::PoseArray& objects,
                         AgentObservation* obs) {
  obs->task = task;
  obs->step = step;
  for (int i = 0; i < kNumJoints; ++i) {
    std::size_t k = 0;
    while (k < joints.name.size() && joints.name[k] != kJointNames[i]) ++k;
    if (k == joints.name.size() || k >= joints.position.size()) {
      return std::string("joint_states lacks ") + kJointNames[i];
    }
    obs->position[i] = joints.position[k];
    obs->velocity[i] = k < joints.velocity.size() ? joints.velocity[k] : 0.0;
  }
  obs->objects.clear();
  for (const auto& pose : objects.poses) {
    Pose p;
    p.position = {pose.position.x, pose.position.y, pose.position.z};
    p.orientation = {pose.orientation.w, pose.orientation.x, pose.orientation.y,
                     pose.orientation.z};
    obs->objects.push_back(p);
  }
  if (obs->objects.size() != ObjectNames(task).size()) {
    return "object_poses has " + std::to_string(obs->objects.size()) +
           " poses; task " + TaskName(task) + " has " +
           std::to_string(ObjectNames(task).size());
  }
  return "";
}

std::vector<CameraTopics> SceneCameras(bool side_camera) {
  if (side_camera) return {kFrontCamera, kSideCamera};
  return {kFrontCamera};
}

const CameraTopics* CameraOfImageTopic(const std::string& topic) {
  const auto ends_with = [&topic](const std::string& name) {
    return topic == name || (topic.size() > name.size() &&
                             topic.compare(topic.size() - name.size() - 1,
                                           std::string::npos, "/" + name) == 0);
  };
  for (const CameraTopics* camera : {&kFrontCamera, &kSideCamera}) {
    if (ends_with(camera->image) || ends_with(camera->compressed)) {
      return camera;
    }
  }
  return nullptr;
}

sensor_msgs::Image ToImage(const std::vector<std::uint8_t>& rgb, int width,
                           int height, const ros::Time& stamp,
                           const std::string& frame_prefix,
                           const std::string& frame) {
  sensor_msgs::Image msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = oril_msgs::RobotFrame(frame_prefix, frame);
  msg.width = width;
  msg.height = height;
  msg.encoding = "rgb8";
  msg.is_bigendian = 0;
  msg.step = width * 3;
  msg.data = rgb;
  return msg;
}

sensor_msgs::CompressedImage ToCompressedImage(
    const std::vector<std::uint8_t>& rgb, int width, int height,
    const ros::Time& stamp, const std::string& format, int jpeg_quality,
    const std::string& frame_prefix, const std::string& frame) {
  if (format != "jpeg" && format != "png") {
    throw std::invalid_argument(
        "compressed image format must be jpeg or "
        "png, not '" +
        format + "'");
  }
  const cv::Mat view(height, width, CV_8UC3,
                     const_cast<std::uint8_t*>(rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  sensor_msgs::CompressedImage msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = oril_msgs::RobotFrame(frame_prefix, frame);
  // As image_transport's compressed plugin names it.
  msg.format = "rgb8; " + format + " compressed bgr8";
  const std::vector<int> params =
      format == "jpeg"
          ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, jpeg_quality}
          : std::vector<int>{};
  if (!cv::imencode("." + format, bgr, msg.data, params)) {
    throw std::runtime_error("OpenCV could not encode the camera image as " +
                             format);
  }
  return msg;
}

sensor_msgs::CameraInfo ToCameraInfo(double fovy_deg, int width, int height,
                                     const ros::Time& stamp,
                                     const std::string& frame_prefix,
                                     const std::string& frame) {
  sensor_msgs::CameraInfo msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = oril_msgs::RobotFrame(frame_prefix, frame);
  msg.width = width;
  msg.height = height;
  msg.distortion_model = "plumb_bob";
  msg.D.assign(5, 0.0);
  const double f = 0.5 * height / std::tan(0.5 * fovy_deg * M_PI / 180.0);
  const double cx = 0.5 * width, cy = 0.5 * height;
  msg.K = {f, 0, cx, 0, f, cy, 0, 0, 1};
  msg.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  msg.P = {f, 0, cx, 0, 0, f, cy, 0, 0, 0, 1, 0};
  return msg;
}

namespace {

// Depth first below `body`: the arm's bodies in parent-before-child order.
void Subtree(const mjModel* m, int body, std::vector<int>* out) {
  for (int child = 0; child < m->nbody; ++child) {
    if (child == body || m->body_parentid[child] != body) continue;
    out->push_back(child);
    Subtree(m, child, out);
  }
}

void Prefix(const std::string& frame_prefix,
            std::vector<geometry_msgs::TransformStamped>* tfs) {
  if (frame_prefix.empty()) return;
  for (geometry_msgs::TransformStamped& t : *tfs) {
    t.header.frame_id = oril_msgs::RobotFrame(frame_prefix, t.header.frame_id);
    t.child_frame_id = oril_msgs::RobotFrame(frame_prefix, t.child_frame_id);
  }
}

}  // namespace

std::vector<geometry_msgs::TransformStamped> ArmTransforms(
    const mjModel* m, const mjData* d, const ros::Time& stamp,
    const std::string& frame_prefix) {
  std::vector<geometry_msgs::TransformStamped> out;
  std::vector<int> bodies;
  Subtree(m, mj_name2id(m, mjOBJ_BODY, kBaseFrame), &bodies);
  for (const int body : bodies) {
    if (m->body_jntnum[body] == 0) continue;  // fixed: StaticTransforms
    const int parent = m->body_parentid[body];
    out.push_back(Relative(BodyFrame(m, d, mj_id2name(m, mjOBJ_BODY, parent)),
                           BodyFrame(m, d, mj_id2name(m, mjOBJ_BODY, body)),
                           stamp));
  }
  Prefix(frame_prefix, &out);
  return out;
}

std::vector<geometry_msgs::TransformStamped> StaticTransforms(
    const mjModel* m, const mjData* d, const ros::Time& stamp,
    const std::string& frame_prefix, bool with_arm) {
  std::vector<geometry_msgs::TransformStamped> out;
  Frame world{kWorldFrame, {0, 0, 0}, {1, 0, 0, 0, 1, 0, 0, 0, 1}};
  const Frame base = BodyFrame(m, d, kBaseFrame);
  out.push_back(Relative(world, base, stamp));
  if (with_arm) {
    std::vector<int> bodies;
    Subtree(m, mj_name2id(m, mjOBJ_BODY, kBaseFrame), &bodies);
    bodies.insert(bodies.begin(), mj_name2id(m, mjOBJ_BODY, kBaseFrame));
    for (const int body : bodies) {
      const Frame frame = BodyFrame(m, d, mj_id2name(m, mjOBJ_BODY, body));
      if (body != bodies.front() && m->body_jntnum[body] == 0) {
        out.push_back(Relative(
            BodyFrame(m, d, mj_id2name(m, mjOBJ_BODY, m->body_parentid[body])),
            frame, stamp));
      }
      // Sites are fixed in their body: the tool frame (ArmUrdf's fixed
      // joint of the same name).
      for (int s = 0; s < m->nsite; ++s) {
        if (m->site_bodyid[s] != body) continue;
        Frame site{mj_id2name(m, mjOBJ_SITE, s), {}, {}};
        for (int i = 0; i < 3; ++i) site.pos[i] = d->site_xpos[3 * s + i];
        for (int i = 0; i < 9; ++i) site.mat[i] = d->site_xmat[9 * s + i];
        out.push_back(Relative(frame, site, stamp));
      }
    }
  }
  // MuJoCo cameras look along -z with y up; the optical frame looks along
  // +z with y down: flip y and z.
  for (const CameraTopics* topics : {&kFrontCamera, &kSideCamera}) {
    const int cam = mj_name2id(m, mjOBJ_CAMERA, topics->camera);
    if (cam < 0) continue;  // a scene without the side camera
    Frame camera{topics->frame, {}, {}};
    for (int i = 0; i < 3; ++i) camera.pos[i] = d->cam_xpos[3 * cam + i];
    for (int r = 0; r < 3; ++r) {
      camera.mat[3 * r + 0] = d->cam_xmat[9 * cam + 3 * r + 0];
      camera.mat[3 * r + 1] = -d->cam_xmat[9 * cam + 3 * r + 1];
      camera.mat[3 * r + 2] = -d->cam_xmat[9 * cam + 3 * r + 2];
    }
    out.push_back(Relative(world, camera, stamp));
  }
  out.push_back(Relative(world, BodyFrame(m, d, kBasketFrame), stamp));
  Prefix(frame_prefix, &out);
  return out;
}

std::vector<geometry_msgs::TransformStamped> SimulatorTransforms(
    const Simulator& sim, const ros::Time& stamp,
    const std::string& frame_prefix, bool with_arm) {
  std::vector<geometry_msgs::TransformStamped> out;
  if (with_arm)
    out = ArmTransforms(sim.model(), sim.data(), stamp, frame_prefix);
  for (const auto& [frame, pose] :
       {std::pair<const char*, Pose>{kObjectFrame, sim.ObjectPose()},
        std::pair<const char*, Pose>{kGoalFrame, sim.GoalPose()}}) {
    geometry_msgs::TransformStamped t;
    t.header.stamp = stamp;
    t.header.frame_id = oril_msgs::RobotFrame(frame_prefix, kWorldFrame);
    t.child_frame_id = oril_msgs::RobotFrame(frame_prefix, frame);
    t.transform.translation.x = pose.position[0];
    t.transform.translation.y = pose.position[1];
    t.transform.translation.z = pose.position[2];
    t.transform.rotation.w = pose.orientation[0];
    t.transform.rotation.x = pose.orientation[1];
    t.transform.rotation.y = pose.orientation[2];
    t.transform.rotation.z = pose.orientation[3];
    out.push_back(t);
  }
  return out;
}

}  // namespace oril_sim_bridge
