// imc-mesh: mesh files from the command line: info, validate, hash, convert, remesh,
// simplify, primitive (see docs/mesh_files.md). Parses options with CLI11, runs the command of
// mesh/commands/commands.h and prints what it returns.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "app/program.h"
#include "mesh/commands/commands.h"

using namespace imc::mesh::commands;

namespace {

void add_file_options(CLI::App* cmd, FileOptions& o) {
  cmd->add_option("file", o.path, "mesh file (.obj or .ply)")->required();
  cmd->add_option("--radius", o.radius,
                  "scale to this bounding radius on import (0: keep the size)")
      ->capture_default_str();
  cmd->add_option("--merge-distance", o.merge_distance,
                  "merge vertices closer than this (0: equal only)")
      ->capture_default_str();
  cmd->add_option("--sharp-angle", o.sharp_angle_deg,
                  "dihedral angle (degrees) above which edges are sharp")
      ->capture_default_str();
  cmd->add_flag("--strict", o.strict, "reject non-manifold input instead of repairing it");
  cmd->add_flag("--json", o.json, "print one JSON object");
}

int print(const imc::base::Result<Output>& o) {
  if (!o) {
    std::fprintf(stderr, "imc-mesh: %s\n", o.error().message().c_str());
    return 1;
  }
  std::fputs(o->text.c_str(), stdout);
  return o->valid ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  imc::app::prefer_huge_pages(argv);
  CLI::App app{"imc-mesh: mesh files: info, validate, hash, convert, remesh, simplify, primitive"};
  imc::app::CommonOptions common;
  imc::app::add_common_options(app, common);
  app.require_subcommand(1);

  FileOptions info;
  add_file_options(
      app.add_subcommand("info", "counts, border loops, sharp edges, validation, hash"), info);
  FileOptions valid;
  add_file_options(
      app.add_subcommand("validate", "check every mesh invariant (exit 1 on violations)"), valid);
  FileOptions hash;
  add_file_options(app.add_subcommand("hash", "the state hash of the imported mesh"), hash);

  ConvertOptions conv;
  auto* convert =
      app.add_subcommand("convert", "read one mesh file and write another (format by extension)");
  add_file_options(convert, conv.in);
  convert->add_option("out", conv.out_path, "output file (.obj or .ply)")->required();
  convert->add_flag("--ascii", conv.ascii, "write PLY as ascii (default binary_little_endian)");

  RemeshOptions rem;
  auto* remesh = app.add_subcommand("remesh", "isotropic remeshing to an edge length");
  add_file_options(remesh, rem.io.in);
  remesh->add_option("out", rem.io.out_path, "output file (.obj or .ply)")->required();
  remesh->add_option("--edge-length", rem.edge_length, "target edge length L")->required();
  remesh->add_option("--iterations", rem.iterations, "rounds of split/collapse/flip/relax")
      ->capture_default_str();
  remesh->add_flag("--ascii", rem.io.ascii, "write PLY as ascii");
  remesh->add_flag("--no-project", rem.no_project,
                   "do not project vertices back onto the input surface");

  SimplifyFileOptions simp;
  auto* simplify = app.add_subcommand(
      "simplify", "quadric simplification keeping colours and sharp edges to a face count");
  add_file_options(simplify, simp.io.in);
  simplify->add_option("out", simp.io.out_path, "output file (.obj or .ply)")->required();
  auto* faces = simplify->add_option("--faces", simp.faces, "target face count (at most)");
  simplify->add_option("--ratio", simp.ratio, "target share of the input's faces, (0, 1]")
      ->excludes(faces);
  simplify->add_flag("--no-color", simp.no_color,
                     "plain geometric quadric (colours interpolated, not in the metric)");
  simplify
      ->add_option("--color-weight", simp.color_weight,
                   "colour difference 1 weighs as this share of the bbox diagonal")
      ->capture_default_str();
  simplify
      ->add_option("--samples", simp.samples,
                   "surface samples per mesh for the Hausdorff and colour error")
      ->capture_default_str();
  simplify->add_flag("--ascii", simp.io.ascii, "write PLY as ascii");

  PrimitiveOptions prim;
  auto* primitive = app.add_subcommand(
      "primitive", "build a primitive: sphere, cube, cylinder, cone, pyramid, landscape");
  primitive->add_option("name", prim.name, "shape name")->required();
  primitive->add_option("--edge-length", prim.edge_length, "preferred edge length L")
      ->capture_default_str();
  primitive->add_option("--radius", prim.radius, "radius of the shape")->capture_default_str();
  primitive->add_option("--out", prim.out_path, "also write the mesh to this file");
  primitive->add_flag("--ascii", prim.ascii, "write PLY as ascii");
  primitive->add_flag("--json", prim.json, "print one JSON object");

  CLI11_PARSE(app, argc, argv);
  if (!imc::app::init_logging(common)) return 2;

  if (app.got_subcommand("info")) return print(imc::mesh::commands::info(info));
  if (app.got_subcommand("validate")) return print(validate_file(valid));
  if (app.got_subcommand("hash")) return print(imc::mesh::commands::hash(hash));
  if (app.got_subcommand("convert")) return print(imc::mesh::commands::convert(conv));
  if (app.got_subcommand("remesh")) return print(remesh_file(rem));
  if (app.got_subcommand("simplify")) return print(simplify_file(simp));
  return print(imc::mesh::commands::primitive(prim));
}
