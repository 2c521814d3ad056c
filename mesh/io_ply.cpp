// PLY parser and writer (see io_ply.h, docs/mesh_files.md).
#include "mesh/io_ply.h"

#include "mesh/polygon.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <optional>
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

base::Result<Header> parse_header(std::string_view bytes, std::string_view name) {
  Header h;
  std::size_t pos = 0;
  std::uint32_t line_no = 0;
  auto fail = [&](std::string why) {
    return base::Error{base::ErrorKind::syntax, std::string(name), base::at_line(line_no),
                       std::move(why)};
  };
  bool have_format = false;
  while (true) {
    if (pos >= bytes.size()) {
      return base::Error{
          base::ErrorKind::syntax, std::string(name), {}, "header has no end_header line"};
    }
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) end = bytes.size();
    ++line_no;
    const std::string_view line = bytes.substr(pos, end - pos);
    pos = end + 1;
    const std::vector<std::string_view> t = split_tokens(line);
    if (line_no == 1) {
      if (t.size() != 1 || t[0] != "ply") return fail("not a PLY file (expected 'ply')");
      continue;
    }
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "format") {
      if (t.size() != 3) return fail("expected 'format <type> 1.0'");
      if (t[1] == "ascii")
        h.format = Format::ascii;
      else if (t[1] == "binary_little_endian")
        h.format = Format::little;
      else if (t[1] == "binary_big_endian")
        h.format = Format::big;
      else
        return fail("unknown format '" + std::string(t[1]) + "'");
      if (t[2] != "1.0") return fail("unsupported version '" + std::string(t[2]) + "'");
      have_format = true;
    } else if (t[0] == "element") {
      unsigned long long count = 0;
      if (t.size() != 3) return fail("expected 'element <name> <count>'");
      const auto [p, ec] = std::from_chars(t[2].data(), t[2].data() + t[2].size(), count);
      if (ec != std::errc() || p != t[2].data() + t[2].size() || count > 0xFFFFFFFEull) {
        return fail("element count '" + std::string(t[2]) + "' is not a count");
      }
      h.elements.push_back({std::string(t[1]), static_cast<std::uint32_t>(count), {}});
    } else if (t[0] == "property") {
      if (h.elements.empty()) return fail("property before any element");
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
      if (!ok) return fail("malformed property line '" + std::string(line) + "'");
      h.elements.back().props.push_back(std::move(prop));
    } else if (t[0] == "end_header") {
      if (!have_format) return fail("end_header before a format line");
      h.body_offset = pos > bytes.size() ? bytes.size() : pos;
      h.body_line = line_no + 1;
      return h;
    } else {
      return fail("unknown header keyword '" + std::string(t[0]) + "'");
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

using base::ErrorKind;

// The body readers below share one interface for read_body: begin / scalar /
// list_values / end per element instance, each false on failure with the error kept
// (error()), and fail() to report one at the value being read (here()).

// Ascii body: one element instance per line. Errors name the line.
class AsciiReader {
 public:
  AsciiReader(std::string_view body, std::string_view name, std::uint32_t first_line)
      : body_(body), name_(name), line_no_(first_line - 1) {}

  base::Location here() const { return base::at_line(line_no_); }
  bool fail(ErrorKind kind, std::string why) { return fail_at(here(), kind, std::move(why)); }
  bool fail_at(base::Location where, ErrorKind kind, std::string why) {
    error_.emplace(kind, std::string(name_), where, std::move(why));
    return false;
  }
  const base::Error& error() const { return *error_; }
  std::size_t remaining() const { return body_.size() - pos_; }
  std::uint32_t source() const { return line_no_; }  // 1-based line

  bool begin(const Element& e, std::uint32_t i) {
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
    return fail(ErrorKind::truncated_body, "file ends before " + e.name + " " + std::to_string(i) +
                                               " of " + std::to_string(e.count));
  }
  bool scalar(Type t, double& out) {
    if (next_ >= tokens_.size()) {
      return fail(ErrorKind::syntax, element_->name + " " + std::to_string(index_) +
                                         ": expected more values, got " +
                                         std::to_string(tokens_.size()));
    }
    return convert(t, tokens_[next_++], out);
  }
  // For a list: the values it needs must be on this line.
  bool list_values(Type t, long long count, const std::string& what, std::vector<double>& out) {
    const std::size_t have = tokens_.size() - next_;
    if (have < static_cast<std::size_t>(count)) {
      return fail(ErrorKind::syntax, "expected " + std::to_string(count) + " " + what + ", got " +
                                         std::to_string(have));
    }
    out.resize(static_cast<std::size_t>(count));
    for (auto& v : out) {
      if (!convert(t, tokens_[next_++], v)) return false;
    }
    return true;
  }
  bool end() {
    if (next_ != tokens_.size()) {
      return fail(ErrorKind::syntax, element_->name + " " + std::to_string(index_) + ": " +
                                         std::to_string(tokens_.size() - next_) +
                                         " unexpected extra values");
    }
    return true;
  }
  std::size_t trailing() {
    std::size_t n = 0;
    for (; pos_ < body_.size(); ++pos_) n += is_space(body_[pos_]) || body_[pos_] == '\n' ? 0 : 1;
    return n;
  }

 private:
  bool convert(Type t, std::string_view tok, double& out) {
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
          return fail(ErrorKind::bad_value,
                      "value " + std::string(tok) + " out of range for " + type_name(t));
        }
        out = static_cast<double>(v);
        return true;
      }
    }
    return fail(ErrorKind::syntax, "'" + std::string(tok) + "' is not a valid " + type_name(t));
  }

  std::string_view body_;
  std::string_view name_;
  std::size_t pos_ = 0;
  std::uint32_t line_no_;
  std::vector<std::string_view> tokens_;
  std::size_t next_ = 0;
  const Element* element_ = nullptr;
  std::uint32_t index_ = 0;
  std::optional<base::Error> error_;
};

// Binary body, little or big endian. Errors name the byte offset of the value at fault.
class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, std::size_t offset, std::string_view name, bool big)
      : bytes_(bytes), name_(name), pos_(offset), big_(big) {}

  base::Location here() const { return base::at_offset(value_pos_); }
  bool fail(ErrorKind kind, std::string why) { return fail_at(here(), kind, std::move(why)); }
  bool fail_at(base::Location where, ErrorKind kind, std::string why) {
    error_.emplace(kind, std::string(name_), where, std::move(why));
    return false;
  }
  const base::Error& error() const { return *error_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  std::uint32_t source() const { return index_; }  // element index
  bool begin(const Element& e, std::uint32_t i) {
    element_ = &e;
    index_ = i;
    return true;
  }
  bool scalar(Type t, double& out) {
    const std::size_t n = type_size(t);
    value_pos_ = pos_;
    if (bytes_.size() - pos_ < n) return ends_inside(pos_);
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
  bool list_values(Type t, long long count, const std::string&, std::vector<double>& out) {
    const std::size_t list_pos = value_pos_;
    if (static_cast<unsigned long long>(count) * type_size(t) > bytes_.size() - pos_)
      return ends_inside(bytes_.size());
    out.resize(static_cast<std::size_t>(count));
    for (auto& v : out) scalar(t, v);
    value_pos_ = list_pos;
    return true;
  }
  bool end() { return true; }
  std::size_t trailing() const { return bytes_.size() - pos_; }

 private:
  bool ends_inside(std::size_t at) {
    return fail_at(base::at_offset(at), ErrorKind::truncated_body,
                   "file ends inside " + element_->name + " " + std::to_string(index_) + " of " +
                       std::to_string(element_->count));
  }

  std::string_view bytes_;
  std::string_view name_;
  std::size_t pos_;
  std::size_t value_pos_ = 0;
  bool big_;
  const Element* element_ = nullptr;
  std::uint32_t index_ = 0;
  std::optional<base::Error> error_;
};

enum Slot {
  kX,
  kY,
  kZ,
  kNX,
  kNY,
  kNZ,
  kU,
  kV,
  kR,
  kG,
  kB,
  kA,
  kC0,
  kC1,
  kC2,
  kC3,
  kSlots,
  kNone = kSlots
};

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
      {"b", kB},         {"a", kA},         {"imc_c0", kC0},   {"imc_c1", kC1},   {"imc_c2", kC2},
      {"imc_c3", kC3}};
  for (const Entry& e : kMap) {
    if (n == e.name) return e.slot;
  }
  return kNone;
}

// Which vertex properties fill which MeshData attribute.
struct VertexLayout {
  const Element* element = nullptr;
  std::vector<int> slots;  // per property of the vertex element: its Slot, or kNone
  bool has_normals = false;
  bool has_uvs = false;
  bool has_colors = false;
  bool has_exact_colors = false;  // IMC's float imc_c0..imc_c3 (docs/mesh_files.md): they win
};

base::Result<VertexLayout> vertex_layout(const Header& h, std::string_view name) {
  VertexLayout layout;
  for (const Element& e : h.elements) {
    if (e.name == "vertex") layout.element = &e;
  }
  auto missing = [&](std::string why) {
    return base::Error{ErrorKind::bad_structure, std::string(name), {}, std::move(why)};
  };
  if (layout.element == nullptr) return missing("no 'vertex' element");
  bool has[kSlots] = {};
  for (const Property& p : layout.element->props) {
    const int s = p.is_list ? kNone : vertex_slot(p.name);
    layout.slots.push_back(s);
    if (s != kNone) has[s] = true;
  }
  for (int s : {kX, kY, kZ}) {
    if (!has[s]) return missing(std::string("element vertex has no property '") + "xyz"[s] + "'");
  }
  layout.has_normals = has[kNX] || has[kNY] || has[kNZ];
  layout.has_uvs = has[kU] || has[kV];
  layout.has_exact_colors = has[kC0] && has[kC1] && has[kC2] && has[kC3];
  layout.has_colors = has[kR] || has[kG] || has[kB] || has[kA] || layout.has_exact_colors;
  return layout;
}

// The body, element by element, into MeshData. Every failure is reported through the
// reader (Reader::fail), so it names the line or byte where it happened.
template <class Reader>
class BodyParser {
 public:
  BodyParser(Reader& r, const VertexLayout& layout, std::string_view name, bool lines)
      : r_(r), layout_(layout), name_(name), nv_(layout.element->count) {
    d_.sources_are_lines = lines;
  }

  bool read_element(const Element& e) {
    const bool is_vertex = &e == layout_.element;
    const bool is_face = e.name == "face";
    const std::size_t bound = r_.remaining() / 2 + 1;  // >= 2 bytes per instance either way
    const std::size_t expect = e.count < bound ? e.count : bound;
    if (is_vertex) {
      d_.positions.reserve(expect);
      d_.vertex_sources.reserve(expect);
    }
    for (std::uint32_t i = 0; i < e.count; ++i) {
      if (!r_.begin(e, i) || !read_instance(e, i, is_vertex, is_face) || !r_.end()) return false;
      if (is_vertex && !add_vertex(i)) return false;
      if (is_face && !add_face(i)) return false;
    }
    return true;
  }

  // Polygons that came before the positions, back to front, so each insertion point is
  // still where its face stood; then the warning about trailing bytes.
  bool finish() {
    for (auto it = deferred_.rbegin(); it != deferred_.rend(); ++it) {
      std::vector<std::uint32_t> tris;
      if (auto t = triangulate_polygon(d_.positions, it->corners, tris); !t) {
        return r_.fail_at(it->where, ErrorKind::bad_value,
                          cannot_triangulate(it->face, it->corners.size(), t.error()));
      }
      d_.triangles.insert(d_.triangles.begin() + static_cast<std::ptrdiff_t>(it->at), tris.begin(),
                          tris.end());
      d_.triangle_sources.insert(
          d_.triangle_sources.begin() + static_cast<std::ptrdiff_t>(it->source_at), tris.size() / 3,
          it->source);
    }
    if (const std::size_t extra = r_.trailing(); extra > 0) {
      d_.warnings.push_back(std::string(name_) + ": " + std::to_string(extra) +
                            " bytes after the last element ignored");
    }
    return true;
  }

  MeshData take() { return std::move(d_); }

 private:
  // A face polygon read before the vertex element: triangulated once positions exist.
  struct Deferred {
    std::size_t at, source_at;  // insertion points in d.triangles / d.triangle_sources
    std::uint32_t source, face;
    base::Location where;
    std::vector<std::uint32_t> corners;
  };

  static std::string cannot_triangulate(std::uint32_t face, std::size_t corners,
                                        const base::Error& why) {
    return "face " + std::to_string(face) + " with " + std::to_string(corners) +
           " corners cannot be triangulated: " + why.message();
  }

  // The properties of instance i into v_ (vertex slots) and poly_ (face indices).
  bool read_instance(const Element& e, std::uint32_t i, bool is_vertex, bool is_face) {
    std::fill(std::begin(v_), std::end(v_), 0.0);
    v_[kR] = v_[kG] = v_[kB] = v_[kA] = 1.0;
    got_indices_ = false;
    for (std::size_t k = 0; k < e.props.size(); ++k) {
      const Property& p = e.props[k];
      if (!p.is_list) {
        double x = 0;
        if (!r_.scalar(p.type, x)) return false;
        if (is_vertex && layout_.slots[k] != kNone) {
          const int slot = layout_.slots[k];
          v_[slot] = slot >= kR && !is_float_type(p.type) ? x / 255.0 : x;
        }
        continue;
      }
      const bool indices =
          is_face && !got_indices_ && (p.name == "vertex_indices" || p.name == "vertex_index");
      if (!read_list(e, i, p, indices)) return false;
    }
    return true;
  }

  bool read_list(const Element& e, std::uint32_t i, const Property& p, bool indices) {
    double count = 0;
    if (!r_.scalar(p.count_type, count)) return false;
    const std::string what = indices ? "vertex indices" : "values in list '" + p.name + "'";
    if (count < 0)
      return r_.fail(ErrorKind::syntax,
                     e.name + " " + std::to_string(i) + ": negative list length");
    if (indices && count > kMaxPolygonCorners) {
      return r_.fail(ErrorKind::over_limit, "face " + std::to_string(i) + " has " +
                                                std::to_string(static_cast<long long>(count)) +
                                                " vertices, more than " +
                                                std::to_string(kMaxPolygonCorners));
    }
    if (!r_.list_values(p.type, static_cast<long long>(count), what, list_)) return false;
    if (!indices) return true;
    got_indices_ = true;
    if (count < 3) {
      return r_.fail(ErrorKind::syntax, "expected at least 3 vertex indices, got " +
                                            std::to_string(static_cast<int>(count)));
    }
    poly_.clear();
    for (const double idx : list_) {
      if (idx >= 0 && idx < nv_ && idx != static_cast<double>(static_cast<std::uint32_t>(idx))) {
        char text[32];
        std::snprintf(text, sizeof text, "%.9g", idx);
        return r_.fail(ErrorKind::bad_value,
                       std::string("face index ") + text + " is not an integer");
      }
      if (!(idx >= 0 && idx < nv_)) {
        return r_.fail(ErrorKind::bad_value,
                       "face index " + std::to_string(static_cast<long long>(idx)) +
                           " out of range (" + std::to_string(nv_) + " vertices)");
      }
      poly_.push_back(static_cast<std::uint32_t>(idx));
    }
    return true;
  }

  bool add_vertex(std::uint32_t i) {
    const glm::vec3 p(static_cast<float>(v_[kX]), static_cast<float>(v_[kY]),
                      static_cast<float>(v_[kZ]));
    if (!(p.x - p.x == 0.0f && p.y - p.y == 0.0f && p.z - p.z == 0.0f)) {
      return r_.fail(ErrorKind::bad_value,
                     "vertex " + std::to_string(i) + ": coordinate is not finite");
    }
    d_.positions.push_back(p);
    d_.vertex_sources.push_back(r_.source());
    if (layout_.has_normals) d_.normals.emplace_back(v_[kNX], v_[kNY], v_[kNZ]);
    if (layout_.has_uvs) d_.uvs.emplace_back(v_[kU], v_[kV]);
    if (layout_.has_exact_colors)
      d_.colors.emplace_back(v_[kC0], v_[kC1], v_[kC2], v_[kC3]);
    else if (layout_.has_colors)
      d_.colors.emplace_back(v_[kR], v_[kG], v_[kB], v_[kA]);
    return true;
  }

  bool add_face(std::uint32_t i) {
    if (!got_indices_) {
      return r_.fail_at({}, ErrorKind::bad_structure, "element face has no list 'vertex_indices'");
    }
    const std::uint32_t src = r_.source();
    if (poly_.size() == 3) {  // as is, like OBJ (degenerate ones are import's to repair)
      d_.triangles.insert(d_.triangles.end(), poly_.begin(), poly_.end());
      d_.triangle_sources.push_back(src);
    } else if (d_.positions.size() == nv_) {
      const std::size_t before = d_.triangles.size();
      if (auto t = triangulate_polygon(d_.positions, poly_, d_.triangles); !t)
        return r_.fail(ErrorKind::bad_value, cannot_triangulate(i, poly_.size(), t.error()));
      d_.triangle_sources.insert(d_.triangle_sources.end(), (d_.triangles.size() - before) / 3,
                                 src);
    } else {
      // A polygon before the vertex element (rare): triangulated once the positions are read.
      deferred_.push_back(
          {d_.triangles.size(), d_.triangle_sources.size(), src, i, r_.here(), poly_});
    }
    return true;
  }

  Reader& r_;
  const VertexLayout& layout_;
  std::string_view name_;
  std::uint32_t nv_;
  MeshData d_;
  double v_[kSlots] = {};
  bool got_indices_ = false;
  std::vector<double> list_;
  std::vector<std::uint32_t> poly_;
  std::vector<Deferred> deferred_;
};

template <class Reader>
base::Result<MeshData> read_body(Reader& r, const Header& h, std::string_view name, bool lines) {
  auto layout = vertex_layout(h, name);
  if (!layout) return std::move(layout).error();
  BodyParser<Reader> body(r, *layout, name, lines);
  for (const Element& e : h.elements) {
    if (!body.read_element(e)) return r.error();
  }
  if (!body.finish()) return r.error();
  return body.take();
}

}  // namespace

base::Result<MeshData> parse_ply(std::string_view bytes, std::string_view name) {
  base::Result<Header> h = parse_header(bytes, name);
  if (!h) return std::move(h).error();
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
