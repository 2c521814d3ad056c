// PLY parser and writer (see io_ply.h, docs/mesh_files.md).
#include "mesh/io_ply.h"

#include "mesh/polygon.h"

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace imc::mesh {
namespace {

constexpr long long kMaxPolygonCorners = 1024;

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };

bool type_from_name(std::string_view s, Type& t) {
  struct Entry {
    const char* a;
    const char* b;
    Type t;
  };
  static constexpr Entry kTypes[] = {
      {"char", "int8", Type::i8},      {"uchar", "uint8", Type::u8},
      {"short", "int16", Type::i16},   {"ushort", "uint16", Type::u16},
      {"int", "int32", Type::i32},     {"uint", "uint32", Type::u32},
      {"float", "float32", Type::f32}, {"double", "float64", Type::f64}};
  for (const Entry& e : kTypes) {
    if (s == e.a || s == e.b) {
      t = e.t;
      return true;
    }
  }
  return false;
}

std::size_t type_size(Type t) {
  switch (t) {
    case Type::i8:
    case Type::u8:
      return 1;
    case Type::i16:
    case Type::u16:
      return 2;
    case Type::i32:
    case Type::u32:
    case Type::f32:
      return 4;
    case Type::f64:
      return 8;
  }
  return 0;
}

bool is_float_type(Type t) {
  return t == Type::f32 || t == Type::f64;
}

struct Property {
  std::string name;
  bool is_list = false;
  Type count_type = Type::u8;
  Type type = Type::f32;
};

struct Element {
  std::string name;
  std::uint32_t count = 0;
  std::vector<Property> props;
};

enum class Format { ascii, little, big };

struct Header {
  Format format = Format::ascii;
  std::vector<Element> elements;
  std::size_t body_offset = 0;
  std::uint32_t body_line = 0;  // 1-based line of the first body line
};

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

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

Result<Header> parse_header(std::string_view bytes, std::string_view name) {
  using R = Result<Header>;
  Header h;
  std::size_t pos = 0;
  std::uint32_t line_no = 0;
  auto where = [&] { return std::string(name) + ":" + std::to_string(line_no) + ": "; };
  bool have_format = false;
  while (true) {
    if (pos >= bytes.size()) {
      return R::failure(std::string(name) + ": header has no end_header line");
    }
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) end = bytes.size();
    ++line_no;
    const std::string_view line = bytes.substr(pos, end - pos);
    pos = end + 1;
    const std::vector<std::string_view> t = split_tokens(line);
    if (line_no == 1) {
      if (t.size() != 1 || t[0] != "ply")
        return R::failure(where() + "not a PLY file (expected 'ply')");
      continue;
    }
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "format") {
      if (t.size() != 3) return R::failure(where() + "expected 'format <type> 1.0'");
      if (t[1] == "ascii")
        h.format = Format::ascii;
      else if (t[1] == "binary_little_endian")
        h.format = Format::little;
      else if (t[1] == "binary_big_endian")
        h.format = Format::big;
      else
        return R::failure(where() + "unknown format '" + std::string(t[1]) + "'");
      if (t[2] != "1.0")
        return R::failure(where() + "unsupported version '" + std::string(t[2]) + "'");
      have_format = true;
    } else if (t[0] == "element") {
      unsigned long long count = 0;
      if (t.size() != 3) return R::failure(where() + "expected 'element <name> <count>'");
      const auto [p, ec] = std::from_chars(t[2].data(), t[2].data() + t[2].size(), count);
      if (ec != std::errc() || p != t[2].data() + t[2].size() || count > 0xFFFFFFFEull) {
        return R::failure(where() + "element count '" + std::string(t[2]) + "' is not a count");
      }
      h.elements.push_back({std::string(t[1]), static_cast<std::uint32_t>(count), {}});
    } else if (t[0] == "property") {
      if (h.elements.empty()) return R::failure(where() + "property before any element");
      Property prop;
      bool ok = false;
      if (t.size() == 5 && t[1] == "list") {
        prop.is_list = true;
        ok = type_from_name(t[2], prop.count_type) && !is_float_type(prop.count_type) &&
             type_from_name(t[3], prop.type);
        prop.name = std::string(t[4]);
      } else if (t.size() == 3) {
        ok = type_from_name(t[1], prop.type);
        prop.name = std::string(t[2]);
      }
      if (!ok) return R::failure(where() + "malformed property line '" + std::string(line) + "'");
      h.elements.back().props.push_back(std::move(prop));
    } else if (t[0] == "end_header") {
      if (!have_format) return R::failure(where() + "end_header before a format line");
      h.body_offset = pos > bytes.size() ? bytes.size() : pos;
      h.body_line = line_no + 1;
      return h;
    } else {
      return R::failure(where() + "unknown header keyword '" + std::string(t[0]) + "'");
    }
  }
}

const char* type_name(Type t) {
  static constexpr const char* kNames[] = {"char", "uchar", "short", "ushort",
                                           "int",  "uint",  "float", "double"};
  return kNames[static_cast<int>(t)];
}

bool in_range(Type t, long long v) {
  switch (t) {
    case Type::i8:
      return v >= -128 && v <= 127;
    case Type::u8:
      return v >= 0 && v <= 255;
    case Type::i16:
      return v >= -32768 && v <= 32767;
    case Type::u16:
      return v >= 0 && v <= 65535;
    case Type::i32:
      return v >= -2147483648LL && v <= 2147483647LL;
    case Type::u32:
      return v >= 0 && v <= 4294967295LL;
    default:
      return true;
  }
}

// Ascii body: one element instance per line.
class AsciiReader {
 public:
  AsciiReader(std::string_view body, std::string_view name, std::uint32_t first_line)
      : body_(body), name_(name), line_no_(first_line - 1) {}

  std::string where() const { return std::string(name_) + ":" + std::to_string(line_no_) + ": "; }
  std::size_t remaining() const { return body_.size() - pos_; }
  std::uint32_t source() const { return line_no_; }  // 1-based line

  bool begin(const Element& e, std::uint32_t i, std::string& err) {
    element_ = &e;
    index_ = i;
    while (pos_ < body_.size()) {
      std::size_t end = body_.find('\n', pos_);
      if (end == std::string_view::npos) end = body_.size();
      ++line_no_;
      tokens_ = split_tokens(body_.substr(pos_, end - pos_));
      pos_ = end + 1 > body_.size() ? body_.size() : end + 1;
      if (!tokens_.empty()) {
        next_ = 0;
        return true;
      }
    }
    err = std::string(name_) + ":" + std::to_string(line_no_) + ": file ends before " + e.name +
          " " + std::to_string(i) + " of " + std::to_string(e.count);
    return false;
  }
  bool scalar(Type t, double& out, std::string& err) {
    if (next_ >= tokens_.size()) {
      err = where() + element_->name + " " + std::to_string(index_) +
            ": expected more values, got " + std::to_string(tokens_.size());
      return false;
    }
    return convert(t, tokens_[next_++], out, err);
  }
  // For a list: the values it needs must be on this line.
  bool list_values(Type t, long long count, const std::string& what, std::vector<double>& out,
                   std::string& err) {
    const std::size_t have = tokens_.size() - next_;
    if (have < static_cast<std::size_t>(count)) {
      err = where() + "expected " + std::to_string(count) + " " + what + ", got " +
            std::to_string(have);
      return false;
    }
    out.resize(static_cast<std::size_t>(count));
    for (auto& v : out) {
      if (!convert(t, tokens_[next_++], v, err)) return false;
    }
    return true;
  }
  bool end(std::string& err) {
    if (next_ != tokens_.size()) {
      err = where() + element_->name + " " + std::to_string(index_) + ": " +
            std::to_string(tokens_.size() - next_) + " unexpected extra values";
      return false;
    }
    return true;
  }
  std::size_t trailing() {
    std::size_t n = 0;
    for (; pos_ < body_.size(); ++pos_) n += is_space(body_[pos_]) || body_[pos_] == '\n' ? 0 : 1;
    return n;
  }

 private:
  bool convert(Type t, std::string_view tok, double& out, std::string& err) {
    const char* first = tok.data();
    const char* last = tok.data() + tok.size();
    if (first != last && *first == '+') ++first;
    if (t == Type::f32) {
      float f = 0;
      const auto [p, ec] = std::from_chars(first, last, f);
      if (ec == std::errc() && p == last) {
        out = f;
        return true;
      }
    } else if (t == Type::f64) {
      const auto [p, ec] = std::from_chars(first, last, out);
      if (ec == std::errc() && p == last) return true;
    } else {
      long long v = 0;
      const auto [p, ec] = std::from_chars(first, last, v);
      if (ec == std::errc() && p == last) {
        if (!in_range(t, v)) {
          err = where() + "value " + std::string(tok) + " out of range for " + type_name(t);
          return false;
        }
        out = static_cast<double>(v);
        return true;
      }
    }
    err = where() + "'" + std::string(tok) + "' is not a valid " + type_name(t);
    return false;
  }

  std::string_view body_;
  std::string_view name_;
  std::size_t pos_ = 0;
  std::uint32_t line_no_;
  std::vector<std::string_view> tokens_;
  std::size_t next_ = 0;
  const Element* element_ = nullptr;
  std::uint32_t index_ = 0;
};

// Binary body, little or big endian.
class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, std::size_t offset, std::string_view name, bool big)
      : bytes_(bytes), name_(name), pos_(offset), big_(big) {}

  std::string where() const { return where_at(value_pos_); }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  std::uint32_t source() const { return index_; }  // element index
  bool begin(const Element& e, std::uint32_t i, std::string&) {
    element_ = &e;
    index_ = i;
    return true;
  }
  bool scalar(Type t, double& out, std::string& err) {
    const std::size_t n = type_size(t);
    value_pos_ = pos_;
    if (bytes_.size() - pos_ < n) {
      err = where_at(pos_) + "file ends inside " + element_->name + " " + std::to_string(index_) +
            " of " + std::to_string(element_->count);
      return false;
    }
    std::uint64_t u = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const auto b = static_cast<std::uint64_t>(static_cast<unsigned char>(bytes_[pos_ + k]));
      u |= b << (8 * (big_ ? n - 1 - k : k));
    }
    pos_ += n;
    switch (t) {
      case Type::i8:
        out = static_cast<std::int8_t>(u);
        break;
      case Type::u8:
        out = static_cast<double>(u);
        break;
      case Type::i16:
        out = static_cast<std::int16_t>(u);
        break;
      case Type::u16:
        out = static_cast<double>(u);
        break;
      case Type::i32:
        out = static_cast<std::int32_t>(u);
        break;
      case Type::u32:
        out = static_cast<double>(u);
        break;
      case Type::f32:
        out = std::bit_cast<float>(static_cast<std::uint32_t>(u));
        break;
      case Type::f64:
        out = std::bit_cast<double>(u);
        break;
    }
    return true;
  }
  bool list_values(Type t, long long count, const std::string&, std::vector<double>& out,
                   std::string& err) {
    const std::size_t list_pos = value_pos_;
    if (static_cast<unsigned long long>(count) * type_size(t) > bytes_.size() - pos_) {
      err = where_at(bytes_.size()) + "file ends inside " + element_->name + " " +
            std::to_string(index_) + " of " + std::to_string(element_->count);
      return false;
    }
    out.resize(static_cast<std::size_t>(count));
    for (auto& v : out) scalar(t, v, err);
    value_pos_ = list_pos;
    return true;
  }
  bool end(std::string&) { return true; }
  std::size_t trailing() const { return bytes_.size() - pos_; }

 private:
  std::string where_at(std::size_t p) const {
    return std::string(name_) + ": byte " + std::to_string(p) + ": ";
  }

  std::string_view bytes_;
  std::string_view name_;
  std::size_t pos_;
  std::size_t value_pos_ = 0;
  bool big_;
  const Element* element_ = nullptr;
  std::uint32_t index_ = 0;
};

enum Slot { kX, kY, kZ, kNX, kNY, kNZ, kU, kV, kR, kG, kB, kA, kSlots, kNone = kSlots };

int vertex_slot(const std::string& n) {
  struct Entry {
    const char* name;
    int slot;
  };
  static constexpr Entry kMap[] = {
      {"x", kX},         {"y", kY},         {"z", kZ},         {"nx", kNX},       {"ny", kNY},
      {"nz", kNZ},       {"s", kU},         {"t", kV},         {"u", kU},         {"v", kV},
      {"texture_u", kU}, {"texture_v", kV}, {"texture_s", kU}, {"texture_t", kV}, {"red", kR},
      {"green", kG},     {"blue", kB},      {"alpha", kA},     {"r", kR},         {"g", kG},
      {"b", kB},         {"a", kA}};
  for (const Entry& e : kMap) {
    if (n == e.name) return e.slot;
  }
  return kNone;
}

template <class Reader>
Result<MeshData> read_body(Reader& r, const Header& h, std::string_view name, bool lines) {
  using R = Result<MeshData>;
  MeshData d;
  d.sources_are_lines = lines;
  std::string err;
  const Element* vertex_el = nullptr;
  for (const Element& e : h.elements) {
    if (e.name == "vertex") vertex_el = &e;
  }
  if (vertex_el == nullptr) return R::failure(std::string(name) + ": no 'vertex' element");
  std::vector<int> slots;
  bool has[kSlots] = {};
  for (const Property& p : vertex_el->props) {
    const int s = p.is_list ? kNone : vertex_slot(p.name);
    slots.push_back(s);
    if (s != kNone) has[s] = true;
  }
  for (int s : {kX, kY, kZ}) {
    if (!has[s]) {
      return R::failure(std::string(name) + ": element vertex has no property '" + "xyz"[s] + "'");
    }
  }
  const std::uint32_t nv = vertex_el->count;
  const bool has_normals = has[kNX] || has[kNY] || has[kNZ];
  const bool has_uvs = has[kU] || has[kV];
  const bool has_colors = has[kR] || has[kG] || has[kB] || has[kA];
  std::vector<double> list;
  std::vector<std::uint32_t> poly;
  struct Deferred {
    std::size_t at, source_at;  // insertion points in d.triangles / d.triangle_sources
    std::uint32_t source, face;
    std::string where;
    std::vector<std::uint32_t> corners;
  };
  std::vector<Deferred> deferred;
  for (const Element& e : h.elements) {
    const bool is_vertex = &e == vertex_el;
    const bool is_face = e.name == "face";
    const std::size_t bound = r.remaining() / 2 + 1;  // >= 2 bytes per instance either way
    const std::size_t expect = e.count < bound ? e.count : bound;
    if (is_vertex) {
      d.positions.reserve(expect);
      d.vertex_sources.reserve(expect);
    }
    for (std::uint32_t i = 0; i < e.count; ++i) {
      if (!r.begin(e, i, err)) return R::failure(err);
      double v[kSlots] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1};
      bool got_indices = false;
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        if (!p.is_list) {
          double x = 0;
          if (!r.scalar(p.type, x, err)) return R::failure(err);
          if (is_vertex && slots[k] != kNone) {
            v[slots[k]] = slots[k] >= kR && !is_float_type(p.type) ? x / 255.0 : x;
          }
          continue;
        }
        double count = 0;
        if (!r.scalar(p.count_type, count, err)) return R::failure(err);
        const bool indices =
            is_face && !got_indices && (p.name == "vertex_indices" || p.name == "vertex_index");
        const std::string what = indices ? "vertex indices" : "values in list '" + p.name + "'";
        if (count < 0)
          return R::failure(r.where() + e.name + " " + std::to_string(i) +
                            ": negative list length");
        if (indices && count > kMaxPolygonCorners) {
          return R::failure(r.where() + "face " + std::to_string(i) + " has " +
                            std::to_string(static_cast<long long>(count)) +
                            " vertices, more than " + std::to_string(kMaxPolygonCorners));
        }
        if (!r.list_values(p.type, static_cast<long long>(count), what, list, err))
          return R::failure(err);
        if (!indices) continue;
        got_indices = true;
        if (count < 3) {
          return R::failure(r.where() + "expected at least 3 vertex indices, got " +
                            std::to_string(static_cast<int>(count)));
        }
        poly.clear();
        for (const double idx : list) {
          if (idx >= 0 && idx < nv && idx != static_cast<double>(static_cast<std::uint32_t>(idx))) {
            char text[32];
            std::snprintf(text, sizeof text, "%.9g", idx);
            return R::failure(r.where() + "face index " + text + " is not an integer");
          }
          if (!(idx >= 0 && idx < nv)) {
            return R::failure(r.where() + "face index " +
                              std::to_string(static_cast<long long>(idx)) + " out of range (" +
                              std::to_string(nv) + " vertices)");
          }
          poly.push_back(static_cast<std::uint32_t>(idx));
        }
      }
      if (!r.end(err)) return R::failure(err);
      if (is_vertex) {
        const glm::vec3 p(static_cast<float>(v[kX]), static_cast<float>(v[kY]),
                          static_cast<float>(v[kZ]));
        if (!(p.x - p.x == 0.0f && p.y - p.y == 0.0f && p.z - p.z == 0.0f)) {
          return R::failure(r.where() + "vertex " + std::to_string(i) +
                            ": coordinate is not finite");
        }
        d.positions.push_back(p);
        d.vertex_sources.push_back(r.source());
        if (has_normals) d.normals.emplace_back(v[kNX], v[kNY], v[kNZ]);
        if (has_uvs) d.uvs.emplace_back(v[kU], v[kV]);
        if (has_colors) d.colors.emplace_back(v[kR], v[kG], v[kB], v[kA]);
      } else if (is_face) {
        if (!got_indices)
          return R::failure(std::string(name) + ": element face has no list 'vertex_indices'");
        const std::uint32_t src = r.source();
        if (poly.size() == 3) {  // as is, like OBJ (degenerate ones are import's to repair)
          d.triangles.insert(d.triangles.end(), poly.begin(), poly.end());
          d.triangle_sources.push_back(src);
        } else if (d.positions.size() == nv) {
          const std::size_t before = d.triangles.size();
          if (const std::string why = triangulate_polygon(d.positions, poly, d.triangles);
              !why.empty()) {
            return R::failure(r.where() + "face " + std::to_string(i) + " with " +
                              std::to_string(poly.size()) +
                              " corners cannot be triangulated: " + why);
          }
          d.triangle_sources.insert(d.triangle_sources.end(), (d.triangles.size() - before) / 3,
                                    src);
        } else {
          // A polygon before the vertex element (rare): triangulated once the positions are read.
          deferred.push_back(
              {d.triangles.size(), d.triangle_sources.size(), src, i, r.where(), poly});
        }
      }
    }
  }
  // Back to front, so each insertion point is still where its face stood.
  for (auto it = deferred.rbegin(); it != deferred.rend(); ++it) {
    std::vector<std::uint32_t> tris;
    if (const std::string why = triangulate_polygon(d.positions, it->corners, tris); !why.empty()) {
      return R::failure(it->where + "face " + std::to_string(it->face) + " with " +
                        std::to_string(it->corners.size()) +
                        " corners cannot be triangulated: " + why);
    }
    d.triangles.insert(d.triangles.begin() + static_cast<std::ptrdiff_t>(it->at), tris.begin(),
                       tris.end());
    d.triangle_sources.insert(
        d.triangle_sources.begin() + static_cast<std::ptrdiff_t>(it->source_at), tris.size() / 3,
        it->source);
  }
  if (const std::size_t extra = r.trailing(); extra > 0) {
    d.warnings.push_back(std::string(name) + ": " + std::to_string(extra) +
                         " bytes after the last element ignored");
  }
  return d;
}

}  // namespace

Result<MeshData> parse_ply(std::string_view bytes, std::string_view name) {
  Result<Header> h = parse_header(bytes, name);
  if (!h) return Result<MeshData>::failure(h.error());
  if (h->format == Format::ascii) {
    AsciiReader r(bytes.substr(h->body_offset), name, h->body_line);
    return read_body(r, *h, name, true);
  }
  BinaryReader r(bytes, h->body_offset, name, h->format == Format::big);
  return read_body(r, *h, name, false);
}

namespace {
void put_u32(std::string& out, std::uint32_t u) {
  for (int k = 0; k < 4; ++k) out += static_cast<char>((u >> (8 * k)) & 0xFFu);
}
void put_float(std::string& out, float f) {
  put_u32(out, std::bit_cast<std::uint32_t>(f));
}
std::uint8_t to_uchar(float c) {
  const float s = c * 255.0f + 0.5f;
  return s <= 0.0f ? 0 : s >= 255.0f ? 255 : static_cast<std::uint8_t>(s);
}
void put_text(std::string& out, float f) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(f));
  out.append(buf, static_cast<std::size_t>(n));
}
}  // namespace

std::string write_ply(const MeshData& data, const PlyWriteOptions& options) {
  const bool binary = options.encoding == PlyEncoding::binary_little_endian;
  const bool uvs = !data.uvs.empty() && data.uvs.size() == data.positions.size();
  const bool colors = !data.colors.empty() && data.colors.size() == data.positions.size();
  const char* ctype = options.color_as_uchar ? "uchar" : "float";
  std::string out = "ply\nformat ";
  out += binary ? "binary_little_endian 1.0\n" : "ascii 1.0\n";
  out += "comment IMC mesh\nelement vertex " + std::to_string(data.positions.size()) + "\n";
  out += "property float x\nproperty float y\nproperty float z\n";
  if (uvs) out += "property float s\nproperty float t\n";
  if (colors) {
    for (const char* c : {"red", "green", "blue", "alpha"})
      out += std::string("property ") + ctype + " " + c + "\n";
  }
  out += "element face " + std::to_string(data.triangle_count()) + "\n";
  out += "property list uchar int vertex_indices\nend_header\n";
  for (std::size_t i = 0; i < data.positions.size(); ++i) {
    std::vector<float> f = {data.positions[i].x, data.positions[i].y, data.positions[i].z};
    if (uvs) f.insert(f.end(), {data.uvs[i].x, data.uvs[i].y});
    const std::size_t nf = f.size();
    if (colors)
      f.insert(f.end(), {data.colors[i].r, data.colors[i].g, data.colors[i].b, data.colors[i].a});
    for (std::size_t k = 0; k < f.size(); ++k) {
      const bool as_uchar = k >= nf && options.color_as_uchar;
      if (binary) {
        if (as_uchar)
          out += static_cast<char>(to_uchar(f[k]));
        else
          put_float(out, f[k]);
      } else {
        if (k > 0) out += ' ';
        if (as_uchar)
          out += std::to_string(to_uchar(f[k]));
        else
          put_text(out, f[k]);
      }
    }
    if (!binary) out += '\n';
  }
  for (std::size_t t = 0; t + 2 < data.triangles.size(); t += 3) {
    if (binary) {
      out += static_cast<char>(3);
      for (std::size_t k = 0; k < 3; ++k) put_u32(out, data.triangles[t + k]);
    } else {
      out += "3 " + std::to_string(data.triangles[t]) + " " +
             std::to_string(data.triangles[t + 1]) + " " + std::to_string(data.triangles[t + 2]) +
             "\n";
    }
  }
  return out;
}

}  // namespace imc::mesh
