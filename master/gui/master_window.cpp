#include "master/gui/master_window.h"

// epoxy/gl.h before anything that may include GL/gl.h (GLFW does).
#include <epoxy/gl.h>

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "master/gui/joystick.h"
#include "master/gui/object_list.h"
#include "render/audio.h"
#include "render/camera.h"
#include "render/gl_context.h"
#include "render/gui_backend.h"
#include "render/image.h"
#include "render/mesh_thumbnail.h"
#include "render/offscreen.h"
#include "view/live_view.h"

namespace imc::master::gui {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kHistory = 120;  // info bar samples (about a minute at 2 Hz)
constexpr double kSampleEveryS = 0.5;
constexpr double kFrameBudgetMs = 1000.0 / 60.0;

render::Pose to_render(const Pose& p) {
  render::Pose r;
  r.position = {static_cast<float>(p.position[0]), static_cast<float>(p.position[1]),
                static_cast<float>(p.position[2])};
  r.orientation = glm::quat(static_cast<float>(p.rotation[0]), static_cast<float>(p.rotation[1]),
                            static_cast<float>(p.rotation[2]), static_cast<float>(p.rotation[3]));
  return r;
}

}  // namespace

struct MasterWindow::Impl {
  config::Config config;
  MasterWindowOptions options;
  std::unique_ptr<render::GlContext> context;
  std::unique_ptr<view::SceneDrawer> drawer;
  std::uint64_t no_picture_seq = 0;  // a save whose mesh changed before its picture was drawn
  std::unique_ptr<render::GuiBackend> backend;
  render::MasterGui gui;
  render::MasterGuiState state;
  std::unique_ptr<render::Audio> audio;
  std::unique_ptr<render::Offscreen> offscreen;  // thumbnails, made on the first save
  JoystickAdopter joystick;
  bool joystick_present = false;
  std::vector<int> keys;  // GLFW key codes pressed since the last frame
  bool camera_view = false;
  std::size_t log_seen = 0;
  bool last_was_action = false;
  glm::vec3 last_wand{0.0f};
  bool screenshot_pending = false;
  int screenshot_count = 0;
  std::vector<LogLine> log;
  Clock::time_point start = Clock::now();
  Clock::time_point last_sample = Clock::now();
  std::uint64_t sample_tx = 0, sample_rx = 0;
  double sample_busy_ms = 0.0;
  std::uint64_t sample_frames = 0;
};

namespace {
void on_key(GLFWwindow* w, int key, int /*scancode*/, int action, int mods) {
  auto* impl = static_cast<MasterWindow::Impl*>(glfwGetWindowUserPointer(w));
  if (impl == nullptr || action != GLFW_PRESS) return;
  impl->keys.push_back((mods & GLFW_MOD_CONTROL) != 0 ? key | kCtrlKey : key);
}
}  // namespace

MasterWindow::MasterWindow(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MasterWindow::~MasterWindow() {
  if (!impl_) return;
  impl_->offscreen.reset();  // its own context; then the window's objects in the window's
  if (impl_->context) impl_->context->make_current();
}

base::Result<std::unique_ptr<MasterWindow>> MasterWindow::create(const config::Config& config,
                                                                 const MasterWindowOptions& o) {
  auto impl = std::make_unique<Impl>();
  impl->config = config;
  impl->options = o;
  impl->joystick = JoystickAdopter(o.joystick_mapping);
  render::WindowOptions w;
  w.width = o.width;
  w.height = o.height;
  w.visible = true;
  w.decorated = o.decorated;
  w.x = o.x;
  w.y = o.y;
  w.title = "IMC master";
  auto ctx = render::GlContext::create(w);
  if (!ctx) return std::move(ctx).error().within("master window");
  impl->context = std::move(ctx.value());
  auto d = view::SceneDrawer::create(config);
  if (!d) return std::move(d).error().within("master window");
  impl->drawer = std::move(d.value());
  // Our key callback first: the ImGui backend chains to the callback it finds installed.
  glfwSetWindowUserPointer(impl->context->window(), impl.get());
  glfwSetKeyCallback(impl->context->window(), on_key);
  if (o.gui) {
    auto b = render::GuiBackend::create(impl->context->window(), true);
    if (!b) return std::move(b).error().within("master window");
    impl->backend = std::move(b.value());
  }
  if (o.audio) {
    impl->audio = render::Audio::open();
    if (impl->audio->has_device())
      impl->log.push_back({false, "imc-master: audio: " + impl->audio->status()});
    impl->audio->set_volume(o.volume);
  }
  impl->state.volume = o.volume;
  impl->state.muted = false;
  if (!o.test.joystick.empty()) {
    impl->joystick_present = true;
  } else if (o.joystick) {
    for (const JoystickState& s : poll_glfw_joysticks())
      impl->joystick_present = impl->joystick_present || s.present;
  }
  int x = 0, y = 0, ww = 0, wh = 0;
  glfwGetWindowPos(impl->context->window(), &x, &y);
  glfwGetWindowSize(impl->context->window(), &ww, &wh);
  impl->log.push_back({false, "imc-master: window " + std::to_string(ww) + "x" +
                                  std::to_string(wh) + " at (" + std::to_string(x) + ", " +
                                  std::to_string(y) + "), " + impl->context->version() + " / " +
                                  impl->context->renderer() +
                                  (impl->joystick_present ? "; a joystick is present" : "")});
  return std::unique_ptr<MasterWindow>(new MasterWindow(std::move(impl)));
}

std::string describe(const MasterWindowStats& s, const std::string& audio_status) {
  char mean[32];
  std::snprintf(mean, sizeof mean, "%.2f", s.frames ? s.total_frame_ms / double(s.frames) : 0.0);
  return "window: " + std::to_string(s.frames) + " frames, mean " + mean + " ms; " +
         std::to_string(s.clicks) + " clicks, " + std::to_string(s.chimes) + " chimes (" +
         audio_status + "); " + std::to_string(s.screenshots) + " screenshots, " +
         std::to_string(s.thumbnails) + " thumbnails";
}

std::vector<LogLine> MasterWindow::take_log() {
  std::vector<LogLine> out;
  out.swap(impl_->log);
  return out;
}

bool MasterWindow::joystick_present() const {
  return impl_->joystick_present;
}

const std::string& MasterWindow::audio_status() const {
  static const std::string off = "audio off ([audio] enabled = false)";
  return impl_->audio ? impl_->audio->status() : off;
}

void MasterWindow::draw_scene(const MasterFrame& in) {
  Impl& m = *impl_;
  render::ViewState view;
  view.head = to_render(in.input->glasses);
  view.wand = to_render(in.input->joystick);
  const auto& c = in.core->cursor_position();
  view.cursor.visible = true;
  view.cursor.position = {c[0], c[1], c[2]};
  const auto now_ms = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - m.start).count());
  // The newest save's gallery picture when no file was written (an older capture
  // replayed with --operator-events and no --mesh-dir, so no saved() call): the live mesh
  // is still the saved one while only commands that leave the mesh alone (info screen,
  // tool selector, colour, another save) followed it.
  const replica::Scene& scene = in.core->scene();
  if (const auto& g = scene.state().gallery; !g.empty() && g.front().seq != m.no_picture_seq &&
                                             m.drawer->thumbnails().count(g.front().seq) == 0) {
    const auto& log = in.core->log().entries;
    bool unchanged = true;
    for (auto it = log.rbegin();
         it != log.rend() && protocol::sequence_number(it->command) > g.front().seq; ++it) {
      const protocol::Command& c = it->command;
      unchanged = std::holds_alternative<protocol::InfoMessage>(c) ||
                  std::holds_alternative<protocol::ToolHighlight>(c) ||
                  std::holds_alternative<protocol::ToolSelect>(c) ||
                  std::holds_alternative<protocol::SetColor>(c) ||
                  std::holds_alternative<protocol::MeshSaved>(c);
      if (!unchanged) break;
    }
    if (unchanged) {
      m.drawer->thumbnail_newest_save(scene);
    } else {
      m.no_picture_seq = g.front().seq;  // too late: its frame keeps the blank picture
    }
  }
  render::FrameInput f = m.drawer->prepare(scene, view, now_ms);
  int w = 0, h = 0;
  glfwGetFramebufferSize(m.context->window(), &w, &h);
  const float aspect = h > 0 ? float(w) / float(h) : 1.0f;
  if (m.camera_view) {
    const glm::vec3 eye{2.6f, 2.7f, 3.1f};
    f.view_projection = render::look_at_camera(eye, {0.0f, 1.0f, -0.5f}, 55.0f, aspect);
    f.eye = eye;
  } else {
    f.view_projection = render::head_camera(view.head, 75.0f, aspect);
    f.eye = view.head.position;
  }
  m.context->bind_window_framebuffer();
  m.drawer->renderer().draw(f);
}

std::vector<render::GuiCommand> MasterWindow::draw_gui(const MasterFrame& /*in*/) {
  Impl& m = *impl_;
  if (!m.backend) return {};
  m.backend->begin_frame();
  std::vector<render::HotKey> hot;
  const bool typing = ImGui::GetIO().WantTextInput;
  for (const int key : m.keys) {
    if (key == GLFW_KEY_ESCAPE) {
      hot.push_back(render::HotKey::escape);
      continue;
    }
    if (key == (GLFW_KEY_Z | kCtrlKey)) {  // also while typing: the chat line has no undo
      hot.push_back(render::HotKey::undo);
      continue;
    }
    if (key == (GLFW_KEY_Y | kCtrlKey)) {
      hot.push_back(render::HotKey::redo);
      continue;
    }
    if (typing) continue;  // letters go to the chat line
    switch (key) {
      case GLFW_KEY_T:
        hot.push_back(render::HotKey::open_chat);
        break;
      case GLFW_KEY_F10:
        hot.push_back(render::HotKey::quit);
        break;
      case GLFW_KEY_P:
      case GLFW_KEY_F12:
        hot.push_back(render::HotKey::screenshot);
        break;
      case GLFW_KEY_M:
        hot.push_back(render::HotKey::toggle_sound);
        break;
      case GLFW_KEY_D:
        hot.push_back(render::HotKey::toggle_debug_mesh);
        break;
      case GLFW_KEY_C:
        m.camera_view = !m.camera_view;
        break;
      default:
        break;
    }
  }
  auto commands = m.gui.draw(m.state, hot);
  m.backend->end_frame();
  return commands;
}

void MasterWindow::cues(const MasterFrame& in) {
  Impl& m = *impl_;
  const auto& entries = in.core->log().entries;
  const glm::vec3 wand = to_render(in.input->joystick).position;
  m.last_wand = wand;
  if (m.audio) m.audio->set_listener(to_render(in.input->glasses));
  for (std::size_t i = m.log_seen; i < entries.size(); ++i) {
    const auto& command = entries[i].command;
    if (const auto* a = std::get_if<protocol::Action>(&command)) {
      // One click when an action starts (a drag's begin, or the first step of a
      // sculpt/paint run), not on every step of it.
      if (a->phase == protocol::DragPhase::begin ||
          (a->phase == protocol::DragPhase::none && !m.last_was_action)) {
        ++stats_.clicks;
        if (m.audio) m.audio->play(render::Cue::click, wand);
      }
      m.last_was_action = a->phase != protocol::DragPhase::end;
    } else {
      m.last_was_action = false;
      if (std::holds_alternative<protocol::ToolSelect>(command)) {
        ++stats_.chimes;
        if (m.audio) m.audio->play(render::Cue::tool_selected, wand);
      }
    }
  }
  m.log_seen = entries.size();
}

void MasterWindow::frame(const MasterFrame& in, MasterFrameResult& out) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  m.context->make_current();
  m.context->poll_events();
  if (m.options.joystick || !m.options.test.joystick.empty()) {
    std::vector<JoystickState> slots;
    if (!m.options.test.joystick.empty()) {
      const auto& t = m.options.test.joystick;
      slots.push_back(t[std::min<std::size_t>(stats_.frames, t.size() - 1)]);
    } else {
      slots = poll_glfw_joysticks();
    }
    switch (m.joystick.update(slots)) {
      case JoystickAdopter::Event::adopted:
        m.log.push_back({false, "imc-master: joystick " + std::to_string(*m.joystick.adopted()) +
                                    " '" + m.joystick.name() + "' adopted"});
        break;
      case JoystickAdopter::Event::lost:
        m.log.push_back({true, "imc-master: the joystick is gone; emulated markers"});
        break;
      case JoystickAdopter::Event::none:
        break;
    }
    out.joystick = m.joystick.buttons();
    // Config [joystick]'s undo / redo buttons: the tools, as if pointed at.
    if (m.joystick.undo_pressed()) out.effects.tools.push_back(room::ToolId::undo);
    if (m.joystick.redo_pressed()) out.effects.tools.push_back(room::ToolId::redo);
  }
  for (const auto& [at, key] : m.options.test.keys)
    if (at == stats_.frames) m.keys.push_back(key);
  cues(in);
  // The info bar: real figures over the last sample period.
  const double since = std::chrono::duration<double>(t0 - m.last_sample).count();
  m.sample_busy_ms += in.calc_ms;
  if (since >= kSampleEveryS) {
    render::LoadSample s;
    s.tx_kbps = float(double(in.tx_bytes - m.sample_tx) / 1024.0 / since);
    s.rx_kbps = float(double(in.rx_bytes - m.sample_rx) / 1024.0 / since);
    s.fps = float(double(m.sample_frames) / since);
    s.load =
        m.sample_frames ? float(m.sample_busy_ms / double(m.sample_frames) / kFrameBudgetMs) : 0.0f;
    m.state.history.push_back(s);
    if (m.state.history.size() > kHistory) m.state.history.erase(m.state.history.begin());
    m.sample_tx = in.tx_bytes;
    m.sample_rx = in.rx_bytes;
    m.sample_busy_ms = 0.0;
    m.sample_frames = 0;
    m.last_sample = t0;
  }
  m.state.replicas = in.replicas;
  m.state.debug_mesh = in.core->scene().state().debug_mesh;
  m.state.library.clear();
  for (const auto& saved : in.core->recent_saves()) m.state.library.push_back(saved.name);
  m.state.objects = object_rows(in.core->scene());

  draw_scene(in);
  if (m.screenshot_pending) {
    m.screenshot_pending = false;
    int w = 0, h = 0;
    glfwGetFramebufferSize(m.context->window(), &w, &h);
    const std::string path = m.options.screenshot_dir + "/imc-master-screenshot-" +
                             std::to_string(++m.screenshot_count) + ".png";
    const auto written = render::write_png(view::read_window_pixels(w, h), path);
    if (written) {
      ++stats_.screenshots;
      m.log.push_back({false, "imc-master: screenshot " + path});
    } else {
      m.log.push_back({true, "imc-master: screenshot: " + written.error().message()});
    }
  }
  for (const render::GuiCommand& c : draw_gui(in)) {
    map_gui_command(c, in.core->scene(), out.effects);
  }
  for (const auto& [at, action] : m.options.test.gui) {
    if (at != stats_.frames) continue;
    if (auto c = play_test_gui(action, m.gui, m.state)) {
      map_gui_command(*c, in.core->scene(), out.effects);
    }
  }
  m.keys.clear();
  GuiEffects& e = out.effects;
  if (e.volume) {
    m.state.volume = *e.volume;
    if (m.audio) m.audio->set_volume(*e.volume);
  }
  if (e.muted) {
    m.state.muted = *e.muted;
    if (m.audio) m.audio->set_muted(*e.muted);
  }
  if (e.info_bar) m.state.info_bar = *e.info_bar;
  if (e.screenshot) m.screenshot_pending = true;  // next frame, before the GUI is drawn
  m.context->swap_buffers();
  out.closed = m.context->should_close();
  const double dt = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  m.sample_busy_ms += dt;
  ++m.sample_frames;
  ++stats_.frames;
  stats_.total_frame_ms += dt;
}

base::Status MasterWindow::finish(const MasterFrame& in) {
  Impl& m = *impl_;
  m.context->make_current();
  m.state.replicas = in.replicas;
  draw_scene(in);
  int w = 0, h = 0;
  glfwGetFramebufferSize(m.context->window(), &w, &h);
  // The first screenshot's error; the GUI is drawn and the frame swapped either way.
  base::Status written = base::Ok{};
  if (!m.options.final_scene_screenshot.empty()) {
    written = render::write_png(view::read_window_pixels(w, h), m.options.final_scene_screenshot);
  }
  (void)draw_gui(in);
  if (written && !m.options.final_screenshot.empty()) {
    written = render::write_png(view::read_window_pixels(w, h), m.options.final_screenshot);
  }
  m.context->swap_buffers();
  return written;
}

void MasterWindow::saved(const std::string& path, const replica::Scene& scene) {
  Impl& m = *impl_;
  // The gallery on the front wall, from the Scene's MESH_SAVED entry: the mesh is still
  // the one just saved (only its MESH_SAVED and "Saved NAME" followed the save request).
  m.context->make_current();
  m.drawer->thumbnail_newest_save(scene);
  // The save tool selects nothing in the Scene: its chime comes with the saved file.
  ++stats_.chimes;
  if (m.audio) m.audio->play(render::Cue::tool_selected, m.last_wand);
  if (!m.offscreen) {
    auto o = render::Offscreen::create();
    if (!o) {
      m.log.push_back({true, "imc-master: thumbnail: " + o.error().message()});
      m.context->make_current();
      return;
    }
    m.offscreen = std::move(o.value());
  }
  m.offscreen->context().make_current();
  const auto written = render::write_mesh_thumbnail(*m.offscreen, scene.mesh(), path);
  m.context->make_current();
  if (written) {
    ++stats_.thumbnails;
  } else {
    m.log.push_back({true, "imc-master: thumbnail: " + written.error().message()});
  }
}

}  // namespace imc::master::gui
