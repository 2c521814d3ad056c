// Stanford PLY (thesis §3.5.1.2) to and from MeshData: ascii, binary_little_endian
// and binary_big_endian; vertex x y z, nx ny nz, s t / u v, red green blue alpha
// (integer types scaled by 1/255, float types as is; IMC's float imc_c0..3 win when
// present, mesh/ply_meta.h); face lists vertex_indices or
// vertex_index with any integer count and index type; polygons ear-clipped in their
// best-fit plane (mesh/polygon.h; a convex one gives the fan). Every other
// element and property is skipped by its declared type. Format notes:
// docs/mesh_files.md. Pure functions on memory buffers; not on the replicated path.
#pragma once

#include <string>
#include <string_view>

#include "mesh/ids.h"
#include "mesh/import.h"

namespace imc::mesh {

// Errors read "<name>:<line>: <reason>" in the header and in ascii bodies, and
// "<name> at offset <offset>: <reason>" in binary bodies. Nothing partial is returned.
base::Result<MeshData> parse_ply(std::string_view bytes, std::string_view name);

enum class PlyEncoding { ascii, binary_little_endian };

struct PlyWriteOptions {
  PlyEncoding encoding = PlyEncoding::binary_little_endian;
  // false: colours as float properties (exact); true: as uchar (x 255, rounded).
  bool color_as_uchar = false;
};

// Writes positions (float), uvs (float s t) and colours when present, and faces as
// "property list uchar int vertex_indices". ascii floats use %.9g (exact round trip).
std::string write_ply(const MeshData& data, const PlyWriteOptions& options = {});

}  // namespace imc::mesh
