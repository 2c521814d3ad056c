// ViewerWindow: imc-viewer's one desktop window (docs/nats.md): the Scene drawn as the
// live programs draw it (view/ SceneDrawer: mesh, shelf, info screen, environment) from
// a free camera, not from a DAVE screen. Keys: W/S forward and back, A/D sideways, Q/E
// down and up, the arrows or the left mouse button turn; Shift is faster. Single
// thread (the GL context's). Not on the replicated path: it reads the Scene only.
#pragma once

#include <memory>
#include <string>

#include "base/error.h"
#include "config/config.h"
#include "replica/scene.h"

namespace imc::viewer {

// The free camera: a position and a heading, moved by the keys. Pure math.
struct FreeCamera {
  float x = 0.0f, y = 1.6f, z = 3.2f;  // metres, room frame: in front of the front screen
  float yaw_deg = 0.0f;                // 0: looking along -z (at the front screen)
  float pitch_deg = -10.0f;
  // Moves by `forward`, `right`, `up` metres (along the heading, level) and turns.
  void move(float forward, float right, float up, float turn_deg, float tilt_deg);
  void direction(float& dx, float& dy, float& dz) const;
};

struct ViewerOptions {
  int width = 1280, height = 800;
  bool visible = true;
  std::string screenshot;  // the last frame as a PNG (empty: none)
  FreeCamera camera;
};

class ViewerWindow {
 public:
  static base::Result<std::unique_ptr<ViewerWindow>> create(const config::Config& config,
                                                            const ViewerOptions& options);
  ~ViewerWindow();
  // One frame (input, camera, draw, swap); false once the window was closed. `last`:
  // the final frame, its screenshot written (final_status()).
  bool show(const replica::Scene& scene, bool last);
  void applied(const replica::Scene& scene);  // gallery thumbnails (SceneDrawer::on_applied)
  [[nodiscard]] const base::Status& final_status() const { return final_status_; }
  [[nodiscard]] const FreeCamera& camera() const;

 private:
  struct Impl;
  explicit ViewerWindow(std::unique_ptr<Impl> impl);
  void draw(const replica::Scene& scene);
  std::unique_ptr<Impl> impl_;
  base::Status final_status_ = base::Ok{};
};

}  // namespace imc::viewer
