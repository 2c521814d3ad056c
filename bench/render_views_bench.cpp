// Render benchmarks (run under a display, e.g. xvfb-run, with LIBGL_ALWAYS_SOFTWARE=1):
// the frame time of the eight DAVE views (4 screens x 2 eyes at 1400x1050) of an 80k-
// and a 320k-face mesh, and the cost of bringing the vertex buffers up to date after
// one local edit versus rebuilding them. With Mesa's llvmpipe the absolute numbers say
// little about a GPU; compare them with each other only.
// Output: --benchmark_format=json.
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>
#include <epoxy/gl.h>

#include "mesh/mesh.h"
#include "render/framebuffer.h"
#include "render/gl_context.h"
#include "render/mesh_surface.h"
#include "render/off_axis.h"
#include "render/view_renderer.h"

namespace {

using namespace imc;

struct Gl {
  std::unique_ptr<render::GlContext> context;
  std::unique_ptr<render::ViewRenderer> renderer;
};

base::Result<Gl> make_gl() {
  auto c = render::GlContext::create({});
  if (!c) return std::move(c).error();
  auto r = render::ViewRenderer::create();
  if (!r) return std::move(r).error();
  return Gl{std::move(c.value()), std::move(r.value())};
}

// The one context of all benchmarks, or null after skipping `state` with the reason.
Gl* gl(benchmark::State& state) {
  static base::Result<Gl> g = make_gl();
  if (g) return &g.value();
  static const std::string why = g.error().message();
  state.SkipWithError(why.c_str());
  return nullptr;
}

// A wavy landscape of about `faces` triangles through the mesh API.
mesh::Mesh landscape(int faces) {
  const int n = static_cast<int>(std::sqrt(double(faces) / 2.0));
  std::vector<glm::vec3> pos;
  std::vector<std::uint32_t> idx;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float x = -1.4f + 2.8f * float(i) / float(n), z = -1.4f + 2.8f * float(j) / float(n);
      pos.emplace_back(x, 0.6f + 0.15f * std::sin(x * 5.0f) * std::cos(z * 4.0f), z);
    }
  auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      idx.insert(idx.end(), {at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1),
                             at(i + 1, j)});
  return std::move(*mesh::Mesh::from_triangles(pos, idx));
}

std::vector<render::ScreenGeometry> screens() {
  const config::Screen cs[] = {
      {"front", {-1.65, 0.0, -1.65}, {1.65, 0.0, -1.65}, {-1.65, 2.475, -1.65}, 1400, 1050},
      {"left", {-1.65, 0.0, 1.65}, {-1.65, 0.0, -1.65}, {-1.65, 2.475, 1.65}, 1400, 1050},
      {"right", {1.65, 0.0, -1.65}, {1.65, 0.0, 1.65}, {1.65, 2.475, -1.65}, 1400, 1050},
      {"floor", {-1.65, 0.0, 0.825}, {1.65, 0.0, 0.825}, {-1.65, 0.0, -1.65}, 1400, 1050}};
  std::vector<render::ScreenGeometry> out;
  for (const auto& c : cs) out.push_back(render::screen_from_config(c).value());
  return out;
}

void BM_EightViews(benchmark::State& state) {
  Gl* const made = gl(state);
  if (made == nullptr) return;
  Gl& g = *made;
  g.context->make_current();
  const mesh::Mesh m = landscape(static_cast<int>(state.range(0)));
  render::MeshSurface surface;
  render::SurfaceBuffers buffers;
  surface.sync(m, buffers);
  auto fb = render::Framebuffer::create(1400, 1050);
  const auto scr = screens();
  render::FrameInput f;
  f.mesh = &buffers;
  f.view.head.position = {0.2f, 1.7f, 0.5f};
  f.view.cursor = {true, {0.0f, 0.6f, 0.0f}, 0.2f, false};
  for (auto _ : state) {
    for (const auto& s : scr) {
      for (config::Eye eye : {config::Eye::left, config::Eye::right}) {
        const glm::vec3 e = render::eye_position(f.view.head, eye, 0.065f);
        f.view_projection = *render::off_axis(s, e);
        f.eye = e;
        fb.value()->bind();
        g.renderer->draw(f);
      }
    }
    glFinish();
  }
  state.counters["faces"] = double(m.face_count());
  state.counters["views_per_s"] =
      benchmark::Counter(8.0 * double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_SyncAfterLocalEdit(benchmark::State& state) {
  Gl* const made = gl(state);
  if (made == nullptr) return;
  Gl& g = *made;
  g.context->make_current();
  mesh::Mesh m = landscape(static_cast<int>(state.range(0)));
  render::MeshSurface surface;
  render::SurfaceBuffers buffers;
  surface.sync(m, buffers);
  buffers.reset_stats();  // count the edits' uploads only
  const mesh::VertexId v(m.vertex_slots() / 2);
  float dy = 0.01f;
  for (auto _ : state) {
    m.set_position(v, m.position(v) + glm::vec3(0.0f, dy, 0.0f));  // one drag step
    dy = -dy;
    surface.sync(m, buffers);
    glFinish();
  }
  state.counters["bytes_per_sync"] = double(buffers.stats().total()) / double(state.iterations());
}

void BM_FullRebuild(benchmark::State& state) {
  Gl* const made = gl(state);
  if (made == nullptr) return;
  Gl& g = *made;
  g.context->make_current();
  mesh::Mesh m = landscape(static_cast<int>(state.range(0)));
  render::MeshSurface surface;
  render::SurfaceBuffers buffers;
  for (auto _ : state) {
    surface.reset();
    surface.sync(m, buffers);
    glFinish();
  }
}

BENCHMARK(BM_EightViews)->Arg(80000)->Arg(320000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SyncAfterLocalEdit)
    ->Arg(80000)
    ->Arg(320000)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK(BM_FullRebuild)->Arg(80000)->Arg(320000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
