// Pipe editing on the master (master/pipe_tools.cpp, docs/controls.md §9): the drawing
// radius and cursor up / down, each pipe tool arming one edit that the next trigger
// press makes a PIPE_EDIT at the hand, a replica following every command, and all of
// it off without MasterOptions::pipe_edit (older captures).
#include <doctest/doctest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "master/master_core.h"
#include "master/master_replay.h"
#include "mesh/pipe_edit.h"
#include "mesh/validate.h"
#include "record/capture.h"
#include "record/file_io.h"
#include "replica/scene.h"
#include "tests/master/input_script.h"

namespace imc::master {
namespace {

using testing::InputScript;

struct Session {
  MasterCore core;
  replica::Scene replica;
  std::vector<protocol::Command> sent;
  explicit Session(MasterOptions o) : core(std::move(o)) { take(core.start()); }
  void take(const std::vector<protocol::Command>& cs) {
    for (const protocol::Command& c : cs) {
      const replica::ApplyResult r = replica.apply(c);
      REQUIRE_MESSAGE(r.ok(), (r.ok() ? std::string() : r.rejection().message()));
      sent.push_back(c);
    }
  }
  void run(const InputScript& s) {
    for (const InputFrame& f : s.frames()) take(core.on_input(f));
  }
  [[nodiscard]] const mesh::PipeSet& pipes() const { return core.scene().state().pipes.set; }
  [[nodiscard]] std::size_t count_pipe_edits() const {
    std::size_t n = 0;
    for (const protocol::Command& c : sent) n += std::holds_alternative<protocol::PipeEdit>(c);
    return n;
  }
};

MasterOptions with_pipe_edit(bool on) {
  MasterOptions o;
  o.pipe_edit = on;
  return o;
}

const DVec3 kEyes{0.0, 1.7, 0.6}, kRest{0.0, 1.3, 0.3};

// A straight stroke at height y from x = -0.3 to 0.3 (12 segments), hand back at rest.
void draw(Session& s, double y) {
  InputScript in(kEyes, kRest);
  in.move({-0.3, y, 0.0}, 0.3).trigger(true).move({0.3, y, 0.0}, 0.6).trigger(false);
  in.move(kRest, 0.3);
  s.run(in);
}

// One trigger press with the hand at `at`.
void press_at(Session& s, DVec3 at) {
  InputScript in(kEyes, kRest);
  in.move(at, 0.3).trigger(true).hold(0.1).trigger(false).move(kRest, 0.3);
  s.run(in);
}

}  // namespace

TEST_CASE("pipe tools: pipes are drawn at the drawing radius, cursor up / down set it") {
  Session s(with_pipe_edit(true));
  s.take(s.core.use_tool(room::ToolId::pipes));
  draw(s, 1.2);
  REQUIRE(s.pipes().pipes.size() == 1);
  CHECK(s.pipes().pipes[0].radius_m == 0.025f);
  const float cursor = s.core.scene().state().cursor_radius_m;
  InputScript in(kEyes, kRest);
  in.cursor_up().hold(0.1).cursor_up();
  s.run(in);
  CHECK(s.core.pipe_radius() == doctest::Approx(0.025f * 1.25f * 1.25f));
  CHECK(s.core.scene().state().cursor_radius_m == cursor);
  CHECK(s.core.scene().state().info.text == "Pipe radius 3.9 cm");
  draw(s, 1.0);
  REQUIRE(s.pipes().pipes.size() == 2);
  CHECK(s.pipes().pipes[1].radius_m == s.core.pipe_radius());
}

TEST_CASE("pipe tools: each tool arms one edit of the pipe at the next press") {
  Session s(with_pipe_edit(true));
  s.take(s.core.use_tool(room::ToolId::pipes));
  draw(s, 1.2);
  draw(s, 1.0);
  const std::uint32_t segments = mesh::segment_count(s.pipes().pipes[0]);
  REQUIRE(segments >= 10);
  // Cut: the middle pipe's segment at x = 0; no stroke starts with that press.
  s.take(s.core.use_tool(room::ToolId::cut_pipe));
  CHECK(s.core.armed_pipe_tool() == room::ToolId::cut_pipe);
  press_at(s, {0.0, 1.2, 0.0});
  CHECK_FALSE(s.core.armed_pipe_tool().has_value());
  REQUIRE(s.pipes().pipes.size() == 3);
  CHECK(s.core.scene().state().info.text == "Pipe cut");
  CHECK(mesh::segment_count(s.pipes().pipes[0]) + mesh::segment_count(s.pipes().pipes[2]) ==
        segments - 1);
  // Shorten the low pipe from its right end to x = 0.2.
  const std::size_t low = mesh::segment_count(s.pipes().pipes[1]);
  s.take(s.core.use_tool(room::ToolId::shorten_pipe));
  press_at(s, {0.2, 1.0, 0.0});
  CHECK(mesh::segment_count(s.pipes().pipes[1]) < low);
  CHECK(s.pipes().pipes[1].centreline.back().x < 0.2f);
  // Whole-pipe radius, then a segment range, at the drawing radius.
  InputScript up(kEyes, kRest);
  up.cursor_up();
  s.run(up);
  s.take(s.core.use_tool(room::ToolId::pipe_radius));
  press_at(s, {0.0, 1.0, 0.0});
  CHECK(s.pipes().pipes[1].radius_m == s.core.pipe_radius());
  s.take(s.core.use_tool(room::ToolId::segment_radius));
  press_at(s, {-0.25, 1.2, 0.0});
  CHECK(s.core.scene().state().info.text == "Segment radius 3.1 cm");
  // Delete; a press where no pipe is says so.
  s.take(s.core.use_tool(room::ToolId::delete_pipe));
  press_at(s, {-0.2, 1.2, 0.0});
  CHECK(s.pipes().pipes[0] == mesh::Pipe{});
  s.take(s.core.use_tool(room::ToolId::delete_pipe));
  press_at(s, {0.0, 1.8, 0.0});
  CHECK(s.core.scene().state().info.text == "No pipe there");
  CHECK(s.count_pipe_edits() == 5);
  const auto report = mesh::validate(s.core.scene().mesh());
  CHECK_MESSAGE(report.ok(), report.text());
  CHECK(s.replica.hash() == s.core.scene().hash());
  // The next press draws again.
  const std::size_t before = s.pipes().pipes.size();
  draw(s, 1.5);
  CHECK(s.pipes().pipes.size() == before + 1);
}

TEST_CASE("pipe tools: without pipe editing pipes follow the cursor radius, the tools do nothing") {
  Session s(with_pipe_edit(false));
  s.take(s.core.use_tool(room::ToolId::pipes));
  draw(s, 1.2);
  REQUIRE(s.pipes().pipes.size() == 1);
  CHECK(s.pipes().pipes[0].radius_m == s.core.scene().state().cursor_radius_m);
  CHECK(s.core.use_tool(room::ToolId::cut_pipe).empty());
  CHECK_FALSE(s.core.armed_pipe_tool().has_value());
  // Touching the tool's model is no selection either.
  InputScript in(kEyes, kRest);
  in.click_tool(room::ToolId::delete_pipe, kRest);
  s.run(in);
  CHECK_FALSE(s.core.armed_pipe_tool().has_value());
  CHECK(s.count_pipe_edits() == 0);
}

TEST_CASE("pipe tools: outside the pipe modeller the tools only say where they work") {
  Session s(with_pipe_edit(true));
  const auto out = s.core.use_tool(room::ToolId::cut_pipe);
  REQUIRE(out.size() == 1);
  CHECK(s.core.scene().state().info.text == "The pipe tools work in the pipe modeller");
  CHECK_FALSE(s.core.armed_pipe_tool().has_value());
}

TEST_CASE("pipe tools: captures/pipe_edit makes every edit, none refused") {
  auto bytes = record::read_file(std::string(IMC_SOURCE_DIR) + "/captures/pipe_edit.capture");
  REQUIRE(bytes.ok());
  const record::CaptureRead r = record::read_capture(bytes.value());
  REQUIRE(r.complete());
  CHECK(r.capture.info.pipe_edit);
  MasterReplay replay(r.capture.info);
  std::vector<protocol::Command> all = replay.start();
  for (const record::InputEvent& e : r.capture.events)
    for (protocol::Command& c : replay.feed(e)) all.push_back(std::move(c));
  std::vector<protocol::PipeEditOp> ops;
  std::vector<std::string> texts;
  int undos = 0, redos = 0;
  for (const protocol::Command& c : all) {
    undos += std::holds_alternative<protocol::Undo>(c);
    redos += std::holds_alternative<protocol::Redo>(c);
    if (const auto* e = std::get_if<protocol::PipeEdit>(&c)) ops.push_back(e->op);
    if (const auto* m = std::get_if<protocol::InfoMessage>(&c)) texts.push_back(m->text);
  }
  using Op = protocol::PipeEditOp;
  CHECK(ops == std::vector<Op>{Op::cut, Op::shorten, Op::radius, Op::radius, Op::remove});
  for (const char* done : {"Pipe cut", "Pipe shortened", "Segment radius 3.9 cm",
                           "Pipe radius 1.6 cm", "Pipe deleted"}) {
    CAPTURE(done);
    CHECK(std::find(texts.begin(), texts.end(), done) != texts.end());
  }
  CHECK(undos == 1);  // the delete undone and redone: the top pipe ends deleted
  CHECK(redos == 1);
  const replica::Scene& s = replay.core().scene();
  const mesh::PipeSet& set = s.state().pipes.set;
  REQUIRE(set.pipes.size() == 4);  // low, middle (cut), top (deleted), the cut's back part
  CHECK(set.pipes[2] == mesh::Pipe{});
  CHECK(set.pipes[0].radius_m == 0.025f);
  CHECK(set.pipes[0].centreline.back().x < 0.2f);  // shortened
  for (std::uint32_t p : {0u, 1u, 3u}) CHECK(mesh::pipe_rings(set, s.mesh(), p).ok());
  const auto report = mesh::validate(s.mesh());
  CHECK_MESSAGE(report.ok(), report.text());
}

}  // namespace imc::master
