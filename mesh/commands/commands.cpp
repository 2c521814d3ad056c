#include "mesh/commands/commands.h"

#include <cstdio>
#include <optional>
#include <vector>

#include "base/error.h"
#include "mesh/commands/report.h"
#include "mesh/commands/summary.h"
#include "mesh/import.h"
#include "mesh/primitives.h"
#include "mesh/remesh.h"
#include "mesh/simplify.h"
#include "mesh/state_hash.h"
#include "mesh/surface_compare.h"
#include "mesh/surface_projector.h"
#include "mesh/validate.h"

namespace imc::mesh::commands {

namespace {

base::Error refused(std::string why) {
  return base::Error{base::ErrorKind::invalid_argument, "", {}, std::move(why)};
}

base::Result<Output> report(const Report& r, bool json, bool valid) {
  return Output{r.text(json), valid};
}

ImportOptions import_options(const FileOptions& in) {
  ImportOptions o;
  o.target_radius = in.radius;
  o.merge_distance = in.merge_distance;
  o.sharp_angle_deg = in.sharp_angle_deg;
  o.repair = !in.strict;
  return o;
}

base::Result<FileFormat> output_format(const std::string& path, bool ascii) {
  base::Result<FileFormat> f = format_for_path(path);
  if (f && *f == FileFormat::ply_binary && ascii) return FileFormat::ply_ascii;
  return f;
}

std::string printed(const char* format, double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

}  // namespace

base::Result<Output> info(const FileOptions& in) {
  base::Result<Imported> m = import_mesh_file(in.path, import_options(in));
  if (!m) return std::move(m).error();
  Report r;
  r.add_text("file", in.path);
  const bool ok = describe(m->mesh, r);
  describe_import(m->report, r);
  return report(r, in.json, ok);
}

base::Result<Output> validate_file(const FileOptions& in) {
  base::Result<Imported> m = import_mesh_file(in.path, import_options(in));
  if (!m) return std::move(m).error();
  const ValidationReport v = validate(m->mesh);
  Report r;
  r.add_text("file", in.path);
  r.add_text("validate", v.ok() ? "ok" : std::to_string(v.total) + " violations");
  r.add_list("violation", v.violations);
  return report(r, in.json, v.ok());
}

base::Result<Output> hash(const FileOptions& in) {
  base::Result<Imported> m = import_mesh_file(in.path, import_options(in));
  if (!m) return std::move(m).error();
  const std::string h = hash_text(full_state_hash(m->mesh));
  if (!in.json) return Output{h + "\n", true};
  Report r;
  r.add_text("file", in.path);
  r.add_text("hash", h);
  return report(r, true, true);
}

base::Result<Output> convert(const ConvertOptions& o) {
  base::Result<FileFormat> format = output_format(o.out_path, o.ascii);
  if (!format) return std::move(format).error();
  base::Result<Imported> m = import_mesh_file(o.in.path, import_options(o.in));
  if (!m) return std::move(m).error();
  base::Result<std::size_t> written = write_mesh_file(m->mesh, o.out_path, *format);
  if (!written) return std::move(written).error();
  Report r;
  r.add_text("file", o.out_path);
  r.add("bytes", *written);
  const bool ok = describe(m->mesh, r);
  describe_import(m->report, r);
  return report(r, o.in.json, ok);
}

base::Result<Output> remesh_file(const RemeshOptions& o) {
  if (!(o.edge_length > 0.0f) || o.edge_length > 1e6f) {
    return refused("--edge-length must be in (0, 1e6], got " +
                   printed("%g", static_cast<double>(o.edge_length)));
  }
  if (o.iterations > kMaxIterations) {
    return refused("--iterations must be at most " + std::to_string(kMaxIterations) + ", got " +
                   std::to_string(o.iterations));
  }
  base::Result<FileFormat> format = output_format(o.io.out_path, o.io.ascii);
  if (!format) return std::move(format).error();
  base::Result<Imported> m = import_mesh_file(o.io.in.path, import_options(o.io.in));
  if (!m) return std::move(m).error();
  const SurfaceProjector input(m->mesh);
  mesh::RemeshOptions ro;
  ro.project = !o.no_project;
  ro.surface = &input;
  const TessellationStats st = remesh(m->mesh, o.edge_length, o.iterations, ro);
  const SurfaceDistance dist = distance_to_surface(m->mesh, input);
  base::Result<std::size_t> written = write_mesh_file(m->mesh, o.io.out_path, *format);
  if (!written) return std::move(written).error();
  Report r;
  r.add_text("file", o.io.out_path);
  r.add("splits", st.splits);
  r.add("collapses", st.collapses);
  r.add("flips", st.flips);
  r.add("passes", st.passes);
  r.add_raw("edges_in_band", printed("%.4f", edge_length_share(m->mesh, 0.8f, 4.0f / 3.0f)));
  r.add("projected", st.projected);
  r.add_raw("distance_max", printed("%.3g", dist.max));
  r.add_raw("distance_mean", printed("%.3g", dist.mean));
  const bool ok = describe(m->mesh, r);
  return report(r, o.io.in.json, ok);
}

namespace {

// --faces / --ratio as given, checked before anything is read.
base::Status check_target(const SimplifyFileOptions& o) {
  if (o.faces > 0 && o.ratio != 0.0) return refused("give --faces or --ratio, not both");
  if (o.faces == 0 && o.ratio == 0.0) return refused("give --faces N (at least 1) or --ratio R");
  if (o.faces == 0 && (!(o.ratio > 0.0) || !(o.ratio <= 1.0)))
    return refused("--ratio must be in (0, 1], got " + printed("%g", o.ratio));
  return base::Ok{};
}

// The target face count for a mesh of `faces` faces (check_target passed).
base::Result<std::uint32_t> target_faces(const SimplifyFileOptions& o, std::uint32_t faces) {
  if (o.faces > faces) {
    return refused("--faces " + std::to_string(o.faces) + " exceeds the input's " +
                   std::to_string(faces) + " faces");
  }
  if (o.faces > 0) return o.faces;
  const double t = o.ratio * static_cast<double>(faces) + 0.5;
  return std::max<std::uint32_t>(1, static_cast<std::uint32_t>(t));
}

}  // namespace

base::Result<Output> simplify_file(const SimplifyFileOptions& o) {
  if (!(o.color_weight > 0.0) || !(o.color_weight <= 1e6))
    return refused("--color-weight must be in (0, 1e6], got " + printed("%g", o.color_weight));
  if (base::Status st = check_target(o); !st) return std::move(st).error();
  base::Result<FileFormat> format = output_format(o.io.out_path, o.io.ascii);
  if (!format) return std::move(format).error();
  base::Result<Imported> m = import_mesh_file(o.io.in.path, import_options(o.io.in));
  if (!m) return std::move(m).error();
  base::Result<std::uint32_t> target = target_faces(o, m->mesh.face_count());
  if (!target) return std::move(target).error();
  const Mesh input = m->mesh;
  mesh::SimplifyOptions so;
  so.target_faces = *target;
  so.use_color = !o.no_color;
  so.color_weight = o.color_weight;
  base::Result<SimplifyStats> st = mesh::simplify(m->mesh, so);
  if (!st) return std::move(st).error();
  const SurfaceComparison cmp = compare_surfaces(input, m->mesh, o.samples);
  base::Result<std::size_t> written = write_mesh_file(m->mesh, o.io.out_path, *format);
  if (!written) return std::move(written).error();
  Report r;
  r.add_text("file", o.io.out_path);
  r.add_text("metric", o.no_color ? "quadric" : "quadric+color");
  r.add("faces_before", st->faces_before);
  r.add("target_faces", *target);
  r.add_raw("target_reached", st->target_reached ? "true" : "false");
  r.add("collapses", st->collapses);
  r.add("refused", st->refused);
  r.add("passes", st->passes);
  r.add_raw("hausdorff", printed("%.4g", cmp.hausdorff));
  r.add_raw("hausdorff_of_diagonal", printed("%.4g", cmp.hausdorff_of_diagonal));
  r.add_raw("color_rms", printed("%.4g", cmp.color_rms));
  r.add_raw("color_max", printed("%.4g", cmp.color_max));
  const bool ok = describe(m->mesh, r);
  return report(r, o.io.in.json, ok);
}

base::Result<Output> primitive(const PrimitiveOptions& o) {
  const std::optional<Shape> shape = shape_from_name(o.name);
  if (!shape) {
    std::string names;
    for (const Shape s : kAllShapes) {
      if (!names.empty()) names += ", ";
      names += shape_name(s);
    }
    return refused("unknown primitive '" + o.name + "' (one of " + names + ")");
  }
  TessellationParams params;
  params.edge_length = o.edge_length;
  base::Result<Mesh> m = make_primitive(*shape, o.radius, glm::vec3(0.0f), params);
  if (!m) return std::move(m).error();
  Report r;
  r.add_text("primitive", o.name);
  if (!o.out_path.empty()) {
    base::Result<FileFormat> format = output_format(o.out_path, o.ascii);
    if (!format) return std::move(format).error();
    base::Result<std::size_t> written = write_mesh_file(*m, o.out_path, *format);
    if (!written) return std::move(written).error();
    r.add_text("file", o.out_path);
  }
  const bool ok = describe(*m, r);
  return report(r, o.json, ok);
}

}  // namespace imc::mesh::commands
