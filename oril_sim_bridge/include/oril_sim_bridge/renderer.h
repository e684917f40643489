// Headless offscreen rendering of the scene's "front" camera through EGL:
// a surfaceless display (Mesa's software rasteriser on machines without a
// GPU), else an EGL device (a GPU driver), else the default display.
// ROS-free. One Renderer per thread; it owns its EGL context, and shares
// the process's display with the other Renderers (the last one ends it).
#ifndef ORIL_SIM_BRIDGE_RENDERER_H_
#define ORIL_SIM_BRIDGE_RENDERER_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace oril_sim_bridge {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Renderer {
 public:
  // Image size [px]; must not exceed the model's offscreen buffer
  // (SceneOptions::image_width/height). Throws RenderError when no EGL
  // display or context can be made.
  Renderer(int width, int height, const std::string& camera = "front");
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders the camera; `rgb` gets width x height x 3 bytes, rows top-left
  // first (sensor_msgs/Image order).
  void Render(const mjModel* model, mjData* data,
              std::vector<std::uint8_t>* rgb);

  int width() const { return width_; }
  int height() const { return height_; }
  // Which EGL route was taken: "surfaceless", "device" or "default".
  const std::string& platform() const { return platform_; }

 private:
  void Bind(const mjModel* model);

  int width_;
  int height_;
  std::string camera_name_;
  std::string platform_;
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  const mjModel* bound_ = nullptr;
  int camera_id_ = -1;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_gl_;
  std::vector<std::uint8_t> buffer_;
};

}  // namespace oril_sim_bridge

#endif  // ORIL_SIM_BRIDGE_RENDERER_H_
