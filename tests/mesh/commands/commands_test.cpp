// imc-mesh's subcommands (mesh/commands/commands.h): the exact report of a known mesh
// (text and JSON), the state hash, conversions that keep it, and the message of each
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
  const Output text = info(file("cube.ply"));
  CHECK(text.status == 0);
  CHECK(text.err.empty());
  CHECK(text.out == "file: " + kData +
                        "cube.ply\nvertices: 8\nfaces: 12\nedges: 18\nborder_loops: 0\n"
                        "sharp_edges: 12\nvalidate: ok\nhash: 82695c3f358d35f2\n"
                        "merged_vertices: 16\ndropped_faces: 0\nflipped_faces: 0\n"
                        "split_vertices: 0\nremoved_vertices: 0\nscale: 1\n");
  const Output json = info(file("cube.ply", true));
  CHECK(json.out ==
        "{\"file\":\"" + kData +
            "cube.ply\",\"vertices\":8,\"faces\":12,\"edges\":18,\"border_loops\":0,"
            "\"sharp_edges\":12,\"validate\":\"ok\",\"hash\":\"82695c3f358d35f2\","
            "\"merged_vertices\":16,\"dropped_faces\":0,\"flipped_faces\":0,"
            "\"split_vertices\":0,\"removed_vertices\":0,\"scale\":1,\"warning\":[]}\n");
}

TEST_CASE("mesh commands: a malformed file is one message on stderr and exit status 1") {
  const Output o = info(file("broken.obj"));
  CHECK(o.status == 1);
  CHECK(o.out.empty());
  CHECK(o.err == "imc-mesh: " + kData + "broken.obj:5: face index 4 out of range (3 vertices)\n");
  CHECK(validate_file(file("broken.obj")).err == o.err);
  CHECK(hash(file("broken.obj")).err == o.err);
}

TEST_CASE("mesh commands: hash, and convert to PLY and back keeps the hash") {
  const Output h = hash(file("cube.obj"));
  CHECK(h.status == 0);
  REQUIRE(h.out.size() == 17);  // 16 hex digits and the newline
  CHECK(hash(file("cube.obj", true)).out ==
        "{\"file\":\"" + kData + "cube.obj\",\"hash\":\"" + h.out.substr(0, 16) + "\"}\n");
  for (const bool ascii : {false, true}) {
    ConvertOptions c;
    c.in = file("cube.obj");
    c.out_path = scratch(ascii ? "cube_ascii.ply" : "cube.ply");
    c.ascii = ascii;
    const Output converted = convert(c);
    CHECK(converted.status == 0);
    CHECK(converted.out.find("hash: " + h.out.substr(0, 16) + "\n") != std::string::npos);
    FileOptions back;
    back.path = c.out_path;
    CHECK(hash(back).out == h.out);
  }
  ConvertOptions bad;
  bad.in = file("cube.obj");
  bad.out_path = scratch("cube.stl");
  const Output refused = convert(bad);
  CHECK(refused.status == 1);
  CHECK(refused.err.rfind("imc-mesh: ", 0) == 0);
}

TEST_CASE("mesh commands: validate lists no violations of a valid mesh") {
  const Output o = validate_file(file("cube.ply", true));
  CHECK(o.status == 0);
  CHECK(o.out == "{\"file\":\"" + kData + "cube.ply\",\"validate\":\"ok\",\"violation\":[]}\n");
}

TEST_CASE("mesh commands: remesh refuses bad parameters before reading anything") {
  RemeshOptions r;
  r.io.in.path = "/nonexistent/x.obj";
  r.io.out_path = scratch("out.ply");
  r.edge_length = 0.0f;
  CHECK(remesh_file(r).err == "imc-mesh: --edge-length must be in (0, 1e6], got 0\n");
  r.edge_length = 0.1f;
  r.iterations = kMaxIterations + 1;
  CHECK(remesh_file(r).err == "imc-mesh: --iterations must be at most 100, got 101\n");
  r.iterations = 1;
  r.io.in = file("cube.ply");
  const Output done = remesh_file(r);
  CHECK(done.status == 0);
  CHECK(done.out.find("validate: ok\n") != std::string::npos);
  CHECK(done.out.rfind("file: " + r.io.out_path + "\nsplits: ", 0) == 0);
}

TEST_CASE("mesh commands: a primitive by name, an unknown name lists the known ones") {
  PrimitiveOptions p;
  p.name = "sphere";
  p.edge_length = 0.04f;
  const Output sphere = primitive(p);
  CHECK(sphere.status == 0);
  CHECK(sphere.out.rfind("primitive: sphere\nvertices: ", 0) == 0);
  CHECK(sphere.out.find("validate: ok\n") != std::string::npos);
  p.name = "tetra";
  const Output unknown = primitive(p);
  CHECK(unknown.status == 1);
  CHECK(unknown.err ==
        "imc-mesh: unknown primitive 'tetra' (one of sphere, cube, cylinder, cone, pyramid, "
        "landscape)\n");
}
