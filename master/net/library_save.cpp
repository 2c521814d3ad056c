#include "master/net/library_save.h"

#include "master/net/mesh_library.h"

namespace imc::master::net {

SaveOutcome save_to_library(const std::string& dir, const std::string& name,
                            const SaveRequest& save) {
  SaveOutcome out;
  out.path = dir + "/" + name;
  const auto* data = reinterpret_cast<const std::uint8_t*>(save.ply_bytes.data());
  const std::span<const std::uint8_t> bytes(data, save.ply_bytes.size());
  const base::Status written =
      dir.empty() ? base::Status(base::Error{base::ErrorKind::io, name, {}, "no mesh directory"})
                  : write_library_file(dir, name, bytes);
  if (!written) {
    const std::string reason = written.error().message();
    out.log_line = "not saved: " + reason;
    out.commands.emplace_back(protocol::InfoMessage{.text = "Save failed: " + reason,
                                                    .color = {1.0f, 0.35f, 0.3f, 1.0f},
                                                    .duration_ms = kSaveFailedMessageMs});
    return out;
  }
  out.saved = true;
  out.log_line = "wrote " + out.path + " (" + std::to_string(bytes.size()) + " bytes)";
  out.slot =
      SavedMesh{name, protocol::MeshFormat::ply, protocol::Bytes(bytes.begin(), bytes.end())};
  out.commands.emplace_back(protocol::MeshSaved{.name = save.gallery_name});
  out.commands.emplace_back(protocol::InfoMessage{
      .text = "Saved " + name, .color = {1.0f, 1.0f, 1.0f, 1.0f}, .duration_ms = 3000});
  return out;
}

}  // namespace imc::master::net
