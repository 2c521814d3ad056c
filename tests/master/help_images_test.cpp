// The info screen's help images (thesis §2.3.2, issue 15 item 6): selecting a tool sends
// its help image as INFO TEXTURE after the tool's other commands, once while it is shown,
// and only with MasterOptions::help_images (older captures replay without them).
#include <doctest/doctest.h>

#include <set>

#include "master/master_core.h"
#include "master/master_replay.h"
#include "room/help_images.h"
#include "tests/master/input_script.h"

namespace imc::master {
namespace {

using namespace protocol;

MasterOptions with_help() {
  MasterOptions o;
  o.help_images = true;
  o.scene_mode = true;
  return o;
}

std::vector<InfoTexture> textures(const std::vector<Command>& commands) {
  std::vector<InfoTexture> out;
  for (const Command& c : commands)
    if (const auto* t = std::get_if<InfoTexture>(&c)) out.push_back(*t);
  return out;
}

std::uint32_t be32(std::span<const std::uint8_t> b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
         (std::uint32_t{b[at + 2]} << 8) | std::uint32_t{b[at + 3]};
}

TEST_CASE("help images: one 128x128 PNG per selectable tool, ids in order, within the bound") {
  const auto all = room::help_images();
  REQUIRE(all.size() == 19);
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const room::HelpImage& h = all[i];
    CHECK(h.image_id == room::kHelpImageIdBase + i);
    names.insert(h.name);
    REQUIRE(h.png.size() > 33);
    CHECK(h.png.size() <= kMaxInfoImageBytes);
    CHECK(h.png[1] == 'P');
    CHECK(be32(h.png, 16) == 128);
    CHECK(be32(h.png, 20) == 128);
  }
  CHECK(names.size() == all.size());
  CHECK(all.front().name == "colour");  // sorted by file name
  CHECK(room::help_image(room::ToolId::sculpt_mode)->name == "sculpt");
  CHECK(room::help_image(static_cast<room::ToolId>(22))->name == "load");
  CHECK(room::help_image(room::ToolId::delete_object)->name == "delete");
  for (room::ToolId none : {room::ToolId::cursor_bigger, room::ToolId::cursor_smaller,
                            room::ToolId::save, room::ToolId::reset, room::ToolId::count})
    CHECK_FALSE(room::help_image(none).has_value());
}

TEST_CASE("help images: touching a tool (recorded input) sends its image after its message") {
  const DVec3 eyes{0.0, 1.5, 0.7}, hand{0.0, 1.3, 0.3};
  testing::InputScript s(eyes, hand);
  s.hold(0.2).click_tool(room::ToolId::sculpt_mode, hand);
  s.click_tool(room::ToolId::cursor_bigger, hand);  // selects nothing: no image
  s.click_tool(room::ToolId::sculpt_mode, hand);    // already shown: not sent again
  s.click_tool(room::ToolId::blob_cone, hand);
  MasterCore m(with_help());
  std::vector<Command> sent = m.start();
  std::vector<std::size_t> at;  // where each INFO TEXTURE went
  for (const InputFrame& f : s.frames())
    for (Command& c : m.on_input(f)) {
      if (std::holds_alternative<InfoTexture>(c)) at.push_back(sent.size());
      sent.push_back(std::move(c));
    }
  const std::vector<InfoTexture> t = textures(sent);
  REQUIRE(t.size() == 2);
  const room::HelpImage sculpt = *room::help_image(room::ToolId::sculpt_mode);
  const room::HelpImage cone = *room::help_image(room::ToolId::blob_cone);
  CHECK(t[0].image_id == sculpt.image_id);
  CHECK(t[0].image_bytes == Bytes(sculpt.png.begin(), sculpt.png.end()));
  CHECK(t[1].image_id == cone.image_id);
  CHECK(t[1].image_bytes == Bytes(cone.png.begin(), cone.png.end()));
  // SET_EDIT_MODE, TOOL_SELECT, the message, then the image.
  REQUIRE(at[0] >= 3);
  CHECK(std::holds_alternative<SetEditMode>(sent[at[0] - 3]));
  CHECK(std::holds_alternative<ToolSelect>(sent[at[0] - 2]));
  CHECK(std::get<InfoMessage>(sent[at[0] - 1]).text == "Sculpt mode");
  const replica::InfoScreenState& info = m.scene().state().info;
  CHECK(info.texture_id == cone.image_id);
  CHECK(info.texture_bytes == t[1].image_bytes);
  // A replica applying what was sent holds the same image and the same hash.
  replica::Scene replica;
  for (const Command& c : sent) REQUIRE(replica.apply(c).ok());
  CHECK(replica.state().info.texture_bytes == info.texture_bytes);
  CHECK(replica.hash() == m.scene().hash());
}

TEST_CASE("help images: every selecting tool sends exactly its own image, the others none") {
  MasterCore m(with_help());
  (void)m.start();
  for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(room::ToolId::count); ++i) {
    const auto id = static_cast<room::ToolId>(i);
    CAPTURE(i);
    const std::vector<Command> out = m.use_tool(id);
    const std::optional<room::HelpImage> help = room::help_image(id);
    const bool selects = std::any_of(out.begin(), out.end(), [](const Command& c) {
      return std::holds_alternative<ToolSelect>(c);
    });
    const std::vector<InfoTexture> t = textures(out);
    if (selects && help) {
      // Sent unless the previous tool showed the same image (the palette, the load slots).
      CHECK(m.scene().state().info.texture_id == help->image_id);
      CHECK(t.size() <= 1);
    } else {
      CHECK(t.empty());
      CHECK_FALSE((selects && !help));  // every tool that selects has an image
    }
  }
}

TEST_CASE("help images: off without the option, as older captures replay") {
  MasterCore m;
  (void)m.start();
  CHECK(textures(m.use_tool(room::ToolId::sculpt_mode)).empty());
  CHECK(textures(m.use_tool(room::ToolId::pipes)).empty());
  CHECK(m.scene().state().info.texture_bytes.empty());
  // The option travels through the capture info; a version 5 capture reads it off.
  record::CaptureInfo info;
  record_input_settings(with_help(), info);
  CHECK(info.help_images);
  CHECK(master_options_for(info).help_images);
  CHECK_FALSE(master_options_for(record::CaptureInfo{}).help_images);
}

}  // namespace
}  // namespace imc::master
