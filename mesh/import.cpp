// build_mesh and the file helpers shared by OBJ and PLY (see import.h and
// docs/mesh_files.md for the repair rules).
#include "mesh/import.h"

#include <algorithm>
#include <fstream>
#include <numeric>
#include <optional>
#include <unordered_map>

#include "base/det_math.h"
#include "mesh/edge_groups.h"
#include "mesh/io_obj.h"
#include "mesh/io_ply.h"
#include "mesh/normals.h"

namespace imc::mesh {
namespace {

using base::ErrorKind;
constexpr std::size_t kMaxListedWarnings = 100;  // a broken file must not yield gigabytes of text

struct Context {
  const MeshData& d;
  std::string_view name;
  const ImportOptions& opt;
  ImportReport& report;

  // Where a file element came from: its line, or for binary files the face number,
  // which starts the message ("x.ply: face 3: ...").
  struct Where {
    base::Location line;
    std::string face;
  };
  Where at_source(std::uint32_t s) const {
    if (d.sources_are_lines) return {base::at_line(s), {}};
    return {{}, "face " + std::to_string(s) + ": "};
  }
  Where at_vertex(std::uint32_t file_vertex) const {
    if (d.sources_are_lines && file_vertex < d.vertex_sources.size())
      return {base::at_line(d.vertex_sources[file_vertex]), {}};
    return {};
  }
  std::uint32_t source_of(std::size_t file_triangle) const {
    return file_triangle < d.triangle_sources.size() ? d.triangle_sources[file_triangle]
                                                     : static_cast<std::uint32_t>(file_triangle);
  }
  std::string vertex_name(std::uint32_t v) const {
    return "vertex " + std::to_string(v + d.index_base);
  }
  // Repairs are warnings; without `repair` the first one is the error.
  bool problem(const Where& where, std::string text) {
    base::Error e{ErrorKind::bad_structure, std::string(name), where.line, where.face + text};
    if (!opt.repair) {
      error = std::move(e);
      return false;
    }
    if (report.warnings.size() < kMaxListedWarnings) {
      report.warnings.push_back(e.message() + " (repaired)");
    } else {
      ++unlisted;
    }
    return true;
  }
  std::optional<base::Error> error;
  std::uint32_t unlisted = 0;  // repairs beyond kMaxListedWarnings, counted only
};

// Representative (lowest index) of each position's merge group.
std::vector<std::uint32_t> merge_positions(const std::vector<glm::vec3>& p, float distance) {
  const auto n = static_cast<std::uint32_t>(p.size());
  std::vector<std::uint32_t> rep(n);
  std::iota(rep.begin(), rep.end(), 0u);
  if (distance <= 0.0f) {
    // Equal positions (by value, so -0 == +0): sort by (x, y, z, index), groups are runs.
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    auto less = [&](std::uint32_t a, std::uint32_t b) {
      if (p[a].x != p[b].x) return p[a].x < p[b].x;
      if (p[a].y != p[b].y) return p[a].y < p[b].y;
      if (p[a].z != p[b].z) return p[a].z < p[b].z;
      return a < b;
    };
    std::sort(order.begin(), order.end(), less);
    for (std::uint32_t k = 1; k < n; ++k) {
      if (p[order[k]] == p[order[k - 1]]) rep[order[k]] = rep[order[k - 1]];
    }
    return rep;
  }
  // Within `distance`: cells of that size; each vertex, in index order, joins the
  // lowest-index earlier representative within reach, else becomes one itself.
  struct Key {
    long long x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      return static_cast<std::size_t>(k.x * 73856093LL ^ k.y * 19349663LL ^ k.z * 83492791LL);
    }
  };
  // Lookups and appends only, never iterated, so its order cannot reach the result. That
  // matters: build_mesh is on the replicated path (every replica's LOAD_MESH apply builds
  // the file's bytes, replica/scene_modelling.cpp), and its result is the same everywhere.
  std::unordered_map<Key, std::vector<std::uint32_t>, KeyHash> cells;
  const double cell = distance;
  const double d2 = static_cast<double>(distance) * distance;
  auto axis = [&](float v) {  // clamped so the conversion is defined; far cells just share
    const double c = std::floor(static_cast<double>(v) / cell);
    return static_cast<long long>(c < -1e15 ? -1e15 : c > 1e15 ? 1e15 : c);
  };
  auto key_of = [&](glm::vec3 q) { return Key{axis(q.x), axis(q.y), axis(q.z)}; };
  for (std::uint32_t i = 0; i < n; ++i) {
    const Key k = key_of(p[i]);
    std::uint32_t best = i;
    for (long long dx = -1; dx <= 1; ++dx) {
      for (long long dy = -1; dy <= 1; ++dy) {
        for (long long dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find(Key{k.x + dx, k.y + dy, k.z + dz});
          if (it == cells.end()) continue;
          for (const std::uint32_t j : it->second) {
            const glm::dvec3 e = glm::dvec3(p[i]) - glm::dvec3(p[j]);
            if (j < best && glm::dot(e, e) <= d2) best = j;
          }
        }
      }
    }
    rep[i] = best;
    if (best == i) cells[k].push_back(i);
  }
  return rep;
}

// Keeps each triangle whose edges stay manifold and consistently oriented, trying it
// flipped when as-is conflicts; drops the rest. File order decides who wins. The edges
// are numbered once (mesh/edge_groups.h); per edge, the directions the kept triangles
// use it in: bit 0 min -> max, bit 1 max -> min. A kept edge has at most one use per
// direction, so "two faces" is both bits.
bool filter_edges(Context& c, std::vector<std::uint32_t>& tris, std::vector<std::uint32_t>& src,
                  std::uint32_t vertex_count) {
  EdgeGroups groups = group_edges(tris, vertex_count);
  const std::vector<std::uint32_t> edge_of = std::move(groups.edge_of);
  std::vector<std::uint8_t> used(groups.edge_count(), 0);
  const auto direction = [](std::uint32_t x, std::uint32_t y) -> std::uint8_t {
    return x < y ? 1 : 2;
  };
  // Why the triangle v[0], v[1], v[2] does not fit (empty: it fits), the first conflicting
  // edge in face order; edge k (v[k] -> v[k+1]) is edge_of[e[k]].
  auto conflict = [&](const std::uint32_t(&v)[3], const std::uint32_t(&e)[3]) -> std::string {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t x = v[k];
      const std::uint32_t y = v[(k + 1) % 3];
      const std::uint8_t uses = used[edge_of[e[k]]];
      if (uses == 0) continue;
      const std::string edge = "edge " + std::to_string(std::min(x, y) + c.d.index_base) + "-" +
                               std::to_string(std::max(x, y) + c.d.index_base);
      if (uses == 3) return edge + " already has 2 faces (non-manifold edge)";
      if ((uses & direction(x, y)) != 0)
        return edge + " runs the same way in a neighbouring face (inconsistent orientation)";
    }
    return {};
  };
  std::size_t kept = 0;  // tris and src are compacted in place
  for (std::uint32_t t = 0; 3 * t < tris.size(); ++t) {
    std::uint32_t v[3] = {tris[3 * t], tris[3 * t + 1], tris[3 * t + 2]};
    std::uint32_t e[3] = {3 * t, 3 * t + 1, 3 * t + 2};
    if (std::string why = conflict(v, e); !why.empty()) {
      // Flipped (a, e, b): its edges a->e, e->b, b->a are corners 2, 1, 0 reversed.
      const std::uint32_t fv[3] = {v[0], v[2], v[1]};
      const std::uint32_t fe[3] = {e[2], e[1], e[0]};
      if (conflict(fv, fe).empty()) {
        if (!c.problem(c.at_source(src[t]), why + "; face flipped")) return false;
        std::copy(std::begin(fv), std::end(fv), v);
        std::copy(std::begin(fe), std::end(fe), e);
        ++c.report.flipped_faces;
      } else {
        if (!c.problem(c.at_source(src[t]), why + "; face dropped")) return false;
        ++c.report.dropped_faces;
        continue;
      }
    }
    for (int k = 0; k < 3; ++k) {
      used[edge_of[e[k]]] |= direction(v[k], v[(k + 1) % 3]);
      tris[3 * kept + k] = v[k];
    }
    src[kept++] = src[t];
  }
  tris.resize(3 * kept);
  src.resize(kept);
  return true;
}

// Gives each extra fan of a non-manifold vertex its own copy of the vertex.
bool split_fans(Context& c, std::vector<std::uint32_t>& tris, std::vector<std::uint32_t>& origin,
                std::uint32_t vertex_count) {
  const std::size_t nt = tris.size() / 3;
  std::vector<std::uint32_t> start(vertex_count + 1, 0);
  for (const std::uint32_t v : tris) ++start[v + 1];
  for (std::uint32_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<std::uint32_t> incident(tris.size());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) incident[fill[tris[3 * t + k]]++] = static_cast<std::uint32_t>(t);
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  // (other vertex, local tri)
  std::vector<std::uint32_t> parent;
  std::vector<std::uint32_t> copy_of_root;
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    const std::uint32_t n = start[v + 1] - start[v];
    if (n < 2) continue;
    parent.resize(n);
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](std::uint32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    pairs.clear();
    for (std::uint32_t l = 0; l < n; ++l) {
      const std::uint32_t t = incident[start[v] + l];
      for (int k = 0; k < 3; ++k) {
        if (tris[3 * t + k] != v) pairs.emplace_back(tris[3 * t + k], l);
      }
    }
    std::sort(pairs.begin(), pairs.end());
    for (std::size_t k = 1; k < pairs.size(); ++k) {
      if (pairs[k].first == pairs[k - 1].first) {
        const std::uint32_t a = find(pairs[k].second), b = find(pairs[k - 1].second);
        parent[std::max(a, b)] = std::min(a, b);  // root = lowest local index
      }
    }
    copy_of_root.assign(n, 0xFFFFFFFFu);
    std::uint32_t fans = 0;
    for (std::uint32_t l = 0; l < n; ++l) {
      const std::uint32_t root = find(l);
      if (root == 0) continue;  // the first fan keeps the vertex
      if (copy_of_root[root] == 0xFFFFFFFFu) {
        copy_of_root[root] = static_cast<std::uint32_t>(origin.size());
        origin.push_back(origin[v]);
        ++fans;
      }
      const std::uint32_t t = incident[start[v] + l];
      for (int k = 0; k < 3; ++k) {
        if (tris[3 * t + k] == v) tris[3 * t + k] = copy_of_root[root];
      }
    }
    if (fans > 0) {
      const std::uint32_t src_v = origin[v];
      if (!c.problem(c.at_vertex(src_v), c.vertex_name(src_v) + " joins " +
                                             std::to_string(fans + 1) +
                                             " separate fans (non-manifold vertex); split into " +
                                             std::to_string(fans + 1) + " vertices")) {
        return false;
      }
      c.report.split_vertices += fans;
    }
  }
  return true;
}

}  // namespace

base::Result<Imported> build_mesh(const MeshData& d, std::string_view name,
                                  const ImportOptions& opt) {
  auto fail = [name](ErrorKind kind, std::string why) {
    return base::Error{kind, std::string(name), {}, std::move(why)};
  };
  const std::size_t n = d.positions.size();
  if (d.triangles.size() % 3 != 0)
    return fail(ErrorKind::invalid_argument, "triangle list length is not a multiple of 3");
  if ((!d.colors.empty() && d.colors.size() != n) || (!d.uvs.empty() && d.uvs.size() != n)) {
    return fail(ErrorKind::invalid_argument, "attribute arrays do not match the vertex count");
  }
  if (n >= 0x7FFFFFFFu) return fail(ErrorKind::over_limit, "too many vertices");
  Imported result;
  ImportReport& report = result.report;
  report.warnings = d.warnings;
  Context c{d, name, opt, report, {}};
  if (d.triangles.empty()) return fail(ErrorKind::bad_structure, "no faces");
  for (const std::uint32_t v : d.triangles) {
    if (v >= n)
      return fail(ErrorKind::invalid_argument,
                  "triangle index " + std::to_string(v) + " out of range");
  }

  // 1. Merge coinciding positions.
  const std::vector<std::uint32_t> rep = merge_positions(d.positions, opt.merge_distance);
  for (std::uint32_t i = 0; i < n; ++i) report.merged_vertices += rep[i] != i ? 1 : 0;
  // 2. Remap, drop faces that degenerate to an edge or a point. `src` keeps each
  //    triangle's file source for messages.
  std::vector<std::uint32_t> tris;
  std::vector<std::uint32_t> src;
  tris.reserve(d.triangles.size());
  for (std::size_t t = 0; t < d.triangle_count(); ++t) {
    const std::uint32_t a = rep[d.triangles[3 * t]], b = rep[d.triangles[3 * t + 1]],
                        e = rep[d.triangles[3 * t + 2]];
    if (a == b || b == e || a == e) {
      if (!c.problem(c.at_source(c.source_of(t)), "face has a repeated vertex; face dropped"))
        return std::move(*c.error);
      ++report.dropped_faces;
      continue;
    }
    tris.insert(tris.end(), {a, b, e});
    src.push_back(c.source_of(t));
  }
  // 3. Manifold edges with consistent orientation.
  if (!filter_edges(c, tris, src, static_cast<std::uint32_t>(n))) return std::move(*c.error);
  if (tris.empty()) return fail(ErrorKind::bad_structure, "no faces left after repair");
  // 4. Non-manifold vertices; `origin` maps new vertex -> file vertex.
  std::vector<std::uint32_t> origin(n);
  std::iota(origin.begin(), origin.end(), 0u);
  if (!split_fans(c, tris, origin, static_cast<std::uint32_t>(n))) return std::move(*c.error);
  if (c.unlisted > 0) {
    report.warnings.push_back(std::string(name) + ": " + std::to_string(c.unlisted) +
                              " more repairs not listed");
  }
  // 5. Compact: drop vertices no face uses (merged ones and isolated ones).
  std::vector<std::uint32_t> new_index(origin.size(), 0xFFFFFFFFu);
  for (const std::uint32_t v : tris) new_index[v] = 0;
  std::uint32_t next = 0;
  std::uint32_t unused_file_vertices = 0;
  for (std::uint32_t v = 0; v < origin.size(); ++v) {
    if (new_index[v] == 0)
      new_index[v] = next++;
    else if (v < n && rep[v] == v)
      ++unused_file_vertices;
  }
  report.removed_vertices = unused_file_vertices;
  if (unused_file_vertices > 0) {
    report.warnings.push_back(std::string(name) + ": " + std::to_string(unused_file_vertices) +
                              " vertices not used by any face removed");
  }
  std::vector<glm::vec3> positions(next);
  std::vector<std::uint32_t> file_vertex(next);
  for (std::uint32_t v = 0; v < origin.size(); ++v) {
    if (new_index[v] == 0xFFFFFFFFu) continue;
    file_vertex[new_index[v]] = origin[v];
    positions[new_index[v]] = d.positions[origin[v]];
  }
  for (std::uint32_t& v : tris) v = new_index[v];
  // 6. Standard size: centre of the bounding box to the origin, farthest vertex at R.
  if (opt.target_radius > 0.0f) {
    glm::dvec3 lo(positions[0]), hi(positions[0]);
    for (const glm::vec3& p : positions) {
      lo = glm::min(lo, glm::dvec3(p));
      hi = glm::max(hi, glm::dvec3(p));
    }
    const glm::dvec3 centre = (lo + hi) * 0.5;
    double r2 = 0.0;
    for (const glm::vec3& p : positions) {
      const glm::dvec3 e = glm::dvec3(p) - centre;
      r2 = std::max(r2, glm::dot(e, e));
    }
    const double scale =
        r2 > 0.0 ? static_cast<double>(opt.target_radius) / base::det::sqrt(r2) : 1.0;
    for (glm::vec3& p : positions) p = glm::vec3((glm::dvec3(p) - centre) * scale);
    report.scale = scale;
    report.centre = centre;
  }
  // 7. Build the half-edge mesh.
  base::Result<Mesh> built = Mesh::from_triangles(positions, tris, opt.params);
  if (!built) return std::move(built).error().within(name);
  result.mesh = std::move(built.value());
  for (std::uint32_t v = 0; v < next; ++v) {
    if (!d.colors.empty()) result.mesh.set_color(VertexId(v), d.colors[file_vertex[v]]);
    if (!d.uvs.empty()) result.mesh.set_uv(VertexId(v), d.uvs[file_vertex[v]]);
  }
  // 8. Sharp edges.
  report.sharp_edges = detect_sharp_edges(result.mesh, opt.sharp_angle_deg);
  return result;
}

std::uint32_t detect_sharp_edges(Mesh& mesh, float angle_deg) {
  // The same predicate and limit as exceeds_dihedral in mesh/normals.h (used by
  // mark_sharp_edges_around), so a local re-detection after an edit never disagrees with
  // the import; each face's normal is computed once here.
  // base::det::sin/cos: base/det_math.h's own polynomials, bit-identical on every
  // compiler and OS (DESIGN.md §4), not libm.
  const float cos_limit =
      base::det::cos(static_cast<float>(static_cast<double>(angle_deg) * (base::det::kPi / 180.0)));
  std::vector<glm::vec3> normal(mesh.face_slots());
  for (std::uint32_t f = 0; f < mesh.face_slots(); ++f) {
    if (!mesh.is_deleted(FaceId(f))) normal[f] = face_normal(mesh, FaceId(f));
  }
  std::uint32_t count = 0;
  for (std::uint32_t i = 0; i < mesh.halfedge_slots(); ++i) {
    const HalfEdgeId h(i);
    if (mesh.is_deleted(h)) continue;
    const HalfEdgeId m = mesh.mate(h);
    if (m.is_valid() && m.idx < i) continue;  // each edge once, from its lower half-edge
    const bool sharp = m.is_valid() && normals_exceed_dihedral(normal[mesh.face(h).idx],
                                                               normal[mesh.face(m).idx], cos_limit);
    if (mesh.is_sharp(h) != sharp) mesh.set_sharp(h, sharp);
    count += sharp ? 1 : 0;
  }
  return count;
}

MeshData mesh_to_data(const Mesh& mesh) {
  MeshData d;
  std::vector<std::uint32_t> index(mesh.vertex_slots(), 0xFFFFFFFFu);
  bool any_color = false;
  bool any_uv = false;
  for (std::uint32_t i = 0; i < mesh.vertex_slots(); ++i) {
    const VertexId v(i);
    if (mesh.is_deleted(v)) continue;
    index[i] = static_cast<std::uint32_t>(d.positions.size());
    d.positions.push_back(mesh.position(v));
    d.colors.push_back(mesh.color(v));
    d.uvs.push_back(mesh.uv(v));
    any_color = any_color || mesh.color(v) != Mesh::kDefaultColor;
    any_uv = any_uv || mesh.uv(v) != glm::vec2(0.0f);
  }
  if (!any_color) d.colors.clear();
  if (!any_uv) d.uvs.clear();
  for (std::uint32_t f = 0; f < mesh.face_slots(); ++f) {
    if (mesh.is_deleted(FaceId(f))) continue;
    for (const VertexId v : mesh.face_vertices(FaceId(f))) d.triangles.push_back(index[v.idx]);
    d.triangle_sources.push_back(f);
  }
  d.sources_are_lines = false;
  return d;
}

// ---- files ---------------------------------------------------------------------------
namespace {
constexpr std::size_t kMaxFileBytes = std::size_t{1} << 31;

std::string extension_of(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of("/\\");
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot + 1);
  for (char& ch : ext) ch = static_cast<char>(ch >= 'A' && ch <= 'Z' ? ch - 'A' + 'a' : ch);
  return ext;
}
}  // namespace

base::Result<FileFormat> format_for_path(const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext == "obj") return FileFormat::obj;
  if (ext == "ply") return FileFormat::ply_binary;
  return base::Error{ErrorKind::unsupported,
                     path,
                     {},
                     "unknown mesh file extension '" + ext + "' (expected .obj or .ply)"};
}

base::Result<MeshData> read_mesh_data(const std::string& path) {
  base::Result<FileFormat> format = format_for_path(path);
  if (!format) return std::move(format).error();
  auto fail = [&path](ErrorKind kind, std::string why) {
    return base::Error{kind, path, {}, std::move(why)};
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorKind::io, "cannot open file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0 || static_cast<std::size_t>(size) > kMaxFileBytes) {
    return fail(ErrorKind::over_limit, "file too large (limit 2 GiB)");
  }
  in.seekg(0, std::ios::beg);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (!in.read(bytes.data(), size)) return fail(ErrorKind::io, "read error");
  return *format == FileFormat::obj ? parse_obj(bytes, path) : parse_ply(bytes, path);
}

base::Result<Imported> import_mesh_file(const std::string& path, const ImportOptions& options) {
  base::Result<MeshData> data = read_mesh_data(path);
  if (!data) return std::move(data).error();
  return build_mesh(*data, path, options);
}

base::Result<std::size_t> write_mesh_data(const MeshData& data, const std::string& path,
                                          FileFormat format) {
  std::string bytes;
  if (format == FileFormat::obj)
    bytes = write_obj(data);
  else {
    PlyWriteOptions o;
    o.encoding =
        format == FileFormat::ply_ascii ? PlyEncoding::ascii : PlyEncoding::binary_little_endian;
    bytes = write_ply(data, o);
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return base::Error{ErrorKind::io, path, {}, "cannot create file"};
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) return base::Error{ErrorKind::io, path, {}, "write error"};
  return bytes.size();
}

base::Result<std::size_t> write_mesh_file(const Mesh& mesh, const std::string& path,
                                          FileFormat format) {
  return write_mesh_data(mesh_to_data(mesh), path, format);
}

}  // namespace imc::mesh
