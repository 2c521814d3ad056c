// imc-mesh's subcommands (mesh/commands/commands.h): the exact report of a known mesh
// (text and JSON), the state hash, conversions that keep it, and the error of each
// refused input.
#include "mesh/commands/commands.h"

#include <doctest/doctest.h>

#include <filesystem>
#include <string>

using namespace imc::mesh::commands;

namespace {

const std::string kData = std::string(IMC_SOURCE_DIR) + "/tests/mesh/data/";

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::path(IMC_BINARY_DIR) / "tests" / "mesh_commands";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

FileOptions file(const std::string& name, bool json = false) {
  FileOptions o;
  o.path = kData + name;
  o.json = json;
  return o;
}

}  // namespace

TEST_CASE("mesh commands: info reports counts, topology, validation, hash and the import") {
  const auto text = info(file("cube.ply"));
  REQUIRE(text.ok());
  CHECK(text->valid);
  CHECK(text->text == "file: " + kData +
                          "cube.ply\nvertices: 8\nfaces: 12\nedges: 18\nborder_loops: 0\n"
                          "sharp_edges: 12\nvalidate: ok\nhash: 82695c3f358d35f2\n"
                          "merged_vertices: 16\ndropped_faces: 0\nflipped_faces: 0\n"
                          "split_vertices: 0\nremoved_vertices: 0\nscale: 1\n");
  const auto json = info(file("cube.ply", true));
  REQUIRE(json.ok());
  CHECK(json->text ==
        "{\"file\":\"" + kData +
            "cube.ply\",\"vertices\":8,\"faces\":12,\"edges\":18,\"border_loops\":0,"
            "\"sharp_edges\":12,\"validate\":\"ok\",\"hash\":\"82695c3f358d35f2\","
            "\"merged_vertices\":16,\"dropped_faces\":0,\"flipped_faces\":0,"
            "\"split_vertices\":0,\"removed_vertices\":0,\"scale\":1,\"warning\":[]}\n");
}

TEST_CASE("mesh commands: a malformed file is the importer's error, naming file and line") {
  const auto o = info(file("broken.obj"));
  REQUIRE_FALSE(o.ok());
  CHECK(o.error().message() == kData + "broken.obj:5: face index 4 out of range (3 vertices)");
  CHECK(validate_file(file("broken.obj")).error() == o.error());
  CHECK(hash(file("broken.obj")).error() == o.error());
}

TEST_CASE("mesh commands: hash, and convert to PLY and back keeps the hash") {
  const auto h = hash(file("cube.obj"));
  REQUIRE(h.ok());
  REQUIRE(h->text.size() == 17);  // 16 hex digits and the newline
  CHECK(hash(file("cube.obj", true))->text ==
        "{\"file\":\"" + kData + "cube.obj\",\"hash\":\"" + h->text.substr(0, 16) + "\"}\n");
  for (const bool ascii : {false, true}) {
    ConvertOptions c;
    c.in = file("cube.obj");
    c.out_path = scratch(ascii ? "cube_ascii.ply" : "cube.ply");
    c.ascii = ascii;
    const auto converted = convert(c);
    REQUIRE(converted.ok());
    CHECK(converted->valid);
    CHECK(converted->text.find("hash: " + h->text.substr(0, 16) + "\n") != std::string::npos);
    FileOptions back;
    back.path = c.out_path;
    CHECK(hash(back)->text == h->text);
  }
  ConvertOptions bad;
  bad.in = file("cube.obj");
  bad.out_path = scratch("cube.stl");
  CHECK_FALSE(convert(bad).ok());
}

TEST_CASE("mesh commands: validate lists no violations of a valid mesh") {
  const auto o = validate_file(file("cube.ply", true));
  REQUIRE(o.ok());
  CHECK(o->valid);
  CHECK(o->text == "{\"file\":\"" + kData + "cube.ply\",\"validate\":\"ok\",\"violation\":[]}\n");
}

TEST_CASE("mesh commands: remesh refuses bad parameters before reading anything") {
  RemeshOptions r;
  r.io.in.path = "/nonexistent/x.obj";
  r.io.out_path = scratch("out.ply");
  r.edge_length = 0.0f;
  CHECK(remesh_file(r).error().message() == "--edge-length must be in (0, 1e6], got 0");
  r.edge_length = 0.1f;
  r.iterations = kMaxIterations + 1;
  CHECK(remesh_file(r).error().message() == "--iterations must be at most 100, got 101");
  r.iterations = 1;
  r.io.in = file("cube.ply");
  const auto done = remesh_file(r);
  REQUIRE(done.ok());
  CHECK(done->text.find("validate: ok\n") != std::string::npos);
  CHECK(done->text.rfind("file: " + r.io.out_path + "\nsplits: ", 0) == 0);
}

TEST_CASE("mesh commands: a primitive by name, an unknown name lists the known ones") {
  PrimitiveOptions p;
  p.name = "sphere";
  p.edge_length = 0.04f;
  const auto sphere = primitive(p);
  REQUIRE(sphere.ok());
  CHECK(sphere->valid);
  CHECK(sphere->text.rfind("primitive: sphere\nvertices: ", 0) == 0);
  CHECK(sphere->text.find("validate: ok\n") != std::string::npos);
  p.name = "tetra";
  CHECK(primitive(p).error().message() ==
        "unknown primitive 'tetra' (one of sphere, cube, cylinder, cone, pyramid, landscape)");
}

TEST_CASE("mesh commands: simplify refuses bad targets and a missing file, naming them") {
  SimplifyFileOptions s;
  s.io.in.path = "/nonexistent/x.obj";
  s.io.out_path = scratch("simplified.ply");
  CHECK(simplify_file(s).error().message() == "give --faces N (at least 1) or --ratio R");
  s.faces = 10;
  s.ratio = 0.5;
  CHECK(simplify_file(s).error().message() == "give --faces or --ratio, not both");
  s.faces = 0;
  s.ratio = 1.5;
  CHECK(simplify_file(s).error().message() == "--ratio must be in (0, 1], got 1.5");
  s.ratio = 0.5;
  s.color_weight = -1.0;
  CHECK(simplify_file(s).error().message() == "--color-weight must be in (0, 1e6], got -1");
  s.color_weight = 0.02;
  CHECK(simplify_file(s).error().message() == "/nonexistent/x.obj: cannot open file");
  s.ratio = 0.0;
  s.faces = 13;
  s.io.in = file("cube.ply");
  CHECK(simplify_file(s).error().message() == "--faces 13 exceeds the input's 12 faces");
}

TEST_CASE("mesh commands: simplify writes the mesh and reports the counts and errors") {
  SimplifyFileOptions s;
  s.io.in = file("cube.ply");
  s.io.out_path = scratch("simplified.ply");
  s.faces = 12;
  const auto done = simplify_file(s);
  REQUIRE(done.ok());
  CHECK(done->valid);
  CHECK(
      done->text.rfind("file: " + s.io.out_path +
                           "\nmetric: quadric+color\nfaces_before: 12\ntarget_faces: 12\n"
                           "target_reached: true\ncollapses: 0\nrefused: 0\npasses: 0\nhausdorff: ",
                       0) == 0);
  // A cube of 12 faces has no collapse that keeps its sharp edges.
  s.faces = 10;
  s.no_color = true;
  const auto stuck = simplify_file(s);
  REQUIRE(stuck.ok());
  CHECK(stuck->text.find("metric: quadric\n") != std::string::npos);
  CHECK(stuck->text.find("target_reached: false\ncollapses: 0\n") != std::string::npos);
  CHECK(stuck->text.find("faces: 12\n") != std::string::npos);
}
