// OBJ parser and writer (see io_obj.h, docs/mesh_files.md).
#include "mesh/io_obj.h"

#include "mesh/polygon.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

namespace imc::mesh {
namespace {

constexpr std::size_t kMaxPolygonCorners = 1024;

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

// Whitespace-separated tokens of one line (comment already cut off).
std::vector<std::string_view> split_tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

bool parse_float(std::string_view token, float& out) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;  // from_chars rejects a leading '+'
  const auto [ptr, ec] = std::from_chars(first, last, out);
  return ec == std::errc() && ptr == last;
}

bool parse_int(std::string_view token, long long& out) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, out);
  return ec == std::errc() && ptr == last;
}

struct Corner {
  long long v = 0, vt = 0, vn = 0;  // resolved 1-based, 0 = absent
};

struct Parser {
  std::string_view name;
  std::uint32_t line_no = 0;
  std::vector<glm::vec3> positions;
  std::vector<glm::vec4> colors;  // parallel to positions when any v had a colour
  bool any_color = false;
  std::vector<glm::vec2> texcoords;
  std::vector<glm::vec3> normals;
  std::vector<std::uint32_t> vertex_lines;
  struct Polygon {
    std::uint32_t line;
    std::vector<Corner> corners;
  };
  std::vector<Polygon> polygons;
  std::vector<std::string> warnings;
  std::uint32_t ignored_lines = 0;

  // "<name>:<line>: " for warnings; errors carry the same as their context and location.
  std::string where() const { return std::string(name) + ":" + std::to_string(line_no) + ": "; }
  // An error at the current line: "cube.obj:12: face index 9 out of range (8 vertices)".
  base::Error fail(std::string why) const {
    return base::Error{base::ErrorKind::syntax, std::string(name), base::at_line(line_no),
                       std::move(why)};
  }

  base::Status parse_line(std::string_view line);
  base::Status parse_vertex(const std::vector<std::string_view>& t);
  base::Status parse_face(const std::vector<std::string_view>& t);
  base::Status resolve_index(std::string_view token, std::size_t count, const char* what,
                             const char* plural, long long& out);
};

base::Status Parser::parse_vertex(const std::vector<std::string_view>& t) {
  // v x y z [w] | v x y z r g b | v x y z r g b a
  if (t.size() < 4 || t.size() > 8 || t.size() == 6) {
    return fail("expected 3, 4, 6 or 7 numbers after 'v', got " + std::to_string(t.size() - 1));
  }
  float values[7] = {0, 0, 0, 0, 0, 0, 1};
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!parse_float(t[i], values[i - 1])) {
      return fail("vertex coordinate " + std::to_string(i) + " is not a number: '" +
                  std::string(t[i]) + "'");
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (!(values[i] == values[i] && values[i] - values[i] == 0.0f)) {
      return fail("vertex coordinate " + std::to_string(i + 1) + " is not finite");
    }
  }
  positions.push_back({values[0], values[1], values[2]});
  vertex_lines.push_back(line_no);
  const bool has_color = t.size() >= 7;  // 4 numbers: homogeneous w, ignored
  if (has_color && !any_color) {
    any_color = true;
    colors.assign(positions.size() - 1, Mesh::kDefaultColor);
  }
  if (any_color) {
    colors.push_back(
        has_color ? glm::vec4(values[3], values[4], values[5], t.size() == 8 ? values[6] : 1.0f)
                  : Mesh::kDefaultColor);
  }
  return base::Ok{};
}

base::Status Parser::resolve_index(std::string_view token, std::size_t count, const char* what,
                                   const char* plural, long long& out) {
  long long i = 0;
  if (!parse_int(token, i))
    return fail(std::string(what) + " index '" + std::string(token) + "' is not an integer");
  if (i == 0) return fail(std::string(what) + " index 0 is invalid (OBJ indices start at 1)");
  if (i < 0) {
    // Relative to the elements defined so far.
    const long long resolved = static_cast<long long>(count) + 1 + i;
    if (resolved < 1) {
      return fail(std::string(what) + " index " + std::to_string(i) + " out of range (" +
                  std::to_string(count) + " " + plural + " so far)");
    }
    i = resolved;
  }
  out = i;  // positive indices are checked against the final counts (forward use)
  return base::Ok{};
}

base::Status Parser::parse_face(const std::vector<std::string_view>& t) {
  if (t.size() < 4)
    return fail("face needs at least 3 vertices, got " + std::to_string(t.size() - 1));
  if (t.size() - 1 > kMaxPolygonCorners) {
    return fail("face has " + std::to_string(t.size() - 1) + " vertices, more than " +
                std::to_string(kMaxPolygonCorners));
  }
  Polygon poly{line_no, {}};
  poly.corners.reserve(t.size() - 1);
  for (std::size_t k = 1; k < t.size(); ++k) {
    const std::string_view tok = t[k];
    const std::size_t s1 = tok.find('/');
    const std::size_t s2 = s1 == std::string_view::npos ? s1 : tok.find('/', s1 + 1);
    if (s2 != std::string_view::npos && tok.find('/', s2 + 1) != std::string_view::npos) {
      return fail("face corner '" + std::string(tok) + "' has more than 3 parts");
    }
    Corner c;
    base::Status err =
        resolve_index(tok.substr(0, s1), positions.size(), "vertex", "vertices", c.v);
    if (!err) return err;
    if (s1 != std::string_view::npos) {
      const std::string_view vt =
          tok.substr(s1 + 1, s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
      if (!vt.empty()) {
        err =
            resolve_index(vt, texcoords.size(), "texture coordinate", "texture coordinates", c.vt);
        if (!err) return err;
      } else if (s2 == std::string_view::npos) {
        return fail("face corner '" + std::string(tok) + "' has an empty texture index");
      }
      if (s2 != std::string_view::npos) {
        err = resolve_index(tok.substr(s2 + 1), normals.size(), "normal", "normals", c.vn);
        if (!err) return err;
      }
    }
    poly.corners.push_back(c);
  }
  polygons.push_back(std::move(poly));
  return base::Ok{};
}

base::Status Parser::parse_line(std::string_view line) {
  const std::size_t hash = line.find('#');
  if (hash != std::string_view::npos) line = line.substr(0, hash);
  const std::vector<std::string_view> t = split_tokens(line);
  if (t.empty()) return base::Ok{};
  const std::string_view key = t[0];
  if (key == "v") return parse_vertex(t);
  if (key == "f") return parse_face(t);
  if (key == "vt" || key == "vn") {
    const std::size_t need = key == "vt" ? 1 : 3;
    const std::size_t max = 3;
    if (t.size() - 1 < need || t.size() - 1 > max) {
      return fail(std::string("expected ") + (need == max ? "3" : "1 to 3") + " numbers after '" +
                  std::string(key) + "', got " + std::to_string(t.size() - 1));
    }
    float v[3] = {0, 0, 0};
    for (std::size_t i = 1; i < t.size(); ++i) {
      if (!parse_float(t[i], v[i - 1])) {
        return fail(std::string(key) + " value " + std::to_string(i) + " is not a number: '" +
                    std::string(t[i]) + "'");
      }
    }
    if (key == "vt")
      texcoords.push_back({v[0], v[1]});
    else
      normals.push_back({v[0], v[1], v[2]});
    return base::Ok{};
  }
  if (key == "mtllib" || key == "usemtl" || key == "o" || key == "g" || key == "s" || key == "l" ||
      key == "p") {
    return base::Ok{};
  }
  ++ignored_lines;
  if (ignored_lines == 1)
    warnings.push_back(where() + "unsupported statement '" + std::string(key) + "' ignored");
  return base::Ok{};
}

}  // namespace

base::Result<MeshData> parse_obj(std::string_view text, std::string_view name) {
  Parser p;
  p.name = name;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    ++p.line_no;
    std::string_view line = text.substr(pos, end - pos);
    if (line.find('\0') != std::string_view::npos) {
      return p.fail("NUL byte in text (binary file?)");
    }
    if (base::Status parsed = p.parse_line(line); !parsed) return std::move(parsed).error();
    pos = end + 1;
  }
  if (p.ignored_lines > 1) {
    p.warnings.push_back(std::string(name) + ": " + std::to_string(p.ignored_lines) +
                         " unsupported statements ignored");
  }

  MeshData d;
  const std::size_t nv = p.positions.size();
  d.positions = std::move(p.positions);
  d.vertex_sources = std::move(p.vertex_lines);
  if (p.any_color) d.colors = std::move(p.colors);
  bool any_vt = false;
  bool any_vn = false;
  for (const auto& poly : p.polygons) {
    for (const Corner& c : poly.corners) {
      any_vt = any_vt || c.vt != 0;
      any_vn = any_vn || c.vn != 0;
    }
  }
  // One uv / normal per vertex: the first corner that names one wins (OBJ seams,
  // where one position has several vt, cannot be represented; documented).
  std::vector<std::uint32_t> corners;
  std::vector<std::uint8_t> uv_set(any_vt ? nv : 0, 0);
  std::vector<std::uint8_t> n_set(any_vn ? nv : 0, 0);
  if (any_vt) d.uvs.assign(nv, glm::vec2(0.0f));
  if (any_vn) d.normals.assign(nv, glm::vec3(0.0f));
  for (const auto& poly : p.polygons) {
    p.line_no = poly.line;
    for (const Corner& c : poly.corners) {
      if (c.v > static_cast<long long>(nv)) {
        return p.fail("face index " + std::to_string(c.v) + " out of range (" + std::to_string(nv) +
                      " vertices)");
      }
      if (c.vt > static_cast<long long>(p.texcoords.size())) {
        return p.fail("texture coordinate index " + std::to_string(c.vt) + " out of range (" +
                      std::to_string(p.texcoords.size()) + " texture coordinates)");
      }
      if (c.vn > static_cast<long long>(p.normals.size())) {
        return p.fail("normal index " + std::to_string(c.vn) + " out of range (" +
                      std::to_string(p.normals.size()) + " normals)");
      }
      const auto v = static_cast<std::size_t>(c.v - 1);
      if (c.vt != 0 && !uv_set[v]) {
        d.uvs[v] = p.texcoords[static_cast<std::size_t>(c.vt - 1)];
        uv_set[v] = 1;
      }
      if (c.vn != 0 && !n_set[v]) {
        d.normals[v] = p.normals[static_cast<std::size_t>(c.vn - 1)];
        n_set[v] = 1;
      }
    }
    // Triangles as is; larger polygons by ear clipping (a convex one gives the fan).
    if (poly.corners.size() == 3) {
      for (const Corner& c : poly.corners)
        d.triangles.push_back(static_cast<std::uint32_t>(c.v - 1));
      d.triangle_sources.push_back(poly.line);
    } else {
      corners.clear();
      for (const Corner& c : poly.corners) corners.push_back(static_cast<std::uint32_t>(c.v - 1));
      const std::size_t before = d.triangles.size();
      if (auto t = triangulate_polygon(d.positions, corners, d.triangles); !t) {
        return p.fail("face with " + std::to_string(poly.corners.size()) +
                      " corners cannot be triangulated: " + t.error().message());
      }
      d.triangle_sources.insert(d.triangle_sources.end(), (d.triangles.size() - before) / 3,
                                poly.line);
    }
  }
  d.sources_are_lines = true;
  d.index_base = 1;
  d.warnings = std::move(p.warnings);
  return d;
}

namespace {
void append_floats(std::string& out, const char* prefix, const float* v, int n) {
  char buf[32];
  out += prefix;
  for (int i = 0; i < n; ++i) {
    const int len = std::snprintf(buf, sizeof buf, " %.9g", static_cast<double>(v[i]));
    out.append(buf, static_cast<std::size_t>(len));
  }
  out += '\n';
}
}  // namespace

std::string write_obj(const MeshData& data) {
  std::string out = "# IMC mesh: " + std::to_string(data.positions.size()) + " vertices, " +
                    std::to_string(data.triangle_count()) + " triangles\n";
  const bool colors = data.colors.size() == data.positions.size() && !data.colors.empty();
  bool alpha = false;
  for (const glm::vec4& c : data.colors) alpha = alpha || c.a != 1.0f;
  for (std::size_t i = 0; i < data.positions.size(); ++i) {
    float v[7] = {data.positions[i].x, data.positions[i].y, data.positions[i].z, 0, 0, 0, 0};
    int n = 3;
    if (colors) {
      const glm::vec4 c = data.colors[i];
      v[3] = c.r, v[4] = c.g, v[5] = c.b, v[6] = c.a;
      n = alpha ? 7 : 6;
    }
    append_floats(out, "v", v, n);
  }
  const bool uvs = data.uvs.size() == data.positions.size() && !data.uvs.empty();
  if (uvs) {
    for (const glm::vec2& t : data.uvs) {
      const float uv[2] = {t.x, t.y};
      append_floats(out, "vt", uv, 2);
    }
  }
  for (std::size_t f = 0; f + 2 < data.triangles.size(); f += 3) {
    out += 'f';
    for (int k = 0; k < 3; ++k) {
      const std::string idx = std::to_string(data.triangles[f + static_cast<std::size_t>(k)] + 1);
      out += ' ';
      out += idx;
      if (uvs) out += "/" + idx;
    }
    out += '\n';
  }
  return out;
}

}  // namespace imc::mesh
