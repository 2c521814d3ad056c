// IMC objects in standard PLY files (see ply_meta.h, docs/mesh_files.md).
#include "mesh/ply_meta.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "mesh/io_ply.h"

namespace imc::mesh {
namespace {

using base::ErrorKind;

constexpr std::size_t kPointsPerLine = 16;
constexpr std::string_view kPrefix = "comment IMC ";

void put_u32(std::string& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out += static_cast<char>((v >> (8 * k)) & 0xFFu);
}
void put_float(std::string& out, float f) {
  put_u32(out, std::bit_cast<std::uint32_t>(f));
}
std::uint8_t to_uchar(float c) {
  const float s = c * 255.0f + 0.5f;
  return s <= 0.0f ? 0 : s >= 255.0f ? 255 : static_cast<std::uint8_t>(s);
}

// %.9g: nine significant digits read back to the same binary32.
std::string num(float f) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(f));
  return std::string(buf, static_cast<std::size_t>(n));
}
std::string nums(std::initializer_list<float> fs) {
  std::string s;
  for (float f : fs) s.append(1, ' ').append(num(f));
  return s;
}

// The display colour of a vertex: RGBA as is; a landscape's weights as the weighted
// mean of the material colours (as the renderer blends them, plain grass for none).
glm::vec4 display_colour(ObjectKind kind, glm::vec4 c, const ImcPlyWriteOptions& o) {
  if (kind != ObjectKind::landscape) return c;
  float sum = 0.0f;
  for (int k = 0; k < 4; ++k) sum += c[k] > 0.0f ? c[k] : 0.0f;
  if (!(sum > 0.0f)) return glm::vec4(o.material_rgb[1], 1.0f);
  glm::vec3 rgb(0.0f);
  for (int k = 0; k < 4; ++k) rgb += o.material_rgb[k] * ((c[k] > 0.0f ? c[k] : 0.0f) / sum);
  return glm::vec4(rgb, 1.0f);
}

void append_pipe_end(std::string& out, std::size_t p, const char* side, const PipeEnd& e,
                     const std::vector<std::uint32_t>& index) {
  out += std::string(kPrefix) + "pipe " + std::to_string(p) + " " + side + " frame" +
         nums({e.frame_x.x, e.frame_x.y, e.frame_x.z}) + " ring";
  for (VertexId v : e.ring)
    out.append(1, ' ').append(std::to_string(v.idx < index.size() ? index[v.idx] : 0xFFFFFFFFu));
  out += "\n";
}

std::string meta_comments(const Mesh& mesh, const ImcObjectMeta& meta) {
  const ObjectTransform& t = meta.transform;
  const std::string pre(kPrefix);
  std::string out = pre + "object " + std::to_string(kImcObjectVersion) + "\n";
  out += pre + "kind " + std::string(object_kind_word(meta.kind)) + "\n";
  out += pre + "position" + nums({t.position_m.x, t.position_m.y, t.position_m.z}) + "\n";
  out += pre + "rotation" +
         nums({t.rotation_wxyz[0], t.rotation_wxyz[1], t.rotation_wxyz[2], t.rotation_wxyz[3]}) +
         "\n";
  out += pre + "scale" + nums({t.scale}) + "\n";
  out += pre + "colours " + (meta.kind == ObjectKind::landscape ? "weights" : "rgba") + "\n";
  if (meta.kind != ObjectKind::pipes) return out;
  std::vector<std::uint32_t> index(mesh.vertex_slots(), 0xFFFFFFFFu);
  std::uint32_t n = 0;
  for (std::uint32_t i = 0; i < mesh.vertex_slots(); ++i)
    if (!mesh.is_deleted(VertexId(i))) index[i] = n++;
  out += pre + "pipes " + std::to_string(meta.pipes.pipes.size()) + "\n";
  for (std::size_t p = 0; p < meta.pipes.pipes.size(); ++p) {
    const Pipe& pipe = meta.pipes.pipes[p];
    const std::string head = pre + "pipe " + std::to_string(p) + " ";
    out += head + "radius" + nums({pipe.radius_m}) + " sides " + std::to_string(pipe.sides) +
           " front_index " + std::to_string(pipe.front_index) + " colour" +
           nums({pipe.color.r, pipe.color.g, pipe.color.b, pipe.color.a}) + " points " +
           std::to_string(pipe.centreline.size()) + "\n";
    for (std::size_t i = 0; i < pipe.centreline.size(); i += kPointsPerLine) {
      out += head + "points";
      for (std::size_t k = i; k < pipe.centreline.size() && k < i + kPointsPerLine; ++k)
        out += nums({pipe.centreline[k].x, pipe.centreline[k].y, pipe.centreline[k].z});
      out += "\n";
    }
    append_pipe_end(out, p, "front", pipe.front, index);
    append_pipe_end(out, p, "back", pipe.back, index);
  }
  return out;
}

}  // namespace

std::vector<glm::vec4> shown_colours(const ImcPly& file, const ImcPlyWriteOptions& options) {
  const ObjectKind kind = file.meta ? file.meta->kind : ObjectKind::imported;
  std::vector<glm::vec4> out;
  out.reserve(file.data.colors.size());
  for (const glm::vec4& c : file.data.colors) out.push_back(display_colour(kind, c, options));
  return out;
}

std::string_view object_kind_word(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::blob:
      return "blob";
    case ObjectKind::landscape:
      return "landscape";
    case ObjectKind::pipes:
      return "pipes";
    case ObjectKind::imported:
      break;
  }
  return "imported";
}

std::string write_imc_ply(const Mesh& mesh, const ImcObjectMeta& meta,
                          const ImcPlyWriteOptions& options) {
  MeshData d = mesh_to_data(mesh);
  if (d.colors.empty()) d.colors.assign(d.positions.size(), Mesh::kDefaultColor);
  const bool uvs = !d.uvs.empty();
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment IMC mesh\n";
  out += meta_comments(mesh, meta);
  out += "element vertex " + std::to_string(d.positions.size()) + "\n";
  out += "property float x\nproperty float y\nproperty float z\n";
  if (uvs) out += "property float s\nproperty float t\n";
  out += "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n";
  out +=
      "property float imc_c0\nproperty float imc_c1\nproperty float imc_c2\n"
      "property float imc_c3\n";
  out += "element face " + std::to_string(d.triangle_count()) + "\n";
  out += "property list uchar int vertex_indices\nend_header\n";
  for (std::size_t i = 0; i < d.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) put_float(out, d.positions[i][k]);
    if (uvs) put_float(out, d.uvs[i].x), put_float(out, d.uvs[i].y);
    const glm::vec4 shown = display_colour(meta.kind, d.colors[i], options);
    for (int k = 0; k < 4; ++k) out += static_cast<char>(to_uchar(shown[k]));
    for (int k = 0; k < 4; ++k) put_float(out, d.colors[i][k]);
  }
  for (std::size_t t = 0; t + 2 < d.triangles.size(); t += 3) {
    out += static_cast<char>(3);
    for (std::size_t k = 0; k < 3; ++k) put_u32(out, d.triangles[t + k]);
  }
  return out;
}

namespace {

std::vector<std::string_view> tokens_of(std::string_view line) {
  std::vector<std::string_view> t;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) t.push_back(line.substr(i, j - i));
    i = j;
  }
  return t;
}

// The IMC comment lines of one header, in order; each failure is a sentence for the
// line's error.
class MetaParser {
 public:
  explicit MetaParser(std::size_t vertex_count) : vertex_count_(vertex_count) {}

  // `t`: the tokens after "comment IMC". Returns the reason when the line is wrong.
  std::optional<std::string> line(const std::vector<std::string_view>& t) {
    const std::string_view key = t[0];
    if (!have_object_) {
      if (key != "object")
        return "'object " + std::to_string(kImcObjectVersion) + "' must come first";
      if (t.size() != 2) return "'object' expects a version";
      if (t[1] != "1")
        return "unsupported IMC object version '" + std::string(t[1]) + "' (this reader knows 1)";
      have_object_ = true;
      return std::nullopt;
    }
    if (key == "object") return "a second 'object' line";
    if (key == "kind") return kind(t);
    if (key == "position") return floats(t, 3, &meta_.transform.position_m.x);
    if (key == "rotation") return rotation(t);
    if (key == "scale") {
      if (auto e = floats(t, 1, &meta_.transform.scale)) return e;
      if (!(meta_.transform.scale > 0.0f)) return "'scale' must be > 0, got " + std::string(t[1]);
      return std::nullopt;
    }
    if (key == "colours") {
      if (t.size() == 2 && (t[1] == "rgba" || t[1] == "weights")) return std::nullopt;
      return "'colours' expects rgba or weights";
    }
    if (key == "pipes") {
      if (t.size() != 2 || !integer(t[1], pipes_declared_)) return "'pipes' expects a count";
      have_pipes_ = true;
      return std::nullopt;
    }
    if (key == "pipe") return pipe(t);
    return "unknown key '" + std::string(key) + "'";
  }

  // What is missing at the end of the header, if anything.
  std::optional<std::string> finish() const {
    if (!have_kind_) return std::string("no 'kind' line");
    if (have_pipes_ != (meta_.kind == ObjectKind::pipes))
      return std::string(have_pipes_ ? "'pipes' in an object of kind "
                                     : "no 'pipes' line in kind ") +
             std::string(object_kind_word(meta_.kind));
    if (meta_.pipes.pipes.size() != pipes_declared_)
      return "'pipes " + std::to_string(pipes_declared_) + "' but " +
             std::to_string(meta_.pipes.pipes.size()) + " pipe lines";
    for (std::size_t p = 0; p < points_declared_.size(); ++p) {
      if (meta_.pipes.pipes[p].centreline.size() != points_declared_[p])
        return "pipe " + std::to_string(p) + " declares " + std::to_string(points_declared_[p]) +
               " points, has " + std::to_string(meta_.pipes.pipes[p].centreline.size());
    }
    return std::nullopt;
  }

  bool any() const { return have_object_; }
  ImcObjectMeta take() { return std::move(meta_); }

 private:
  static bool number(std::string_view s, float& out) {
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && p == s.data() + s.size() && std::isfinite(out);
  }
  template <class T>
  static bool integer(std::string_view s, T& out) {
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && p == s.data() + s.size();
  }
  // t[first..first+n) into out[0..n): "'<t[0]>' expects n numbers, got m".
  static std::optional<std::string> floats(const std::vector<std::string_view>& t, std::size_t n,
                                           float* out, std::size_t first = 1) {
    if (t.size() != first + n)
      return std::string(1, '\'')
          .append(t[0])
          .append("' expects ")
          .append(std::to_string(n))
          .append(" numbers, got ")
          .append(std::to_string(t.size() - first));
    for (std::size_t i = 0; i < n; ++i) {
      if (!number(t[first + i], out[i]))
        return std::string(1, '\'')
            .append(t[0])
            .append("': '")
            .append(t[first + i])
            .append("' is not a finite number");
    }
    return std::nullopt;
  }
  std::optional<std::string> kind(const std::vector<std::string_view>& t) {
    if (have_kind_) return "a second 'kind' line";
    have_kind_ = true;
    for (ObjectKind k :
         {ObjectKind::blob, ObjectKind::landscape, ObjectKind::pipes, ObjectKind::imported}) {
      if (t.size() == 2 && t[1] == object_kind_word(k)) {
        meta_.kind = k;
        return std::nullopt;
      }
    }
    return "unknown kind '" + (t.size() > 1 ? std::string(t[1]) : std::string()) +
           "' (blob, landscape, pipes or imported)";
  }
  std::optional<std::string> rotation(const std::vector<std::string_view>& t) {
    glm::vec4& q = meta_.transform.rotation_wxyz;
    if (auto e = floats(t, 4, &q[0])) return e;
    const float n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    if (!(n2 > 0.9999f && n2 < 1.0001f))
      return "'rotation' is not a unit quaternion (|q|^2 = " + num(n2) + ")";
    return std::nullopt;
  }
  // pipe P radius R sides S front_index F colour r g b a points K
  // pipe P points x y z ...
  // pipe P front|back frame fx fy fz ring i0 i1 ...
  std::optional<std::string> pipe(const std::vector<std::string_view>& t) {
    std::size_t p = 0;
    if (t.size() < 3 || !integer(t[1], p))
      return std::string("'pipe' expects an index and a field");
    std::vector<Pipe>& pipes = meta_.pipes.pipes;
    if (t[2] == "radius") {
      if (p != pipes.size() || p >= pipes_declared_)
        return "pipe " + std::to_string(p) + " out of order (expected pipe " +
               std::to_string(pipes.size()) + " of " + std::to_string(pipes_declared_) + ")";
      Pipe pipe;
      std::size_t points = 0;
      if (t.size() != 15 || t[4] != "sides" || t[6] != "front_index" || t[8] != "colour" ||
          t[13] != "points" || !number(t[3], pipe.radius_m) || !integer(t[5], pipe.sides) ||
          !integer(t[7], pipe.front_index) || !integer(t[14], points) ||
          !number(t[9], pipe.color.r) || !number(t[10], pipe.color.g) ||
          !number(t[11], pipe.color.b) || !number(t[12], pipe.color.a))
        return "pipe " + std::to_string(p) +
               ": expected 'radius R sides S front_index F colour r g b a points K'";
      pipes.push_back(std::move(pipe));
      points_declared_.push_back(points);
      return std::nullopt;
    }
    if (p + 1 != pipes.size()) return "pipe " + std::to_string(p) + " before its 'radius' line";
    Pipe& pipe = pipes.back();
    if (t[2] == "points") {
      if ((t.size() - 3) % 3 != 0 || t.size() == 3)
        return "pipe " + std::to_string(p) + ": 'points' expects x y z triples";
      for (std::size_t i = 3; i < t.size(); i += 3) {
        glm::vec3 c;
        if (!number(t[i], c.x) || !number(t[i + 1], c.y) || !number(t[i + 2], c.z))
          return "pipe " + std::to_string(p) + ": a point is not three finite numbers";
        pipe.centreline.push_back(c);
      }
      return std::nullopt;
    }
    if (t[2] == "front" || t[2] == "back") {
      PipeEnd& end = t[2] == "front" ? pipe.front : pipe.back;
      if (t.size() < 8 || t[3] != "frame" || t[7] != "ring" || !number(t[4], end.frame_x.x) ||
          !number(t[5], end.frame_x.y) || !number(t[6], end.frame_x.z))
        return "pipe " + std::to_string(p) + ": expected '" + std::string(t[2]) +
               " frame fx fy fz ring i...'";
      for (std::size_t i = 8; i < t.size(); ++i) {
        std::uint32_t v = 0;
        if (!integer(t[i], v) || v >= vertex_count_)
          return "pipe " + std::to_string(p) + ": ring vertex '" + std::string(t[i]) +
                 "' is not a vertex index (< " + std::to_string(vertex_count_) + ")";
        end.ring.push_back(VertexId(v));
      }
      return std::nullopt;
    }
    return "pipe " + std::to_string(p) + ": unknown field '" + std::string(t[2]) + "'";
  }

  std::size_t vertex_count_;
  ImcObjectMeta meta_;
  bool have_object_ = false;
  bool have_kind_ = false;
  bool have_pipes_ = false;
  std::size_t pipes_declared_ = 0;
  std::vector<std::size_t> points_declared_;
};

}  // namespace

base::Result<ImcPly> read_imc_ply(std::string_view bytes, std::string_view name) {
  base::Result<MeshData> data = parse_ply(bytes, name);
  if (!data) return data.error();
  ImcPly out;
  out.data = std::move(data.value());
  MetaParser parser(out.data.positions.size());
  auto fail = [&](std::uint32_t line_no, std::string why) {
    return base::Error{ErrorKind::syntax, std::string(name), base::at_line(line_no),
                       "IMC comment: " + std::move(why)};
  };
  std::size_t pos = 0;
  std::uint32_t line_no = 0;
  while (pos < bytes.size()) {  // parse_ply has checked that end_header comes
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) end = bytes.size();
    const std::string_view line = bytes.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    const std::vector<std::string_view> t = tokens_of(line);
    if (!t.empty() && t[0] == "end_header") break;
    if (t.size() < 3 || t[0] != "comment" || t[1] != "IMC") continue;
    if (t.size() == 3 && t[2] == "mesh" && !parser.any()) continue;  // the plain writer's mark
    const std::vector<std::string_view> rest(t.begin() + 2, t.end());
    if (auto why = parser.line(rest)) return fail(line_no, std::move(*why));
  }
  if (!parser.any()) return out;
  if (auto why = parser.finish()) return fail(line_no, std::move(*why));
  out.meta = parser.take();
  return out;
}

}  // namespace imc::mesh
