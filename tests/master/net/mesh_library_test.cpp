// The mesh library (master/net/mesh_library.h, library_save.h; issue 12 item 5): saves
// are written durably before the gallery hears of them, a failed save says why on the
// info screen and leaves the gallery alone, and the next session's load slots and
// gallery (on every replica) hold it; loading it sends the file's bytes.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>

#include "master/master_core.h"
#include "master/master_replay.h"
#include "master/net/library_import.h"
#include "master/net/library_save.h"
#include "master/net/mesh_library.h"
#include "mesh/import.h"
#include "mesh/io_ply.h"
#include "mesh/primitives.h"
#include "record/file_io.h"
#include "replica/scene.h"
#include "tests/master/input_script.h"

using namespace imc;
using namespace imc::master;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("imc-mesh-library-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Eight replicas applying what the master sent, in order.
struct Replicas {
  std::array<replica::Scene, 8> scenes;
  void apply(const std::vector<protocol::Command>& commands) {
    for (auto& s : scenes) {
      for (const auto& c : commands) REQUIRE(s.apply(c).ok());
    }
  }
};

MasterOptions library_options() {
  MasterOptions o;
  o.gallery_after_write = true;
  return o;
}

// The master's save of a blob (the save tool clicked), then what the program does with
// the request: write it to `dir` and submit the outcome's commands.
struct SavedRun {
  std::vector<protocol::Command> sent;
  std::vector<SaveRequest> requests;
  net::SaveOutcome outcome;
};
SavedRun save_blob(MasterCore& m, const std::string& dir) {
  SavedRun run;
  run.sent = m.start();
  testing::InputScript s({0.0, 1.5, 0.7}, {0.0, 1.3, 0.3});
  s.click_tool(room::ToolId::blob_cube, {0.0, 1.3, 0.3})
      .click_tool(room::ToolId::save, {0.0, 1.3, 0.3});
  for (const InputFrame& f : s.frames()) {
    for (auto& c : m.on_input(f)) run.sent.push_back(std::move(c));
  }
  run.requests = m.take_save_requests();
  REQUIRE(run.requests.size() == 1);
  run.outcome = net::save_to_library(dir, "imc-20261217-080102-blob.ply", run.requests[0]);
  for (const auto& c : run.outcome.commands) run.sent.push_back(m.submit(c).value());
  return run;
}

std::size_t count_saved(const std::vector<protocol::Command>& cs) {
  return static_cast<std::size_t>(std::count_if(cs.begin(), cs.end(), [](const auto& c) {
    return std::holds_alternative<protocol::MeshSaved>(c);
  }));
}

}  // namespace

TEST_CASE("mesh library: a save without a writable directory says why and leaves the gallery") {
  const fs::path d = fresh_dir("unwritable");
  // A regular file where the directory would be: no user (root neither) can make it.
  { std::ofstream(d / "not-a-dir") << "x"; }
  const std::string dir = (d / "not-a-dir" / "meshes").string();
  MasterCore m(library_options());
  Replicas replicas;
  const SavedRun run = save_blob(m, dir);
  replicas.apply(run.sent);
  CHECK_FALSE(run.outcome.saved);
  const std::string reason = dir + ": cannot create the directory: Not a directory";
  CHECK(run.outcome.log_line == "not saved: " + reason);
  REQUIRE(run.outcome.commands.size() == 1);
  const auto& info = std::get<protocol::InfoMessage>(run.outcome.commands[0]);
  CHECK(info.text == "Save failed: " + reason);
  // No MESH_SAVED was sent: the gallery is empty on the master and every replica.
  CHECK(count_saved(run.sent) == 0);
  CHECK(m.scene().state().gallery.empty());
  for (const auto& s : replicas.scenes) {
    CHECK(s.state().gallery.empty());
    CHECK(s.state().info.text == "Save failed: " + reason);
    CHECK(s.hash() == m.scene().hash());
  }
  CHECK_FALSE(fs::exists(dir));
}

TEST_CASE("mesh library: a save is on disk before MESH_SAVED, and no temporary file stays") {
  const fs::path d = fresh_dir("written");
  const std::string dir = (d / "new" / "meshes").string();  // made on the first save
  MasterCore m(library_options());
  const SavedRun run = save_blob(m, dir);
  REQUIRE(run.outcome.saved);
  CHECK(run.outcome.path == dir + "/imc-20261217-080102-blob.ply");
  const auto file = record::read_file(run.outcome.path);
  REQUIRE(file.ok());
  CHECK(std::string(file.value().begin(), file.value().end()) == run.requests[0].ply_bytes);
  CHECK(count_saved(run.sent) == 1);
  REQUIRE(m.scene().state().gallery.size() == 1);
  CHECK(m.scene().state().gallery[0].name == "blob 1");
  CHECK(m.scene().state().info.text == "Saved imc-20261217-080102-blob.ply");
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file() ? 1 : 0;
  CHECK(files == 1);
}

TEST_CASE(
    "mesh library: the next session's load slots and gallery hold the save; LOAD_MESH has its "
    "bytes") {
  const fs::path d = fresh_dir("next-session");
  const std::string dir = d.string();
  // Session 1 saves a blob.
  MasterCore first(library_options());
  const SavedRun run = save_blob(first, dir);
  REQUIRE(run.outcome.saved);
  // A file put there by hand is in the library too (older: the save is the newest).
  {
    std::ofstream(d / "hand.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                  << "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  }
  fs::last_write_time(d / "hand.obj",
                      fs::last_write_time(run.outcome.path) - std::chrono::hours(1));
  // Session 2 starts: the library's newest meshes become its load slots (newest first)
  // and its gallery on every replica (MESH_SAVED each, oldest first, as live_master does).
  const net::LibraryListing listing = net::newest_library_meshes(dir, 5);
  CHECK(listing.skipped.empty());
  REQUIRE(listing.meshes.size() == 2);
  CHECK(listing.meshes[0].name == "imc-20261217-080102-blob.ply");
  CHECK(listing.meshes[1].name == "hand.obj");
  CHECK(listing.meshes[1].format == protocol::MeshFormat::obj);
  MasterCore second(library_options());
  Replicas replicas;
  std::vector<protocol::Command> sent = second.start();
  std::vector<SavedMesh> slots;
  for (auto it = listing.meshes.rbegin(); it != listing.meshes.rend(); ++it) {
    slots.insert(slots.begin(), *it);
    second.set_recent_saves(slots);
    sent.push_back(second.submit(protocol::MeshSaved{.name = net::gallery_name(it->name)}).value());
  }
  replicas.apply(sent);
  for (const auto& s : replicas.scenes) {
    REQUIRE(s.state().gallery.size() == 2);
    CHECK(s.state().gallery[0].name == "imc-20261217-080102-blob");
    CHECK(s.state().gallery[1].name == "hand");
    CHECK(s.hash() == second.scene().hash());
  }
  // The first load slot loads the save: LOAD_MESH carries the file's bytes, every
  // replica builds the same mesh as the master, and it is session 1's mesh.
  const auto loaded = second.use_tool(room::ToolId::load_0);
  const auto load = std::find_if(loaded.begin(), loaded.end(), [](const auto& c) {
    return std::holds_alternative<protocol::LoadMesh>(c);
  });
  REQUIRE(load != loaded.end());
  const auto& bytes = std::get<protocol::LoadMesh>(*load).bytes;
  CHECK(std::string(bytes.begin(), bytes.end()) == run.requests[0].ply_bytes);
  replicas.apply(loaded);
  const mesh::MeshData saved = mesh::mesh_to_data(first.scene().mesh());
  for (const auto& s : replicas.scenes) {
    CHECK(s.hash() == second.scene().hash());
    const mesh::MeshData got = mesh::mesh_to_data(s.mesh());
    CHECK(got.triangles == saved.triangles);
    // The import centres a load on the origin and scales it to the standard 0.3 m
    // radius (mesh::kStandardRadius; keeping a save's place and size is issue 14 item
    // 3), so the positions are the saved ones moved and scaled, to float rounding.
    REQUIRE(got.positions.size() == saved.positions.size());
    glm::vec3 lo = saved.positions[0], hi = saved.positions[0];
    for (const auto& p : saved.positions) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    const glm::vec3 centre = 0.5f * (lo + hi);
    float far = 0.0f;
    for (const auto& p : saved.positions) far = std::max(far, glm::length(p - centre));
    float worst = 0.0f;
    for (std::size_t i = 0; i < got.positions.size(); ++i) {
      const glm::vec3 expected = (saved.positions[i] - centre) * (mesh::kStandardRadius / far);
      worst = std::max(worst, glm::length(got.positions[i] - expected));
    }
    CHECK(worst < 1e-5f);
  }
}

TEST_CASE("mesh library: the replay of a library capture offers the recorded slots") {
  // A capture of a library session: its load slots are library_mesh events, so the
  // replay loads the same bytes without the disk.
  record::CaptureInfo info;
  info.gallery_after_write = true;
  MasterReplay replay(info);
  (void)replay.start();
  const protocol::Bytes bytes{'p', 'l', 'y'};
  CHECK(
      replay.feed(record::library_mesh_event(0, protocol::MeshFormat::ply, "imc-1-blob.ply", bytes))
          .empty());
  REQUIRE(replay.recent_saves().size() == 1);
  CHECK(replay.recent_saves()[0].name == "imc-1-blob.ply");
  CHECK(replay.recent_saves()[0].bytes == bytes);
  // The capture round-trips the event (version 5).
  record::Capture c;
  c.info = info;
  c.events.push_back(
      record::library_mesh_event(5, protocol::MeshFormat::ply, "imc-1-blob.ply", bytes));
  const auto read = record::read_capture(record::encode_capture(c));
  REQUIRE(read.complete());
  CHECK(read.version == record::kCaptureVersion);
  CHECK(read.capture == c);
}

namespace {

// A mesh "from elsewhere": IMC's PLY writer without its header comment.
protocol::Bytes foreign_ply(const mesh::MeshData& data) {
  std::string ply = mesh::write_ply(data);
  const std::string comment = "comment IMC mesh\n";
  ply.erase(ply.find(comment), comment.size());
  return protocol::Bytes(ply.begin(), ply.end());
}

std::uint32_t sharp_edge_count(const mesh::Mesh& m) {
  std::uint32_t n = 0;
  for (std::uint32_t i = 0; i < m.halfedge_slots(); ++i) {
    const mesh::HalfEdgeId h(i);
    if (m.is_live(h) && m.is_sharp(h)) ++n;
  }
  return n / 2;
}

}  // namespace

TEST_CASE("library import: an IMC save at the session's quality stays byte for byte") {
  MasterCore m(library_options());
  const SavedRun run = save_blob(m, fresh_dir("imc-save").string());
  const SavedMesh file{
      "imc-20261217-080102-blob.ply", protocol::MeshFormat::ply,
      protocol::Bytes(run.requests[0].ply_bytes.begin(), run.requests[0].ply_bytes.end())};
  REQUIRE(net::is_imc_save(file.bytes));
  const auto prepared = net::prepare_library_mesh(file, 0.04f);
  REQUIRE(prepared.ok());
  CHECK_FALSE(prepared->retessellated);
  CHECK(prepared->mesh.bytes == file.bytes);
  // An IMC object file loads as it was saved, so it stays as it is at another quality...
  const auto object = net::prepare_library_mesh(file, 0.01f);
  REQUIRE(object.ok());
  CHECK_FALSE(object->retessellated);
  CHECK(object->mesh.bytes == file.bytes);
  // ... and an older IMC save (no object comments) is re-tessellated.
  std::string old(file.bytes.begin(), file.bytes.end());
  for (std::size_t at; (at = old.find("comment IMC ", old.find("comment IMC mesh\n") + 1)) <
                       old.find("end_header");)
    old.erase(at, old.find('\n', at) + 1 - at);
  const SavedMesh older{file.name, protocol::MeshFormat::ply,
                        protocol::Bytes(old.begin(), old.end())};
  REQUIRE(net::is_imc_save(older.bytes));
  const auto finer = net::prepare_library_mesh(older, 0.01f);
  REQUIRE(finer.ok());
  CHECK(finer->retessellated);
  CHECK(finer->faces_out > 4 * m.scene().mesh().face_count());
}

TEST_CASE("library import: a fine coloured mesh from elsewhere comes at the session's quality") {
  mesh::TessellationParams fine;
  fine.edge_length = 0.01f;
  auto sphere = mesh::make_primitive(mesh::Shape::sphere, 0.3f, {0, 0, 0}, fine);
  REQUIRE(sphere.ok());
  for (std::uint32_t i = 0; i < sphere->vertex_slots(); ++i) {
    const mesh::VertexId v(i);
    if (sphere->is_live(v))
      sphere->set_color(v,
                        sphere->position(v).x < 0 ? glm::vec4(1, 0, 0, 1) : glm::vec4(0, 0, 1, 1));
  }
  const SavedMesh file{"scan.ply", protocol::MeshFormat::ply,
                       foreign_ply(mesh::mesh_to_data(sphere.value()))};
  REQUIRE_FALSE(net::is_imc_save(file.bytes));
  const auto prepared = net::prepare_library_mesh(file, 0.04f);
  REQUIRE(prepared.ok());
  CHECK(prepared->retessellated);
  CHECK(prepared->faces_in == sphere->face_count());
  CHECK(prepared->faces_out * 8 < prepared->faces_in);  // about (0.04 / 0.01)^2 fewer
  // Every replica builds it from LOAD_MESH's bytes, identically, with both colours.
  MasterCore master(library_options());
  Replicas replicas;
  std::vector<protocol::Command> sent = master.start();
  master.set_recent_saves({prepared->mesh});
  for (auto& c : master.use_tool(room::ToolId::load_0)) sent.push_back(std::move(c));
  replicas.apply(sent);
  const mesh::MeshData got = mesh::mesh_to_data(master.scene().mesh());
  CHECK(got.triangle_count() == prepared->faces_out);
  REQUIRE(got.colors.size() == got.positions.size());
  const auto red = std::count(got.colors.begin(), got.colors.end(), glm::vec4(1, 0, 0, 1));
  const auto blue = std::count(got.colors.begin(), got.colors.end(), glm::vec4(0, 0, 1, 1));
  CHECK(red > 0);
  CHECK(blue > 0);
  for (const auto& s : replicas.scenes) CHECK(s.hash() == master.scene().hash());
}

TEST_CASE("library import: a coarse cube from elsewhere is split to the quality, edges sharp") {
  const std::string obj =
      "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  const SavedMesh file{"cube.obj", protocol::MeshFormat::obj,
                       protocol::Bytes(obj.begin(), obj.end())};
  const auto prepared = net::prepare_library_mesh(file, 0.04f);
  REQUIRE(prepared.ok());
  CHECK(prepared->retessellated);
  CHECK(prepared->faces_in == 12);
  CHECK(prepared->sharp_edges == 12);
  CHECK(prepared->faces_out > 500);
  MasterCore master(library_options());
  (void)master.start();
  master.set_recent_saves({prepared->mesh});
  (void)master.use_tool(room::ToolId::load_0);
  // The cube's 12 edges, split along their length, are still sharp after the load.
  CHECK(sharp_edge_count(master.scene().mesh()) > 12);
}
