// imc-replay chain --json (see chain_json.h).
#include "replay/chain_json.h"

#include <string>

#include "base/json.h"
#include "protocol/bytes.h"
#include "replica/scene.h"

namespace imc::replay {
namespace {

std::string hex(std::uint64_t v) {
  return base::json_string(protocol::hex64(v));
}

std::string line(const replica::Scene& s, std::uint64_t seq, std::string_view name,
                 const replica::Edit* edit) {
  const replica::UndoHistory& h = s.history();
  std::string out = "{\"seq\":" + std::to_string(seq) + ",\"command\":" + base::json_string(name);
  out += ",\"post_hash\":" + hex(s.hash());
  out += ",\"content_hash\":" + hex(s.content_hash());
  out += ",\"document_hash\":" + hex(s.document_hash());
  out += ",\"undo_depth\":" + std::to_string(h.undo_edits().size());
  out += ",\"redo_depth\":" + std::to_string(h.redo_edits().size());
  if (edit) {
    out += ",\"edit\":{\"kind\":" + base::json_string(replica::edit_name(edit->kind));
    out += ",\"first_seq\":" + std::to_string(edit->first_seq);
    out += ",\"last_seq\":" + std::to_string(edit->last_seq) + "}";
  }
  return out + "}";
}

}  // namespace

base::Result<std::vector<std::string>> chain_json(std::span<const record::LogEntry> log) {
  std::vector<std::string> out;
  replica::Scene s;
  out.push_back(line(s, 0, "INITIAL", nullptr));
  for (const record::LogEntry& e : log) {
    const std::size_t undo_before = s.history().undo_edits().size();
    const std::size_t redo_before = s.history().redo_edits().size();
    if (auto r = s.apply(e.command); !r) {
      return base::Error{base::ErrorKind::bad_structure,
                         "chain",
                         {},
                         "seq " + std::to_string(e.seq()) + ": " + r.rejection().message()};
    }
    if (s.hash() != e.post_hash) {
      return base::Error{base::ErrorKind::bad_hash,
                         "chain seq " + std::to_string(e.seq()),
                         {},
                         "post hash",
                         protocol::hex64(e.post_hash),
                         protocol::hex64(s.hash())};
    }
    // The edit an UNDO moved to the redo side, or a REDO back (when there was one).
    const replica::Edit* edit = nullptr;
    const auto& h = s.history();
    if (std::holds_alternative<protocol::Undo>(e.command) && h.redo_edits().size() > redo_before)
      edit = &h.redo_edits().back();
    if (std::holds_alternative<protocol::Redo>(e.command) && h.undo_edits().size() > undo_before)
      edit = &h.undo_edits().back();
    out.push_back(line(s, e.seq(), protocol::command_name(e.command), edit));
  }
  return out;
}

}  // namespace imc::replay
