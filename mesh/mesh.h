// The half-edge triangle mesh: storage, construction, traversal and change tracking.
// A Mesh is a plain value (copyable, single-threaded, no globals). Everything in it
// except the caches marked "not state" is replicated state, identical bit for bit on
// every instance and written by mesh/serialize.h; every mutation goes through a
// method here so the incremental hash and the change journal stay exact.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/ids.h"

namespace imc::mesh {

// Dynamic tessellation parameters (thesis §3.5.4-3.5.5). Replicated state: they are
// part of the canonical bytes, so every instance tessellates with the same numbers.
struct TessellationParams {
  float edge_length = 0.05f;                // preferred edge length L (mesh units)
  float split_ratio = 4.0f / 3.0f;          // split edges longer than split_ratio * L
  float collapse_ratio = 4.0f / 5.0f;       // collapse edges shorter than collapse_ratio * L
  float relax_weight = 0.5f;                // share of the tangential move centre_vertex applies
  std::uint32_t max_passes = 6;             // rounds of split/collapse/flip/centre per clean-up
  std::uint32_t max_operations = 1u << 20;  // hard cap of topology edits per clean-up
  auto operator<=>(const TessellationParams&) const = default;
};

// Where a consumer of the change journal stands (see Mesh::changes_since).
struct ChangeCursor {
  std::uint64_t generation = ~std::uint64_t{0};  // never equal to a real generation at first
  std::size_t vertex_pos = 0;
  std::size_t face_pos = 0;
};

// What changed since a cursor. When `everything` is true the journal was compacted (or
// the cursor is new) and the consumer must rescan all slots; the spans are then empty.
// Ids may repeat across calls and may name elements deleted since.
struct Changes {
  bool everything = false;
  std::span<const VertexId> vertices;
  std::span<const FaceId> faces;
};

class Mesh {
 public:
  static constexpr glm::vec4 kDefaultColor{1.0f, 1.0f, 1.0f, 1.0f};
  static constexpr std::uint32_t kHashChunk = 64;  // elements per incremental-hash chunk

  Mesh() = default;

  // ---- construction ------------------------------------------------------------
  // New vertices reuse the most recently freed slot first (free lists are LIFO).
  VertexId add_vertex(glm::vec3 position);
  // Adds triangle (a, b, c), counter-clockwise seen from outside, linking mates with
  // existing border half-edges. Refuses (naming the reason) anything that would make
  // an edge or a vertex non-manifold or flip orientation; the mesh is then unchanged.
  base::Result<FaceId> add_face(VertexId a, VertexId b, VertexId c);
  // Fills the gap between two consecutive border half-edges e0 = a->b, e1 = b->c with
  // the triangle (c, b, a).
  base::Result<FaceId> add_face(HalfEdgeId e0, HalfEdgeId e1);
  // Adds the triangle (b, a, v) on the border half-edge e = a->b.
  base::Result<FaceId> add_face(HalfEdgeId e, VertexId v);
  // Builds a mesh from an indexed triangle list (3 indices per face, ccw). Vertex i
  // becomes VertexId(i), face j FaceId(j), half-edges 3j..3j+2. Errors name the
  // triangle or vertex at fault.
  static base::Result<Mesh> from_triangles(std::span<const glm::vec3> positions,
                                           std::span<const std::uint32_t> indices,
                                           const TessellationParams& params = {});

  // ---- sizes and element state ---------------------------------------------------
  [[nodiscard]] std::uint32_t vertex_slots() const {
    return static_cast<std::uint32_t>(vertices_.size());
  }
  [[nodiscard]] std::uint32_t halfedge_slots() const {
    return static_cast<std::uint32_t>(halfedges_.size());
  }
  [[nodiscard]] std::uint32_t face_slots() const {
    return static_cast<std::uint32_t>(faces_.size());
  }
  [[nodiscard]] std::uint32_t vertex_count() const {
    return vertex_slots() - static_cast<std::uint32_t>(free_vertices_.size());
  }
  [[nodiscard]] std::uint32_t halfedge_count() const {
    return halfedge_slots() - static_cast<std::uint32_t>(free_halfedges_.size());
  }
  [[nodiscard]] std::uint32_t face_count() const {
    return face_slots() - static_cast<std::uint32_t>(free_faces_.size());
  }
  // Valid id naming a live slot.
  [[nodiscard]] bool is_live(VertexId v) const {
    return v.idx < vertices_.size() && !vertices_[v.idx].deleted;
  }
  [[nodiscard]] bool is_live(HalfEdgeId h) const {
    return h.idx < halfedges_.size() && !halfedges_[h.idx].deleted;
  }
  [[nodiscard]] bool is_live(FaceId f) const {
    return f.idx < faces_.size() && !faces_[f.idx].deleted;
  }
  [[nodiscard]] bool is_deleted(VertexId v) const { return vertices_[v.idx].deleted; }
  [[nodiscard]] bool is_deleted(HalfEdgeId h) const { return halfedges_[h.idx].deleted; }
  [[nodiscard]] bool is_deleted(FaceId f) const { return faces_[f.idx].deleted; }
  // Free lists in stack order: back() is reused next.
  [[nodiscard]] std::span<const VertexId> free_vertices() const { return free_vertices_; }
  [[nodiscard]] std::span<const HalfEdgeId> free_halfedges() const { return free_halfedges_; }
  [[nodiscard]] std::span<const FaceId> free_faces() const { return free_faces_; }

  // ---- attributes ------------------------------------------------------------------
  // Positions are binary32; commands carry these exact bits. Colour is RGBA float in
  // [0,1], also read as four texture-blend weights; uv is the detail texture coordinate.
  [[nodiscard]] glm::vec3 position(VertexId v) const { return vertices_[v.idx].position; }
  [[nodiscard]] glm::vec4 color(VertexId v) const { return vertices_[v.idx].color; }
  [[nodiscard]] glm::vec2 uv(VertexId v) const { return vertices_[v.idx].uv; }
  void set_position(VertexId v, glm::vec3 p);
  void set_color(VertexId v, glm::vec4 c);
  void set_uv(VertexId v, glm::vec2 t);
  // Per-edge sharp flag, stored on both half-edges of the edge.
  [[nodiscard]] bool is_sharp(HalfEdgeId h) const { return halfedges_[h.idx].sharp; }
  void set_sharp(HalfEdgeId h, bool sharp);
  // Live half-edges flagged sharp (derived, kept exact), so the common mesh without
  // any sharp edge skips sharp-vertex searches.
  [[nodiscard]] std::uint32_t sharp_halfedge_count() const { return sharp_count_; }
  // Per-half-edge (corner) normals: derived data, NOT state, not serialised or hashed.
  // Filled by mesh/normals; zero after construction and after deserialize.
  [[nodiscard]] glm::vec3 normal(HalfEdgeId h) const { return normals_[h.idx]; }
  void set_normal(HalfEdgeId h, glm::vec3 n) { normals_[h.idx] = n; }

  [[nodiscard]] const TessellationParams& params() const { return params_; }
  void set_params(const TessellationParams& p);

  // ---- connectivity ----------------------------------------------------------------
  [[nodiscard]] VertexId origin(HalfEdgeId h) const { return halfedges_[h.idx].origin; }
  [[nodiscard]] VertexId target(HalfEdgeId h) const { return origin(next(h)); }
  [[nodiscard]] HalfEdgeId next(HalfEdgeId h) const { return halfedges_[h.idx].next; }
  [[nodiscard]] HalfEdgeId prev(HalfEdgeId h) const { return halfedges_[h.idx].prev; }
  // Invalid on a border: there are no border half-edges, a border edge has one side.
  [[nodiscard]] HalfEdgeId mate(HalfEdgeId h) const { return halfedges_[h.idx].mate; }
  [[nodiscard]] FaceId face(HalfEdgeId h) const { return halfedges_[h.idx].face; }
  [[nodiscard]] HalfEdgeId halfedge(FaceId f) const { return faces_[f.idx].halfedge; }
  // One outgoing half-edge; on a border vertex always the border one (no mate), which
  // is the most clockwise, so a ccw walk from it visits the whole fan.
  [[nodiscard]] HalfEdgeId halfedge(VertexId v) const { return vertices_[v.idx].out; }
  [[nodiscard]] std::array<VertexId, 3> face_vertices(FaceId f) const;
  [[nodiscard]] std::array<HalfEdgeId, 3> face_halfedges(FaceId f) const;

  // Rotation inside a face (ccw = next) and around the origin vertex of h.
  [[nodiscard]] HalfEdgeId face_ccw(HalfEdgeId h) const { return next(h); }
  [[nodiscard]] HalfEdgeId face_cw(HalfEdgeId h) const { return prev(h); }
  // Next outgoing half-edge counter-clockwise / clockwise around origin(h); invalid
  // where the fan ends at a border.
  [[nodiscard]] HalfEdgeId vertex_ccw(HalfEdgeId h) const { return mate(prev(h)); }
  [[nodiscard]] HalfEdgeId vertex_cw(HalfEdgeId h) const;

  [[nodiscard]] bool is_border(HalfEdgeId h) const { return !mate(h).is_valid(); }
  [[nodiscard]] bool is_border(VertexId v) const;
  [[nodiscard]] bool is_isolated(VertexId v) const { return !halfedge(v).is_valid(); }
  [[nodiscard]] bool is_border(FaceId f) const;  // has a border edge
  // Number of neighbouring vertices (a border vertex has one more than half-edges out).
  [[nodiscard]] std::uint32_t degree(VertexId v) const;

  // Outgoing half-edges in ccw order, starting at halfedge(v). f(HalfEdgeId) is called
  // once each; bounded by the half-edge count even on a corrupted mesh.
  template <class F>
  void for_each_outgoing(VertexId v, F&& f) const {
    const HalfEdgeId start = halfedge(v);
    if (!start.is_valid()) return;
    HalfEdgeId h = start;
    for (std::uint32_t guard = 0; guard <= halfedge_slots(); ++guard) {
      f(h);
      h = vertex_ccw(h);
      if (!h.is_valid() || h == start) return;
    }
  }
  // Neighbours in ccw order (for a border vertex from the border edge of halfedge(v)
  // to the other border edge).
  template <class F>
  void for_each_neighbor(VertexId v, F&& f) const {
    HalfEdgeId last;
    for_each_outgoing(v, [&](HalfEdgeId h) {
      f(target(h));
      last = h;
    });
    if (last.is_valid() && is_border(halfedge(v))) f(origin(prev(last)));
  }
  [[nodiscard]] std::vector<HalfEdgeId> outgoing_halfedges(VertexId v) const;
  [[nodiscard]] std::vector<VertexId> adjacent_vertices(VertexId v) const;
  [[nodiscard]] std::vector<FaceId> adjacent_faces(VertexId v) const;
  // The half-edge v0->v1, or invalid.
  [[nodiscard]] HalfEdgeId find_halfedge(VertexId v0, VertexId v1) const;

  // Border loops. next_border(h) is the border half-edge that starts where border
  // half-edge h ends (the face side kept on the left), prev_border the one before.
  [[nodiscard]] HalfEdgeId next_border(HalfEdgeId h) const;
  [[nodiscard]] HalfEdgeId prev_border(HalfEdgeId h) const;
  [[nodiscard]] std::vector<HalfEdgeId> border_loop(HalfEdgeId h) const;
  // One half-edge per loop, the smallest id of each, in increasing order.
  [[nodiscard]] std::vector<HalfEdgeId> border_loops() const;

  // ---- change journal (not state) --------------------------------------------------
  // Every mutation appends the vertices / faces it touched (deduplicated between two
  // reads). A consumer (renderer, picking grid, normals) keeps its own ChangeCursor
  // and calls changes_since, which returns what was appended since and advances the
  // cursor. The journal is compacted when it outgrows 4x the slot count; cursors
  // from before then get `everything`. The tessellation does not use the journal
  // (its region comes from the command), so compaction never affects state.
  Changes changes_since(ChangeCursor& cursor) const;
  // Incremented by every mutation.
  [[nodiscard]] std::uint64_t revision() const { return revision_; }

  // ---- raw topology edits (for mesh/operations and importers) ----------------------
  // These keep no invariant themselves; callers restore them before returning and
  // check with validate() in tests. Allocation pops the free list (LIFO) else appends;
  // deletion resets the slot to canonical defaults and pushes it on the free list.
  VertexId new_vertex();
  HalfEdgeId new_halfedge();
  FaceId new_face();
  void delete_vertex(VertexId v);
  void delete_halfedge(HalfEdgeId h);
  void delete_face(FaceId f);
  void set_halfedge(HalfEdgeId h, VertexId origin, HalfEdgeId next, HalfEdgeId prev,
                    HalfEdgeId mate, FaceId face);
  void set_next(HalfEdgeId h, HalfEdgeId n);
  void set_prev(HalfEdgeId h, HalfEdgeId p);
  void set_mate(HalfEdgeId h, HalfEdgeId m);
  void set_origin(HalfEdgeId h, VertexId v);
  void set_face(HalfEdgeId h, FaceId f);
  void set_sharp_flag(HalfEdgeId h, bool sharp);  // this half-edge only
  void set_halfedge(FaceId f, HalfEdgeId h);
  void set_halfedge(VertexId v, HalfEdgeId h);
  // Re-points halfedge(v) at the border outgoing half-edge if v is on a border (or any
  // outgoing one otherwise; invalid when `fallback` is invalid and v lost its fan).
  void adjust_outgoing(VertexId v, HalfEdgeId fallback = {});
  // Links face f = (h0, h1, h2) into a ring with origins a, b, c (no mates touched).
  void link_triangle(FaceId f, HalfEdgeId h0, HalfEdgeId h1, HalfEdgeId h2, VertexId a, VertexId b,
                     VertexId c);

  // ---- storage records (read by mesh/serialize and mesh/state_hash) ---------------
  struct VertexRec {
    glm::vec3 position{0.0f};
    glm::vec4 color{kDefaultColor};
    glm::vec2 uv{0.0f};
    HalfEdgeId out;
    bool deleted = false;
  };
  struct HalfEdgeRec {
    VertexId origin;
    HalfEdgeId next, prev, mate;
    FaceId face;
    bool sharp = false;
    bool deleted = false;
  };
  struct FaceRec {
    HalfEdgeId halfedge;
    bool deleted = false;
  };
  [[nodiscard]] std::span<const VertexRec> vertex_records() const { return vertices_; }
  [[nodiscard]] std::span<const HalfEdgeRec> halfedge_records() const { return halfedges_; }
  [[nodiscard]] std::span<const FaceRec> face_records() const { return faces_; }

  // Incremental-hash bookkeeping (not state): one cached hash and a dirty flag per
  // kHashChunk elements of each array. Owned by mesh/state_hash.cpp.
  struct ChunkHashes {
    std::vector<std::uint64_t> hash;
    std::vector<std::uint8_t> dirty;
  };
  struct HashCache {
    ChunkHashes vertices, halfedges, faces;                 // record arrays
    ChunkHashes free_vertices, free_halfedges, free_faces;  // free lists
  };
  HashCache& hash_cache() const { return hash_cache_; }

  // Hands the record arrays (emptied, capacity kept) to a caller that refills them
  // and assign()s them back (deserialize into a spare mesh, so a restore reuses its
  // memory instead of faulting in fresh pages). Leaves this mesh empty.
  void release_storage(std::vector<VertexRec>& v, std::vector<HalfEdgeRec>& h,
                       std::vector<FaceRec>& f);
  // Replaces the whole state (used by deserialize); caches and journal restart.
  void assign(std::vector<VertexRec> v, std::vector<HalfEdgeRec> h, std::vector<FaceRec> f,
              std::vector<VertexId> fv, std::vector<HalfEdgeId> fh, std::vector<FaceId> ff,
              const TessellationParams& params);

  // ---- edit recording and patches (undo: replica/undo_history.h) -----------------
  // A Patch is one side of an edit, for the slots the edit touched: that side's
  // tessellation parameters and array sizes, the contents of every touched slot that
  // exists on that side (in the order first touched), and each free list's entries
  // above the prefix both sides share (top of the stack first). Replicated state once
  // it is in a Scene's undo history (docs/scene_format.md §7).
  template <class Rec, class IdT>
  struct PatchArray {
    std::uint32_t slots = 0;         // this side's slot count
    std::vector<std::uint32_t> ids;  // touched slots that exist on this side
    std::vector<Rec> records;        // their contents on this side (parallel to ids)
    std::uint32_t free_keep = 0;     // free-list prefix shared by both sides
    std::vector<IdT> free_tail;      // this side's entries above it, top first
    [[nodiscard]] bool empty() const { return ids.empty() && free_tail.empty(); }
  };
  struct Patch {
    TessellationParams params;
    PatchArray<VertexRec, VertexId> vertices;
    PatchArray<HalfEdgeRec, HalfEdgeId> halfedges;
    PatchArray<FaceRec, FaceId> faces;
  };
  // Starts recording the before-image of the next writes: from now on the first write
  // to each existing slot saves its contents, and free-list pops below the shared
  // prefix save the popped entries. Costs one branch per write while off.
  void begin_recording();
  // Resumes recording into an existing before-image (a snapshot restored mid-edit).
  void resume_recording(Patch before);
  [[nodiscard]] bool is_recording() const { return recorder_.active; }
  // The before-image so far (only while recording).
  [[nodiscard]] const Patch& recording() const { return recorder_.before; }
  // Whether the recording holds anything: a touched slot, a free-list change, a
  // different slot count or different parameters.
  [[nodiscard]] bool recording_changed() const;
  // Stops recording and hands over the before-image.
  Patch end_recording();
  // Swaps the mesh to `patch`'s side and leaves in `patch` the side the mesh was on:
  // applying it again goes back, bit for bit. O(patch). Not while recording. Slot
  // counts that shrink restart the change journal (consumers rescan).
  void apply_patch(Patch& patch);
  // After this mesh replaced `previous` as some consumer's mesh (a whole-mesh undo):
  // restarts the journal past `previous`'s generation, so every cursor rescans.
  void continue_journal_from(const Mesh& previous);
  // Frees derived data (normals, journal) of a mesh kept aside in an undo history;
  // restore_derived() sizes them again before it is used.
  void drop_derived();
  void restore_derived();

 private:
  void touch(VertexId v);
  void touch(HalfEdgeId h);
  void touch(FaceId f);
  void log_vertex(VertexId v);
  void log_face(FaceId f);
  // Recording hooks: call before writing a slot / popping a free list.
  void note(VertexId v) {
    if (recorder_.active) note_slow(v);
  }
  void note(HalfEdgeId h) {
    if (recorder_.active) note_slow(h);
  }
  void note(FaceId f) {
    if (recorder_.active) note_slow(f);
  }
  void note_slow(VertexId v);
  void note_slow(HalfEdgeId h);
  void note_slow(FaceId f);
  template <class Rec, class IdT>
  void note_pop(PatchArray<Rec, IdT>& a, const std::vector<IdT>& free) {
    if (recorder_.active && free.size() == a.free_keep && a.free_keep > 0) {
      a.free_tail.push_back(free.back());
      --a.free_keep;
    }
  }
  base::Result<FaceId> check_new_face(VertexId a, VertexId b, VertexId c) const;

  std::vector<VertexRec> vertices_;
  std::vector<HalfEdgeRec> halfedges_;
  std::vector<FaceRec> faces_;
  std::vector<VertexId> free_vertices_;
  std::vector<HalfEdgeId> free_halfedges_;
  std::vector<FaceId> free_faces_;
  TessellationParams params_;

  // Not state.
  std::uint32_t sharp_count_ = 0;
  std::vector<glm::vec3> normals_;
  mutable HashCache hash_cache_;
  std::uint64_t revision_ = 0;
  mutable std::uint64_t journal_generation_ = 0;
  mutable std::uint32_t journal_epoch_ = 1;
  std::vector<std::uint32_t> vertex_logged_epoch_;
  std::vector<std::uint32_t> face_logged_epoch_;
  std::vector<VertexId> vertex_journal_;
  std::vector<FaceId> face_journal_;
  // The before-image being recorded (replicated state while active: the Scene's
  // history writes it into snapshots) and per-slot marks of what it holds (not state).
  struct Recorder {
    bool active = false;
    std::uint32_t epoch = 0;
    std::vector<std::uint32_t> vertex_marks, halfedge_marks, face_marks;
    Patch before;
  };
  Recorder recorder_;
};

}  // namespace imc::mesh
