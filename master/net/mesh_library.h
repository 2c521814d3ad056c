// The mesh library (issue 12 item 5, docs/architecture.md "The mesh library"): the
// directory the save tool writes to ([session] mesh_dir, --mesh-dir; by default
// $XDG_DATA_HOME/imc/meshes, else ~/.local/share/imc/meshes) and the load slots read
// from, across sessions. IMC's saves (binary PLY, a .png thumbnail beside each when the
// master has a window) and .ply/.obj files put there by hand. Plain file I/O at the
// master's edge: nothing here is on the replicated path (what replicas see of the
// library comes to them as commands: MESH_SAVED for the gallery, LOAD_MESH with the
// bytes). Single-threaded.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "base/error.h"
#include "master/master_core.h"

namespace imc::master::net {

// $XDG_DATA_HOME/imc/meshes, else $HOME/.local/share/imc/meshes, else "imc-meshes".
[[nodiscard]] std::string default_mesh_dir();

// Writes `bytes` to dir/name durably: the directory is made when missing, the bytes go
// to a temporary file that is flushed to the disk (fsync) and renamed, then the
// directory is flushed, so a file of the library is either whole or absent. Errors
// (kind io) name the path and the system's reason, e.g. "/ro/meshes: cannot create the
// directory: Read-only file system".
[[nodiscard]] base::Status write_library_file(const std::string& dir, const std::string& name,
                                              std::span<const std::uint8_t> bytes);

// The library's newest `count` meshes (.ply and .obj, by modification time, newest
// first; equal times by name, the greater first), each with its file's bytes. A
// missing directory is an empty library. Files that cannot be read are left out and
// named in `skipped`.
struct LibraryListing {
  std::vector<SavedMesh> meshes;  // name: the file name, e.g. "blob-2026-12-17-08-01-02.ply"
  std::vector<base::Error> skipped;
};
[[nodiscard]] LibraryListing newest_library_meshes(const std::string& dir, std::size_t count);

// What the gallery shows for a library file: its name without the extension.
[[nodiscard]] std::string gallery_name(const std::string& file_name);

}  // namespace imc::master::net
