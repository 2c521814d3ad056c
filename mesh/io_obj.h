// Wavefront OBJ (thesis §3.5.1.1) to and from MeshData: v (optionally followed by an
// r g b [a] colour), vt, vn and f with the index forms v, v/vt, v//vn, v/vt/vn,
// negative (relative) indices, polygons triangulated by ear clipping in their
// best-fit plane (a convex one gives the fan from its first corner); comments,
// mtllib, usemtl, o, g, s, l, p tolerated. Format notes: docs/mesh_files.md. Pure
// functions on memory buffers; no threads. The replica parses imported blob meshes
// with it, so parsing is deterministic (IEEE arithmetic, no libm).
#pragma once

#include <string>
#include <string_view>

#include "mesh/ids.h"
#include "mesh/import.h"

namespace imc::mesh {

// Parses OBJ text. Errors read "<name>:<line>: <reason>"; nothing partial is returned.
base::Result<MeshData> parse_obj(std::string_view text, std::string_view name);

// OBJ text for `data`: "v x y z [r g b [a]]" with %.9g (float round-trips exactly),
// "vt u v" and "f a/a b/b c/c" when uvs are present, else "f a b c".
std::string write_obj(const MeshData& data);

}  // namespace imc::mesh
