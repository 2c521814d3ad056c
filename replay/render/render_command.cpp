#include "replay/render/render_command.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <system_error>

#include "master/master_core.h"
#include "master/master_replay.h"
#include "master/tool_selection.h"
#include "mesh/import.h"
#include "mesh/io_ply.h"
#include "mesh/normals.h"
#include "mesh/ply_meta.h"
#include "protocol/bytes.h"
#include "protocol/tracking.h"
#include "record/file_io.h"
#include "render/mesh_surface.h"
#include "render/mesh_thumbnail.h"
#include "render/offscreen.h"
#include "render/screenshots.h"
#include "render/surface_buffers.h"
#include "render/thumbnail.h"
#include "render/view_layout.h"
#include "replay/log.h"
#include "view/live_view.h"
#include "view/scene_view.h"

namespace imc::replay::render {

namespace {

imc::render::Pose to_pose(const master::Pose& p) {
  imc::render::Pose out;
  out.position = glm::vec3(float(p.position[0]), float(p.position[1]), float(p.position[2]));
  out.orientation = glm::quat(float(p.rotation[0]), float(p.rotation[1]), float(p.rotation[2]),
                              float(p.rotation[3]));
  return out;
}

std::string capture_time(std::uint64_t time_ms) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", double(time_ms) / 1000.0);
  return buf;
}

}  // namespace

imc::render::GalleryState gallery_of(imc::render::Offscreen& offscreen,
                                     const std::vector<master::SavedMesh>& saves,
                                     std::vector<std::string>& warnings, int size) {
  imc::render::GalleryState gallery;
  for (const master::SavedMesh& save : saves) {
    if (gallery.thumbnails.size() == imc::render::kGallerySlots) break;
    if (save.format != protocol::MeshFormat::ply) {
      warnings.push_back(save.name + ": not a PLY save, no thumbnail");
      continue;
    }
    const std::string_view text(reinterpret_cast<const char*>(save.bytes.data()),
                                save.bytes.size());
    auto file = mesh::read_imc_ply(text, save.name);
    if (!file.ok()) {
      warnings.push_back(file.error().message());
      continue;
    }
    // A landscape's colours are material weights: the thumbnail shows their colours.
    mesh::MeshData& data = file.value().data;
    data.colors = mesh::shown_colours(file.value());
    mesh::ImportOptions options;
    options.target_radius = 0.0f;  // keep the saved coordinates; the thumbnail frames them
    auto imported = mesh::build_mesh(data, save.name, options);
    if (!imported.ok()) {
      warnings.push_back(imported.error().message());
      continue;
    }
    mesh::Mesh& m = imported.value().mesh;
    mesh::compute_normals(m);
    const imc::render::Bounds b = imc::render::mesh_bounds(m);
    if (b.empty) {
      warnings.push_back(save.name + ": the mesh has no vertices, no thumbnail");
      continue;
    }
    offscreen.context().make_current();
    imc::render::MeshSurface surface;
    imc::render::SurfaceBuffers buffers;
    surface.sync(m, buffers);
    auto shot = imc::render::render_thumbnail(offscreen, buffers, b.lo, b.hi, size);
    if (!shot) {
      warnings.push_back(save.name + ": " + shot.error().message());
      continue;
    }
    imc::render::Image& image = shot.value();
    gallery.thumbnails.push_back({image.width, image.height, std::move(image.rgba)});
  }
  return gallery;
}

base::Result<std::unique_ptr<ReplayedScene>> replay_capture(const record::Capture& capture,
                                                            const config::Config& config,
                                                            std::optional<std::uint64_t> at_seq) {
  auto failed = [](base::ErrorKind kind, std::string what) {
    return base::Error{kind, "", {}, std::move(what)};
  };
  if (!capture.initial_scene.empty()) {
    return failed(base::ErrorKind::unsupported,
                  "the capture starts from a stored scene (" +
                      std::to_string(capture.initial_scene.size()) +
                      " bytes); the in-process master replays only the default start scene");
  }
  auto r = std::make_unique<ReplayedScene>();
  r->config = config;
  master::MasterReplay master(capture.info);
  master::InputAssembler
      poses;  // the same assembly master::MasterReplay makes: the sync buffer's poses
  // With --at the Scene is built as a replica builds it, one command at a time, and
  // stops exactly at that seq (one event may cause several commands).
  std::optional<replica::Scene> own;
  if (at_seq) own.emplace();
  bool reached = at_seq && *at_seq == 0;
  std::optional<base::Error> apply_error;  // the first command the replica-style Scene refused
  auto take = [&](const std::vector<protocol::Command>& commands) {
    if (!own || reached) return;
    for (const protocol::Command& c : commands) {
      if (protocol::sequence_number(c) > *at_seq) {
        reached = true;
        return;
      }
      if (auto applied = own->apply(c); !applied && !apply_error) {
        apply_error = base::Error{base::ErrorKind::bad_structure,
                                  "seq " + std::to_string(protocol::sequence_number(c)),
                                  {},
                                  "the replayed command was rejected"};
      }
      if (own->last_seq() >= *at_seq) {
        reached = true;
        return;
      }
    }
  };
  const replica::Scene& master_scene = master.core().scene();
  std::uint64_t message_seq = 0;
  auto note_message = [&](std::uint64_t time_ms) {
    const replica::Scene& s = own ? *own : master_scene;
    if (s.state().info.message_seq != message_seq) {
      message_seq = s.state().info.message_seq;
      r->message_shown_ms = time_ms;
    }
  };
  take(master.start());
  note_message(0);
  for (const record::InputEvent& e : capture.events) {
    if (reached) break;
    if (e.kind == record::EventKind::tracking_reply) {
      const auto parsed = protocol::parse_reply(e.reply);
      if (parsed.ok()) r->input = poses.from_tracking(parsed.value(), e.time_us);
    }
    take(master.feed(e));
    r->time_ms = e.time_us / 1000;
    r->cursor = master.core().cursor_position();
    ++r->events;
    note_message(r->time_ms);
  }
  r->saves = master.recent_saves();
  if (apply_error) return *apply_error;
  if (own) {
    if (own->last_seq() < *at_seq) {
      return failed(base::ErrorKind::invalid_argument, "--at " + std::to_string(*at_seq) +
                                                           ": the capture's last command is seq " +
                                                           std::to_string(master_scene.last_seq()));
    }
    // The replica-style Scene must be the master's at that seq (a replay bug otherwise).
    for (const record::LogEntry& entry : master.core().log().entries) {
      if (protocol::sequence_number(entry.command) == *at_seq && entry.post_hash != own->hash()) {
        return failed(base::ErrorKind::bad_hash,
                      "--at " + std::to_string(*at_seq) + ": the rebuilt Scene's hash " +
                          protocol::hex64(own->hash()) + " differs from the master's " +
                          protocol::hex64(entry.post_hash));
      }
    }
    r->scene = std::move(*own);
  } else {
    r->scene = master_scene;
  }
  return r;
}

base::Result<LoadedCapture> load_capture_for_render(const std::string& capture_path,
                                                    const std::string& config_path) {
  LoadedCapture out;
  auto bytes = record::read_file(capture_path);
  if (!bytes) return std::move(bytes).error();
  record::CaptureRead read = record::read_capture(bytes.value());
  if (read.error) {
    if (!read.has_header) return std::move(*read.error).within(capture_path);
    log(Level::error, capture_path + ": " + read.error->message() + " (replaying the " +
                          std::to_string(read.capture.events.size()) + " events before it)");
    out.damaged = true;
  }
  base::Result<config::Config> cfg =
      config_path.empty() ? config::load_string(read.capture.info.config_toml,
                                                capture_path + " (its room configuration)")
                          : config::load_file(config_path);
  if (!cfg.ok()) return std::move(cfg).error();
  out.capture = std::move(read.capture);
  out.config = std::move(cfg.value());
  return out;
}

base::Result<std::unique_ptr<ReplayedScene>> replay_capture_file(
    const std::string& capture_path, const std::string& config_path,
    std::optional<std::uint64_t> at_seq) {
  auto loaded = load_capture_for_render(capture_path, config_path);
  if (!loaded) return std::move(loaded).error();
  auto replayed = replay_capture(loaded->capture, loaded->config, at_seq);
  if (!replayed) return std::move(replayed).error().within(capture_path);
  replayed.value()->damaged = loaded->damaged;
  return replayed;
}

SceneFrame scene_frame(const ReplayedScene& r) {
  SceneFrame out;
  view::SceneReader reader;
  (void)reader.read(r.scene, r.message_shown_ms);  // starts the info fade when the message appeared
  const view::SceneView v = reader.read(r.scene, r.time_ms);
  imc::render::FrameInput& f = out.frame;
  f.view.head = to_pose(r.input.glasses);
  f.view.wand = to_pose(r.input.joystick);
  // The sync buffer carries the display position always; the shader draws the disk on
  // the surfaces within the radius of it (none while the hand points at nothing).
  f.view.cursor.visible = true;
  f.view.cursor.position = glm::vec3(r.cursor[0], r.cursor[1], r.cursor[2]);
  view::SceneReader::apply(v, f);
  out.tools = view::shelf_tools(v.selected_tool, v.highlighted_tool);
  out.info = v.info;
  return out;
}

base::Status check_render_options(const RenderCommandOptions& o) {
  auto usage = [](const char* what) {
    return base::Error{base::ErrorKind::invalid_argument, "render", {}, what};
  };
  auto unwritable = [](const std::string& path, std::string why) {
    return base::Error{base::ErrorKind::io, path, {}, std::move(why)};
  };
  if (o.all == !o.views.empty())
    return usage("give either --view SCREEN:EYE (repeatable) or --all");
  const bool one = !o.all && o.views.size() == 1;
  if (one && o.out_path.empty()) return usage("--view needs --out FILE.png");
  if (!one && o.out_dir.empty()) return usage("--all and several --view need --out-dir DIR");
  if (!one && !o.out_path.empty())
    return usage("--out takes one view; use --out-dir DIR for several");
  // The output place, before the (slow) replay and rendering.
  std::error_code ec;
  if (one) {
    const std::filesystem::path parent = std::filesystem::path(o.out_path).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
      return unwritable(o.out_path, "cannot write: no directory '" + parent.string() + "'");
    if (std::filesystem::is_directory(o.out_path, ec))
      return unwritable(o.out_path, "cannot write: it is a directory");
    return base::Ok{};
  }
  std::filesystem::create_directories(o.out_dir, ec);
  if (!std::filesystem::is_directory(o.out_dir)) {
    return unwritable(o.out_dir,
                      "cannot create the output directory" + (ec ? ": " + ec.message() : ""));
  }
  return base::Ok{};
}

base::Status check_views(const config::Config& config, const RenderCommandOptions& o) {
  for (const std::string& name : o.views) {
    auto v = imc::render::named_view(config, name);
    if (!v) return std::move(v).error().within("render");
  }
  const imc::render::ShotSize size{o.scale, o.width, o.height};
  for (const config::Screen& s : config.screens) {
    const auto g = imc::render::screen_from_config(s);
    if (!g) continue;  // named_view reports it for the views asked for
    if (auto px = imc::render::shot_size(g.value(), size); !px) {
      return std::move(px).error().within("render");
    }
  }
  return base::Ok{};
}

namespace {

double ms_between(std::chrono::steady_clock::time_point a,
                  std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Writes the PNGs (one file, or DIR/front_left.png ...) and prints each one's name.
base::Status write_shots(const imc::render::Screenshots& shots, const RenderCommandOptions& o) {
  const bool one = !o.all && o.views.size() == 1;
  base::Status written = one ? imc::render::write_png(shots.images.front().image, o.out_path)
                             : imc::render::write_screenshots(shots, o.out_dir);
  if (!written) return std::move(written).error().within("render");
  if (one) {
    const imc::render::Image& im = shots.images.front().image;
    std::printf("wrote %s (%dx%d)\n", o.out_path.c_str(), im.width, im.height);
    return base::Ok{};
  }
  for (const imc::render::NamedImage& n : shots.images) {
    std::printf("wrote %s/%s.png (%dx%d)\n", o.out_dir.c_str(), n.name.c_str(), n.image.width,
                n.image.height);
  }
  return base::Ok{};
}

// Draws the views of `r` into `offscreen` as a replica draws them (corner normals, the
// GPU buffers, shelf, info screen, gallery) and writes them. `replay_ms` goes into the
// timing line.
base::Status draw_views(imc::render::Offscreen& offscreen, const ReplayedScene& r,
                        const RenderCommandOptions& o, double replay_ms) {
  // The buffers go before the context does (the caller's Offscreen outlives this).
  mesh::Mesh mesh = r.scene.mesh();
  mesh::compute_normals(mesh);
  imc::render::MeshSurface surface;
  imc::render::SurfaceBuffers buffers;
  surface.sync(mesh, buffers);
  SceneFrame sf = scene_frame(r);
  sf.frame.mesh = &buffers;
  std::vector<std::unique_ptr<imc::render::SurfaceBuffers>> object_buffers;
  add_scene_objects(r, sf.frame, object_buffers);
  offscreen.renderer().set_tools(sf.tools);
  offscreen.renderer().set_info_screen(sf.info);
  std::vector<std::string> warnings;
  offscreen.renderer().set_gallery(gallery_of(offscreen, r.saves, warnings));
  for (const std::string& w : warnings) log(Level::warn, "gallery: " + w);

  const auto drawing = std::chrono::steady_clock::now();
  const imc::render::ShotSize size{o.scale, o.width, o.height};
  auto rendered = imc::render::render_views(
      offscreen, r.config, o.all ? std::vector<std::string>{} : o.views, sf.frame, size);
  const double draw_ms = ms_between(drawing, std::chrono::steady_clock::now());
  if (!rendered) return std::move(rendered).error().within("render");
  const imc::render::Screenshots& shots = rendered.value();
  char timing[160];
  std::snprintf(timing, sizeof timing,
                "replay %.0f ms, %zu views drawn in %.0f ms (%.1f ms per view)", replay_ms,
                shots.images.size(), draw_ms,
                shots.images.empty() ? 0.0 : draw_ms / double(shots.images.size()));
  log(Level::info, timing);
  return write_shots(shots, o);
}

}  // namespace

int render(const RenderCommandOptions& o) {
  // Options first: nothing is replayed for a command line that cannot succeed.
  if (auto checked = check_render_options(o); !checked) {
    log(Level::error, checked.error().message());
    return kExitUsage;
  }
  auto load = load_capture_for_render(o.capture_path, o.config_path);
  if (!load) {
    log(Level::error, load.error().message());
    return kExitUsage;
  }
  const LoadedCapture& loaded = load.value();
  // View names and sizes against the room, before the replay.
  if (auto checked = check_views(loaded.config, o); !checked) {
    log(Level::error, checked.error().message());
    return kExitUsage;
  }
  const auto started = std::chrono::steady_clock::now();
  auto replayed = replay_capture(loaded.capture, loaded.config, o.at_seq);
  if (!replayed) {
    log(Level::error, std::move(replayed).error().within(o.capture_path).message());
    return kExitUsage;
  }
  const double replay_ms = ms_between(started, std::chrono::steady_clock::now());
  const ReplayedScene& r = *replayed.value();
  log(Level::info, o.capture_path + ": replayed " + std::to_string(r.events) + " events to seq " +
                       std::to_string(r.scene.last_seq()) + " (capture time " +
                       capture_time(r.time_ms) + ", " +
                       std::to_string(r.scene.mesh().face_count()) + " faces)");

  auto created = imc::render::Offscreen::create();
  if (!created) {
    log(Level::error, "render: no offscreen OpenGL 3.3 context: " + created.error().message());
    return kExitUsage;
  }
  created.value()->context().make_current();
  if (auto drawn = draw_views(*created.value(), r, o, replay_ms); !drawn) {
    log(Level::error, drawn.error().message());
    return kExitUsage;
  }
  return loaded.damaged ? kExitDamaged : kExitOk;
}

void add_scene_objects(const ReplayedScene& r, imc::render::FrameInput& frame,
                       std::vector<std::unique_ptr<imc::render::SurfaceBuffers>>& buffers) {
  frame.mesh_model = imc::view::object_model(r.scene.objects().active_transform);
  for (const replica::SceneObject& o : r.scene.objects().parked) {
    mesh::Mesh m = o.mesh;
    mesh::compute_normals(m);
    imc::render::MeshSurface surface;
    buffers.push_back(std::make_unique<imc::render::SurfaceBuffers>());
    surface.sync(m, *buffers.back());
    frame.objects.push_back(imc::render::ObjectDraw{
        buffers.back().get(), imc::view::object_model(o.transform),
        o.creation.kind == protocol::ModellerKind::landscape && r.config.multi_texture});
  }
}

}  // namespace imc::replay::render
