#include "oril_sim_bridge/renderer.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>

namespace oril_sim_bridge {
namespace {

std::string ToHex(EGLint value) {
  char text[16];
  std::snprintf(text, sizeof(text), "%04x", static_cast<unsigned>(value));
  return text;
}

// Scene capacity (geoms) of the abstract scene.
constexpr int kMaxGeoms = 500;

EGLDisplay OpenDisplay(std::string* platform) {
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display != nullptr) {
    EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA,
                                              EGL_DEFAULT_DISPLAY, nullptr);
    if (display != EGL_NO_DISPLAY && eglInitialize(display, nullptr, nullptr)) {
      *platform = "surfaceless";
      return display;
    }
    auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(
        eglGetProcAddress("eglQueryDevicesEXT"));
    EGLDeviceEXT devices[8];
    EGLint count = 0;
    if (query_devices != nullptr && query_devices(8, devices, &count) &&
        count > 0) {
      display =
          get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
      if (display != EGL_NO_DISPLAY &&
          eglInitialize(display, nullptr, nullptr)) {
        *platform = "device";
        return display;
      }
    }
  }
  EGLDisplay display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (display != EGL_NO_DISPLAY && eglInitialize(display, nullptr, nullptr)) {
    *platform = "default";
    return display;
  }
  throw RenderError(
      "EGL: no display (tried surfaceless Mesa, EGL devices, the default "
      "display); install libegl1-mesa-dev and libgl1-mesa-dri");
}

// eglInitialize and eglTerminate are not counted (EGL 1.5): the display
// is the same for every Renderer of the process, so a Renderer that
// terminated it would pull it from under the others (two cameras, one
// Renderer each). The Renderers of a display are counted here instead,
// and the last one terminates it.
std::mutex display_mutex;
std::map<EGLDisplay, int> display_users;

EGLDisplay AcquireDisplay(std::string* platform) {
  std::lock_guard<std::mutex> lock(display_mutex);
  EGLDisplay display = OpenDisplay(platform);
  ++display_users[display];
  return display;
}

void ReleaseDisplay(EGLDisplay display) {
  std::lock_guard<std::mutex> lock(display_mutex);
  auto user = display_users.find(display);
  if (user == display_users.end() || --user->second > 0) return;
  display_users.erase(user);
  eglTerminate(display);
}

}  // namespace

Renderer::Renderer(int width, int height, const std::string& camera)
    : width_(width), height_(height), camera_name_(camera) {
  if (width <= 0 || height <= 0)
    throw RenderError("image size must be positive");
  // Mesa's llvmpipe (the software renderer of a machine without a GPU)
  // splits each frame into tiles for its own threads: for our small frames
  // the two thread hand-offs per frame cost more than the work, and on 2
  // cores those threads compete with the lockstep loop. Rendering in the
  // calling thread gave 1.5-2x the frames/s (sim_benchmark, README). A
  // user's own LP_NUM_THREADS wins; other drivers ignore the variable.
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
  EGLDisplay display = AcquireDisplay(&platform_);
  display_ = display;
  // Surfaceless displays offer pbuffer (or no-surface) configs only.
  EGLConfig config;
  EGLint configs = 0;
  for (EGLint surface : {EGLint{EGL_PBUFFER_BIT}, EGLint{EGL_DONT_CARE}}) {
    const EGLint attributes[] = {
        EGL_SURFACE_TYPE, surface, EGL_RED_SIZE,        8,
        EGL_GREEN_SIZE,   8,       EGL_BLUE_SIZE,       8,
        EGL_DEPTH_SIZE,   24,      EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
        EGL_NONE};
    if (eglChooseConfig(display, attributes, &config, 1, &configs) &&
        configs > 0)
      break;
  }
  if (configs < 1) {
    ReleaseDisplay(display);
    throw RenderError("EGL: no RGB8 + depth24 OpenGL config");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    ReleaseDisplay(display);
    throw RenderError("EGL: cannot bind the OpenGL API");
  }
  EGLContext context =
      eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT ||
      !eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    ReleaseDisplay(display);
    throw RenderError("EGL: cannot make a pbuffer-less OpenGL context current");
  }
  context_ = context;
  mjv_defaultScene(&scene_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_gl_);
  buffer_.resize(static_cast<std::size_t>(width_) * height_ * 3);
}

Renderer::~Renderer() {
  if (bound_ != nullptr) {
    mjr_freeContext(&context_gl_);
    mjv_freeScene(&scene_);
  }
  EGLDisplay display = display_;
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display, static_cast<EGLContext>(context_));
  ReleaseDisplay(display);
}

void Renderer::Bind(const mjModel* model) {
  if (model == bound_) return;
  if (bound_ != nullptr) {
    mjr_freeContext(&context_gl_);
    mjv_freeScene(&scene_);
  }
  if (model->vis.global.offwidth < width_ ||
      model->vis.global.offheight < height_) {
    throw RenderError("model's offscreen buffer is smaller than the image");
  }
  camera_id_ = mj_name2id(model, mjOBJ_CAMERA, camera_name_.c_str());
  if (camera_id_ < 0)
    throw RenderError("model has no camera '" + camera_name_ + "'");
  mjv_makeScene(model, &scene_, kMaxGeoms);
  mjr_makeContext(model, &context_gl_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_gl_);
  camera_.type = mjCAMERA_FIXED;
  camera_.fixedcamid = camera_id_;
  bound_ = model;
}

void Renderer::Render(const mjModel* model, mjData* data,
                      std::vector<std::uint8_t>* rgb) {
  if (eglGetCurrentContext() != static_cast<EGLContext>(context_) &&
      !eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE,
                      static_cast<EGLContext>(context_))) {
    throw RenderError("EGL: cannot make the '" + camera_name_ +
                      "' camera's context current (error 0x" +
                      ToHex(eglGetError()) + ")");
  }
  Bind(model);
  mjv_updateScene(model, data, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, &scene_, &context_gl_);
  mjr_readPixels(buffer_.data(), nullptr, viewport, &context_gl_);
  // OpenGL rows run bottom-up; images are top-left first.
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  rgb->resize(row * height_);
  for (int y = 0; y < height_; ++y) {
    std::memcpy(rgb->data() + row * y, buffer_.data() + row * (height_ - 1 - y),
                row);
  }
}

}  // namespace oril_sim_bridge
