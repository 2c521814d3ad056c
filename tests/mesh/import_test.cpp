// build_mesh: merging, standard size, sharp edges, each non-manifold repair (and its
// rejection in strict mode) with exact messages, and file round trips through a Mesh.
#include "mesh/import.h"

#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "mesh/io_obj.h"
#include "mesh/io_ply.h"
#include "mesh/normals.h"
#include "mesh/state_hash.h"
#include "mesh/validate.h"

using namespace imc::mesh;

namespace {

ImportOptions keep_size() {
  ImportOptions o;
  o.target_radius = 0.0f;
  return o;
}

Imported import_obj(const std::string& text, const ImportOptions& o = keep_size()) {
  imc::base::Result<MeshData> d = parse_obj(text, "t.obj");
  REQUIRE_MESSAGE(d.ok(), d.error());
  imc::base::Result<Imported> r = build_mesh(*d, "t.obj", o);
  REQUIRE_MESSAGE(r.ok(), r.error());
  CHECK_MESSAGE(validate(r->mesh).ok(), validate(r->mesh).text());
  return std::move(r.value());
}

std::string strict_error(const std::string& text) {
  imc::base::Result<MeshData> d = parse_obj(text, "t.obj");
  REQUIRE(d.ok());
  ImportOptions o = keep_size();
  o.repair = false;
  imc::base::Result<Imported> r = build_mesh(*d, "t.obj", o);
  REQUIRE_FALSE(r.ok());
  return r.error().message();
}

// Two triangles sharing edge 1-3 (a square), plus extra lines appended by tests.
const std::string kSquare = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";

}  // namespace

TEST_CASE("import: the thesis PLY cube merges to 8 vertices, closed, with 12 sharp edges") {
  imc::base::Result<Imported> r =
      import_mesh_file(IMC_SOURCE_DIR "/tests/mesh/data/cube.ply", keep_size());
  REQUIRE_MESSAGE(r.ok(), r.error());
  const Mesh& m = r->mesh;
  CHECK(m.vertex_count() == 8);
  CHECK(m.face_count() == 12);
  CHECK(r->report.merged_vertices == 16);
  CHECK(r->report.removed_vertices == 0);
  CHECK(r->report.sharp_edges == 12);  // the cube's edges; the quad diagonals are flat
  CHECK(r->report.warnings.empty());
  CHECK(m.border_loops().empty());
  CHECK(validate(m).ok());
  CHECK(m.position(VertexId(0)) == glm::vec3(1, 1, -1));
}

TEST_CASE("import: the OBJ and PLY cubes give meshes of the same shape") {
  imc::base::Result<Imported> a = import_mesh_file(IMC_SOURCE_DIR "/tests/mesh/data/cube.obj", {});
  imc::base::Result<Imported> b = import_mesh_file(IMC_SOURCE_DIR "/tests/mesh/data/cube.ply", {});
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(a->mesh.vertex_count() == b->mesh.vertex_count());
  CHECK(a->report.sharp_edges == 12);
  // Standard size: centred, farthest vertex at kStandardRadius (corners at 0.3/sqrt(3)).
  const float c = static_cast<float>(kStandardRadius / std::sqrt(3.0));
  for (std::uint32_t v = 0; v < a->mesh.vertex_count(); ++v) {
    const glm::vec3 p = a->mesh.position(VertexId(v));
    CHECK(std::abs(p.x) == doctest::Approx(c).epsilon(1e-6));
    CHECK(std::abs(p.y) == doctest::Approx(c).epsilon(1e-6));
  }
  CHECK(a->report.scale == doctest::Approx(0.3 / std::sqrt(3.0)));
}

TEST_CASE("import: merge distance joins near-coincident vertices, lowest index survives") {
  const std::string text =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1.000001 0 0\nv 0 1.000001 0\nv 1 1 0\nf 1 2 3\nf 5 4 6\n";
  Imported exact = import_obj(text);
  CHECK(exact.mesh.vertex_count() == 6);
  CHECK(exact.report.merged_vertices == 0);
  CHECK(exact.mesh.border_loops().size() == 2);
  ImportOptions o = keep_size();
  o.merge_distance = 1e-5f;
  Imported merged = import_obj(text, o);
  CHECK(merged.mesh.vertex_count() == 4);
  CHECK(merged.report.merged_vertices == 2);
  CHECK(merged.mesh.border_loops().size() == 1);
  CHECK(merged.mesh.position(VertexId(1)) == glm::vec3(1, 0, 0));
}

TEST_CASE(
    "import repair: a third face on an edge is dropped and reported; strict mode rejects it") {
  const std::string text = kSquare + "v 0.5 0.5 1\nf 1 3 5\n";
  Imported r = import_obj(text);
  CHECK(r.mesh.face_count() == 2);
  CHECK(r.report.dropped_faces == 1);
  REQUIRE(r.report.warnings.size() == 2);
  CHECK(r.report.warnings[0] ==
        "t.obj:8: edge 1-3 already has 2 faces (non-manifold edge); face dropped (repaired)");
  CHECK(r.report.warnings[1] == "t.obj: 1 vertices not used by any face removed");
  CHECK(strict_error(text) ==
        "t.obj:8: edge 1-3 already has 2 faces (non-manifold edge); face dropped");
}

TEST_CASE("import repair: a face against its neighbour's orientation is flipped") {
  const std::string text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 4 3\n";
  Imported r = import_obj(text);
  CHECK(r.mesh.face_count() == 2);
  CHECK(r.report.flipped_faces == 1);
  REQUIRE(r.report.warnings.size() == 1);
  CHECK(r.report.warnings[0] ==
        "t.obj:6: edge 1-3 runs the same way in a neighbouring face (inconsistent orientation); "
        "face flipped (repaired)");
  CHECK(r.mesh.border_loops().size() == 1);
  CHECK(strict_error(text) ==
        "t.obj:6: edge 1-3 runs the same way in a neighbouring face (inconsistent orientation); "
        "face flipped");
}

TEST_CASE("import repair: two fans meeting at one vertex are split into two vertices") {
  // Bow tie: triangles (1,2,3) and (1,4,5) share only vertex 1.
  const std::string text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv -1 0 0\nv -1 -1 0\nf 1 2 3\nf 1 4 5\n";
  Imported r = import_obj(text);
  CHECK(r.mesh.vertex_count() == 6);
  CHECK(r.report.split_vertices == 1);
  REQUIRE(r.report.warnings.size() == 1);
  CHECK(r.report.warnings[0] ==
        "t.obj:1: vertex 1 joins 2 separate fans (non-manifold vertex); split into 2 vertices "
        "(repaired)");
  CHECK(r.mesh.position(VertexId(5)) == glm::vec3(0, 0, 0));
  CHECK(strict_error(text) ==
        "t.obj:1: vertex 1 joins 2 separate fans (non-manifold vertex); split into 2 vertices");
}

TEST_CASE("import repair: degenerate faces are dropped; a file without usable faces is an error") {
  Imported r = import_obj(kSquare + "f 1 1 2\n");
  CHECK(r.mesh.face_count() == 2);
  CHECK(r.report.warnings.at(0) == "t.obj:7: face has a repeated vertex; face dropped (repaired)");
  CHECK(strict_error(kSquare + "f 1 1 2\n") == "t.obj:7: face has a repeated vertex; face dropped");
  imc::base::Result<MeshData> none = parse_obj("v 0 0 0\nv 1 0 0\n", "empty.obj");
  REQUIRE(none.ok());
  CHECK(build_mesh(*none, "empty.obj", {}).error().message() == "empty.obj: no faces");
  imc::base::Result<MeshData> degenerate = parse_obj("v 0 0 0\nv 1 0 0\nf 1 2 2\n", "d.obj");
  CHECK(build_mesh(*degenerate, "d.obj", {}).error().message() ==
        "d.obj: no faces left after repair");
}

TEST_CASE("import: sharp edges follow the angle threshold") {
  // Two triangles folded by 90 degrees along edge 1-2.
  const std::string text = "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 0 -1\nf 1 2 3\nf 2 1 4\n";
  ImportOptions o = keep_size();
  o.sharp_angle_deg = 89.0f;
  CHECK(import_obj(text, o).report.sharp_edges == 1);
  o.sharp_angle_deg = 91.0f;
  CHECK(import_obj(text, o).report.sharp_edges == 0);
  Imported r = import_obj(text, keep_size());
  // Whole-mesh detection agrees with mesh-tools' local re-detection.
  std::vector<VertexId> all;
  for (std::uint32_t v = 0; v < r.mesh.vertex_slots(); ++v) all.push_back(VertexId(v));
  CHECK(mark_sharp_edges_around(r.mesh, all, 40.0f) == r.report.sharp_edges);
  const HalfEdgeId h = r.mesh.find_halfedge(VertexId(0), VertexId(1));
  REQUIRE(h.is_valid());
  CHECK(r.mesh.is_sharp(h));
  CHECK(r.mesh.is_sharp(r.mesh.mate(h)));
}

TEST_CASE("import: OBJ -> Mesh -> OBJ keeps positions and colours bit-exact and hashes equal") {
  std::string text;
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 5; ++x) {
      char line[128];
      std::snprintf(line, sizeof line, "v %.9g %.9g %.9g %.9g %.9g %.9g\n", x * 0.1234567, y / 3.0,
                    (x * y) * 1e-3, x / 4.0, y / 4.0, 0.5);
      text += line;
    }
  }
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 4; ++x) {
      const int a = y * 5 + x + 1;
      text += "f " + std::to_string(a) + " " + std::to_string(a + 1) + " " + std::to_string(a + 6) +
              "\n";
      text += "f " + std::to_string(a) + " " + std::to_string(a + 6) + " " + std::to_string(a + 5) +
              "\n";
    }
  }
  Imported first = import_obj(text);
  const MeshData out = mesh_to_data(first.mesh);
  imc::base::Result<MeshData> original = parse_obj(text, "t.obj");
  REQUIRE(original.ok());
  CHECK(std::memcmp(out.positions.data(), original->positions.data(), 25 * sizeof(glm::vec3)) == 0);
  CHECK(out.colors == original->colors);
  CHECK(out.triangles == original->triangles);
  Imported again = import_obj(write_obj(out));
  CHECK(full_state_hash(again.mesh) == full_state_hash(first.mesh));
  // And through both PLY encodings.
  for (const PlyEncoding e : {PlyEncoding::ascii, PlyEncoding::binary_little_endian}) {
    imc::base::Result<MeshData> p = parse_ply(write_ply(out, {e, false}), "t.ply");
    REQUIRE(p.ok());
    imc::base::Result<Imported> m = build_mesh(*p, "t.ply", keep_size());
    REQUIRE(m.ok());
    CHECK(full_state_hash(m->mesh) == full_state_hash(first.mesh));
  }
}

TEST_CASE("import: file helpers report unknown extensions and missing files") {
  CHECK(read_mesh_data("mesh.stl").error().message() ==
        "mesh.stl: unknown mesh file extension 'stl' (expected .obj or .ply)");
  CHECK(read_mesh_data("/nonexistent/x.obj").error().message() ==
        "/nonexistent/x.obj: cannot open file");
  CHECK(format_for_path("A.PLY").value() == FileFormat::ply_binary);
}

TEST_CASE(
    "import: seeded byte mutations of OBJ, ascii PLY and binary PLY never crash or half-build") {
  imc::base::Result<MeshData> cube = read_mesh_data(IMC_SOURCE_DIR "/tests/mesh/data/cube.ply");
  REQUIRE(cube.ok());
  const std::string seeds[] = {write_obj(*cube), write_ply(*cube, {PlyEncoding::ascii, true}),
                               write_ply(*cube, {PlyEncoding::binary_little_endian, false})};
  const char* names[] = {"m.obj", "m.ply", "m.ply"};
  std::uint64_t state = 77;
  auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<std::uint32_t>(state >> 33);
  };
  int parsed = 0;
  int built = 0;
  for (int k = 0; k < 3; ++k) {
    for (int round = 0; round < 1500; ++round) {
      std::string bytes = seeds[k];
      const int edits = 1 + static_cast<int>(next() % 4);
      for (int e = 0; e < edits && !bytes.empty(); ++e) {
        const std::size_t at = next() % bytes.size();
        switch (next() % 4) {
          case 0:
            bytes[at] = static_cast<char>(next());
            break;
          case 1:
            bytes.insert(at, 1, "0123456789 -./\n#ef"[next() % 18]);
            break;
          case 2:
            bytes.erase(at, 1 + next() % 8);
            break;
          default:
            bytes.resize(at);
            break;
        }
      }
      const bool obj = k == 0;
      imc::base::Result<MeshData> d = obj ? parse_obj(bytes, names[k]) : parse_ply(bytes, names[k]);
      if (!d) {
        REQUIRE(d.error().message().rfind(names[k], 0) == 0);  // every message names the file
        continue;
      }
      ++parsed;
      imc::base::Result<Imported> m = build_mesh(*d, names[k], {});
      if (!m) {
        REQUIRE(m.error().message().rfind(names[k], 0) == 0);
        continue;
      }
      ++built;
      REQUIRE(validate(m->mesh).ok());
    }
  }
  CHECK(parsed > 100);
  CHECK(built > 100);
}

TEST_CASE("import repair: the warning list is capped, the rest counted") {
  // 150 copies of one triangle: every copy after the first conflicts on all edges.
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (int i = 0; i < 150; ++i) text += "f 1 2 3\n";
  Imported r = import_obj(text);
  CHECK(r.mesh.face_count() == 2);  // the first copy, and the second one flipped
  CHECK(r.report.flipped_faces == 1);
  CHECK(r.report.dropped_faces == 148);
  REQUIRE(r.report.warnings.size() == 101);
  CHECK(r.report.warnings.back() == "t.obj: 49 more repairs not listed");
}

TEST_CASE("import: golden state hashes of the bundled cubes at the standard size") {
  // Changes when import behaviour (merge order, scaling, sharp detection) or the
  // canonical format (mesh/serialize) changes; update deliberately, with the reason.
  imc::base::Result<Imported> ply =
      import_mesh_file(IMC_SOURCE_DIR "/tests/mesh/data/cube.ply", {});
  imc::base::Result<Imported> obj =
      import_mesh_file(IMC_SOURCE_DIR "/tests/mesh/data/cube.obj", {});
  REQUIRE(ply.ok());
  REQUIRE(obj.ok());
  CHECK(full_state_hash(ply->mesh) == 0x9067a9c54a0a6e69ull);
  CHECK(full_state_hash(obj->mesh) == 0xbaa0c2b62902318full);
}
