// imc-mesh subcommands (see commands.h).
#include "mesh/cli/commands.h"

#include <cstdio>
#include <string>
#include <vector>

#include "base/json.h"
#include "mesh/import.h"
#include "mesh/primitives.h"
#include "mesh/remesh.h"
#include "mesh/state_hash.h"
#include "mesh/surface_projector.h"
#include "mesh/validate.h"

namespace imc::mesh::cli {
namespace {

using imc::base::json_string;

constexpr std::uint32_t kMaxIterations = 100;  // a typo must not run for hours

std::string hex64(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string json_list(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += ',';
    out += json_string(items[i]);
  }
  return out + "]";
}

// "key": value pairs printed either as "key: value" lines or one JSON object.
class Report {
 public:
  void add(const std::string& key, const std::string& text, bool is_string) {
    items_.push_back({key, text, is_string});
  }
  void add(const std::string& key, std::uint64_t v) { add(key, std::to_string(v), false); }
  void add_text(const std::string& key, const std::string& v) { add(key, v, true); }
  void add_list(const std::string& key, const std::vector<std::string>& v) {
    lists_.push_back({key, v});
  }
  void print(bool json) const {
    if (json) {
      std::string out = "{";
      bool first = true;
      for (const Item& i : items_) {
        if (!first) out += ',';
        out += json_string(i.key);
        out += ':';
        out += i.is_string ? json_string(i.text) : i.text;
        first = false;
      }
      for (const auto& [key, list] : lists_) {
        if (!first) out += ',';
        out += json_string(key);
        out += ':';
        out += json_list(list);
        first = false;
      }
      std::printf("%s}\n", out.c_str());
      return;
    }
    for (const Item& i : items_) std::printf("%s: %s\n", i.key.c_str(), i.text.c_str());
    for (const auto& [key, list] : lists_) {
      for (const std::string& s : list) std::printf("%s: %s\n", key.c_str(), s.c_str());
    }
  }

 private:
  struct Item {
    std::string key;
    std::string text;
    bool is_string;
  };
  std::vector<Item> items_;
  std::vector<std::pair<std::string, std::vector<std::string>>> lists_;
};

int fail(const std::string& message) {
  std::fprintf(stderr, "imc-mesh: %s\n", message.c_str());
  return 1;
}
int fail(const base::Error& error) {
  return fail(error.message());
}

ImportOptions import_options(const FileOptions& in) {
  ImportOptions o;
  o.target_radius = in.radius;
  o.merge_distance = in.merge_distance;
  o.sharp_angle_deg = in.sharp_angle_deg;
  o.repair = !in.strict;
  return o;
}

std::uint32_t edge_count(const Mesh& m) {
  std::uint32_t border = 0;
  for (std::uint32_t i = 0; i < m.halfedge_slots(); ++i) {
    if (!m.is_deleted(HalfEdgeId(i)) && m.is_border(HalfEdgeId(i))) ++border;
  }
  return (m.halfedge_count() + border) / 2;
}

std::uint32_t sharp_count(const Mesh& m) {
  std::uint32_t n = 0;
  for (std::uint32_t i = 0; i < m.halfedge_slots(); ++i) {
    const HalfEdgeId h(i);
    if (m.is_deleted(h) || !m.is_sharp(h)) continue;
    const HalfEdgeId mate = m.mate(h);
    if (!mate.is_valid() || h.idx < mate.idx) ++n;
  }
  return n;
}

// Counts, topology, validation and hash of a mesh; returns whether it is valid.
bool describe(const Mesh& m, Report& r) {
  r.add("vertices", m.vertex_count());
  r.add("faces", m.face_count());
  r.add("edges", edge_count(m));
  r.add("border_loops", m.border_loops().size());
  r.add("sharp_edges", sharp_count(m));
  const ValidationReport v = validate(m);
  r.add_text("validate", v.ok() ? "ok" : std::to_string(v.total) + " violations");
  r.add_text("hash", hex64(full_state_hash(m)));
  if (!v.ok()) r.add_list("violation", v.violations);
  return v.ok();
}

void add_import_report(const ImportReport& rep, Report& r) {
  r.add("merged_vertices", rep.merged_vertices);
  r.add("dropped_faces", rep.dropped_faces);
  r.add("flipped_faces", rep.flipped_faces);
  r.add("split_vertices", rep.split_vertices);
  r.add("removed_vertices", rep.removed_vertices);
  char scale[32];
  std::snprintf(scale, sizeof scale, "%.9g", rep.scale);
  r.add("scale", scale, false);
  r.add_list("warning", rep.warnings);
}

base::Result<FileFormat> output_format(const std::string& path, bool ascii) {
  base::Result<FileFormat> f = format_for_path(path);
  if (f && *f == FileFormat::ply_binary && ascii) return FileFormat::ply_ascii;
  return f;
}

}  // namespace

int run_info(const FileOptions& in) {
  base::Result<Imported> m = import_mesh_file(in.path, import_options(in));
  if (!m) return fail(m.error());
  Report r;
  r.add_text("file", in.path);
  const bool ok = describe(m->mesh, r);
  add_import_report(m->report, r);
  r.print(in.json);
  return ok ? 0 : 1;
}

int run_validate(const FileOptions& in) {
  base::Result<Imported> m = import_mesh_file(in.path, import_options(in));
  if (!m) return fail(m.error());
  const ValidationReport v = validate(m->mesh);
  Report r;
  r.add_text("file", in.path);
  r.add_text("validate", v.ok() ? "ok" : std::to_string(v.total) + " violations");
  r.add_list("violation", v.violations);
  r.print(in.json);
  return v.ok() ? 0 : 1;
}

int run_hash(const FileOptions& in) {
  base::Result<Imported> m = import_mesh_file(in.path, import_options(in));
  if (!m) return fail(m.error());
  if (in.json) {
    Report r;
    r.add_text("file", in.path);
    r.add_text("hash", hex64(full_state_hash(m->mesh)));
    r.print(true);
  } else {
    std::printf("%s\n", hex64(full_state_hash(m->mesh)).c_str());
  }
  return 0;
}

int run_convert(const ConvertOptions& o) {
  base::Result<FileFormat> format = output_format(o.out_path, o.ascii);
  if (!format) return fail(format.error());
  base::Result<Imported> m = import_mesh_file(o.in.path, import_options(o.in));
  if (!m) return fail(m.error());
  base::Result<std::size_t> written = write_mesh_file(m->mesh, o.out_path, *format);
  if (!written) return fail(written.error());
  Report r;
  r.add_text("file", o.out_path);
  r.add("bytes", *written);
  const bool ok = describe(m->mesh, r);
  add_import_report(m->report, r);
  r.print(o.in.json);
  return ok ? 0 : 1;
}

int run_remesh(const RemeshOptions& o) {
  if (!(o.edge_length > 0.0f) || o.edge_length > 1e6f) {
    char got[32];
    std::snprintf(got, sizeof got, "%g", static_cast<double>(o.edge_length));
    return fail(std::string("--edge-length must be in (0, 1e6], got ") + got);
  }
  if (o.iterations > kMaxIterations) {
    return fail("--iterations must be at most " + std::to_string(kMaxIterations) + ", got " +
                std::to_string(o.iterations));
  }
  base::Result<FileFormat> format = output_format(o.io.out_path, o.io.ascii);
  if (!format) return fail(format.error());
  base::Result<Imported> m = import_mesh_file(o.io.in.path, import_options(o.io.in));
  if (!m) return fail(m.error());
  const SurfaceProjector input(m->mesh);
  mesh::RemeshOptions ro;
  ro.project = !o.no_project;
  ro.surface = &input;
  const TessellationStats st = remesh(m->mesh, o.edge_length, o.iterations, ro);
  const SurfaceDistance dist = distance_to_surface(m->mesh, input);
  base::Result<std::size_t> written = write_mesh_file(m->mesh, o.io.out_path, *format);
  if (!written) return fail(written.error());
  Report r;
  r.add_text("file", o.io.out_path);
  r.add("splits", st.splits);
  r.add("collapses", st.collapses);
  r.add("flips", st.flips);
  r.add("passes", st.passes);
  char share[32];
  std::snprintf(share, sizeof share, "%.4f", edge_length_share(m->mesh, 0.8f, 4.0f / 3.0f));
  r.add("edges_in_band", share, false);
  r.add("projected", st.projected);
  char d[32];
  std::snprintf(d, sizeof d, "%.3g", dist.max);
  r.add("distance_max", d, false);
  std::snprintf(d, sizeof d, "%.3g", dist.mean);
  r.add("distance_mean", d, false);
  const bool ok = describe(m->mesh, r);
  r.print(o.io.in.json);
  return ok ? 0 : 1;
}

int run_primitive(const PrimitiveOptions& o) {
  const std::optional<Shape> shape = shape_from_name(o.name);
  if (!shape) {
    std::string names;
    for (const Shape s : kAllShapes) {
      if (!names.empty()) names += ", ";
      names += shape_name(s);
    }
    return fail("unknown primitive '" + o.name + "' (one of " + names + ")");
  }
  TessellationParams params;
  params.edge_length = o.edge_length;
  base::Result<Mesh> m = make_primitive(*shape, o.radius, glm::vec3(0.0f), params);
  if (!m) return fail(m.error());
  Report r;
  r.add_text("primitive", o.name);
  if (!o.out_path.empty()) {
    base::Result<FileFormat> format = output_format(o.out_path, o.ascii);
    if (!format) return fail(format.error());
    base::Result<std::size_t> written = write_mesh_file(*m, o.out_path, *format);
    if (!written) return fail(written.error());
    r.add_text("file", o.out_path);
  }
  const bool ok = describe(*m, r);
  r.print(o.json);
  return ok ? 0 : 1;
}

}  // namespace imc::mesh::cli
