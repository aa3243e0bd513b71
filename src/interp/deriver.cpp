// The derivation engine: rule application, sequences, leaves, and the
// parallel per-lot driver that merges results into a Model.
//
// A shape's tags are the names of every rule on its derivation path; tag
// sets are interned per lot ((parent set, tag) -> set), so adding a tag is a
// hash lookup and shapes carry a 32-bit id.
#include "interp/interp.hpp"

#include "geometry/mesh.hpp"
#include "geometry/polygon.hpp"
#include "resolve/attr_value.hpp"

#include <tbb/task_arena.h>

#include <pthread.h>

#include <algorithm>
#include <cassert>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <tuple>
#include <unordered_set>

namespace proclod::interp {

using namespace ast;

namespace {

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
    std::uint64_t z = a ^ (b + 0x9E3779B97F4A7C15ull + (a << 6) + (a >> 2));
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

#if defined(__SANITIZE_ADDRESS__)
#define PROCLOD_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PROCLOD_ASAN 1
#endif
#endif

// Stack the interpreter may not use: what the deepest unchecked call chain
// below a check (an operation's geometry code, a library) may need.
// AddressSanitizer's red zones make every frame several times larger.
#ifdef PROCLOD_ASAN
constexpr std::size_t kStackReserve = std::size_t(8) << 20;
constexpr std::size_t kStackPerDepth = std::size_t(16) << 10;
#else
constexpr std::size_t kStackReserve = std::size_t(2) << 20;
constexpr std::size_t kStackPerDepth = std::size_t(4) << 10;
#endif
constexpr std::size_t kStackBase = std::size_t(64) << 20;
constexpr std::size_t kStackMax = std::size_t(4) << 30;

// The current thread's stack: lowest address and size; false if unknown.
bool current_stack(std::uintptr_t& low, std::size_t& size) {
    pthread_attr_t attr;
    if (pthread_getattr_np(pthread_self(), &attr) != 0) return false;
    void* addr = nullptr;
    std::size_t bytes = 0;
    const bool ok = pthread_attr_getstack(&attr, &addr, &bytes) == 0;
    pthread_attr_destroy(&attr);
    if (!ok) return false;
    low = reinterpret_cast<std::uintptr_t>(addr);
    size = bytes;
    return true;
}

// The stack a derivation thread gets: rule applications nest up to max_depth
// deep, each a few frames of the recursive interpreter.
std::size_t derivation_stack_bytes(int max_depth) {
    const std::size_t depth = std::size_t(std::max(max_depth, 1));
    return std::min(kStackMax, kStackBase + depth * kStackPerDepth);
}

// Runs `workers` threads with `stack_bytes` of stack each (fewer bytes when the
// system refuses that much: the interpreter's stack check then stops the
// derivation before it overflows), and waits for them. An exception thrown by
// `body` is rethrown here.
void run_on_big_stacks(int workers, std::size_t stack_bytes, const std::function<void()>& body) {
    struct Worker {
        const std::function<void()>* body;
        std::exception_ptr error;
        pthread_t thread{};
        bool started = false;
    };
    std::vector<Worker> pool(std::size_t(std::max(workers, 1)));
    for (Worker& w : pool) {
        w.body = &body;
        for (std::size_t bytes = stack_bytes;; bytes /= 2) {
            pthread_attr_t attr;
            pthread_attr_init(&attr);
            pthread_attr_setstacksize(&attr, std::max<std::size_t>(bytes, PTHREAD_STACK_MIN));
            const int rc = pthread_create(
                &w.thread, &attr,
                [](void* p) -> void* {
                    auto* self = static_cast<Worker*>(p);
                    try {
                        (*self->body)();
                    } catch (...) {
                        self->error = std::current_exception();
                    }
                    return nullptr;
                },
                &w);
            pthread_attr_destroy(&attr);
            if (rc == 0) {
                w.started = true;
                break;
            }
            if (bytes <= (std::size_t(8) << 20)) break;
        }
        if (!w.started) break;  // the threads already started do the work
    }
    bool any = false;
    for (Worker& w : pool)
        if (w.started) {
            pthread_join(w.thread, nullptr);
            any = true;
        }
    if (!any) body();  // no thread at all: the caller's stack, still checked
    for (Worker& w : pool)
        if (w.error) std::rethrow_exception(w.error);
}

}  // namespace

bool Deriver::stack_exhausted(const SourceLoc& loc, bool rule) {
    if (stack_floor_ == 0 || reinterpret_cast<std::uintptr_t>(__builtin_frame_address(0)) >= stack_floor_)
        return false;
    if (!aborted_)
        shared_.diags.error(loc, std::string(rule ? "rule applications" : "expression evaluation") +
                                     " nested too deeply for the " + std::to_string(stack_bytes_ >> 20) +
                                     " MiB stack of the derivation thread (" +
                                     (rule ? "runaway recursion? lower --max-depth" : "runaway recursion in a function?") +
                                     "); derivation of this lot stopped");
    aborted_ = true;
    return true;
}

bool Deriver::string_fits(std::size_t size, const SourceLoc& loc) {
    if (size <= shared_.options.limits.max_string_length) return true;
    if (!aborted_)
        shared_.diags.error(loc, "string of " + std::to_string(size) + " bytes exceeds the string length limit of " +
                                     std::to_string(shared_.options.limits.max_string_length) +
                                     " (raise it with --max-string-length); derivation of this lot stopped");
    aborted_ = true;
    return false;
}

bool Deriver::array_fits(std::size_t size, const SourceLoc& loc) {
    if (size <= shared_.options.limits.max_array_size) return true;
    if (!aborted_)
        shared_.diags.error(loc, "array of " + std::to_string(size) + " elements exceeds the array size limit of " +
                                     std::to_string(shared_.options.limits.max_array_size) +
                                     " (raise it with --max-array-size); derivation of this lot stopped");
    aborted_ = true;
    return false;
}

Deriver::Deriver(Shared& shared, const Lot& lot, std::uint64_t seed, LotResult& out)
    : shared_(shared), lot_(lot), out_(out) {
    std::uintptr_t low = 0;
    if (current_stack(low, stack_bytes_) && stack_bytes_ > 2 * kStackReserve) stack_floor_ = low + kStackReserve;
    attr_cache_.resize(shared.program.attrs.size());
    attr_state_.assign(shared.program.attrs.size(), 0);
    out_.tag_table = IdSets(std::uint32_t(shared.program.names.size()));  // handle 0: no tags

    // The initial shape: scope x along the lot's first edge, y along its
    // normal, geometry in the scope frame.
    Face face = lot.polygon;
    initial_.rng = seed;
    auto g = std::make_shared<Geometry>();
    g->poly.faces.push_back(face);
    initial_.geom = g;
    initial_.material = std::make_shared<MaterialState>();
    vec3 n = geometry::normal(face.outer);
    if (glm::length(n) < 0.5) n = vec3(0, 1, 0);
    vec3 x = face.outer.size() >= 2 ? face.outer[1] - face.outer[0] : vec3(1, 0, 0);
    x -= n * glm::dot(x, n);
    if (glm::length(x) < 1e-12) x = std::fabs(n.x) < 0.9 ? glm::cross(n, vec3(1, 0, 0)) : glm::cross(n, vec3(0, 0, 1));
    x = glm::normalize(x);
    initial_.rot = mat3(1.0);
    initial_.origin = vec3(0.0);
    realign_scope(initial_, mat3(x, n, glm::cross(x, n)));
    // The object frame (initialShape.origin) and the initial pivot: the first
    // vertex, with the initial scope's axes.
    object_origin_ = face.outer.empty() ? vec3(0.0) : face.outer[0];
    object_rot_ = initial_.rot;
    set_pivot(initial_, object_origin_, object_rot_);
}

std::uint32_t Deriver::add_tag(std::uint32_t set, std::uint32_t tag) {
    // Equal sets have equal handles, whatever path reached them.
    return out_.tag_table.insert(set, tag);
}

void Deriver::set_import_attrs(const ast::Stmt& st, Shape& child, Shape& cur, const Frame& f) {
    auto o = std::make_shared<AttrOverrides>(child.overrides ? *child.overrides : AttrOverrides{});
    for (std::size_t i = 0; i < st.import_args.size() && i < st.import_arg_attrs.size(); ++i) {
        const int id = st.import_arg_attrs[i];
        if (id < 0) continue;
        Value v = eval(*st.import_args[i].second, cur, f);
        bool found = false;
        for (auto& [aid, val] : *o)
            if (aid == id) {
                val = v;
                found = true;
            }
        if (!found) o->emplace_back(id, std::move(v));
    }
    child.overrides = o;
}

std::int32_t Deriver::add_lod_group(const Shape& s) {
    LodGroup g;
    const vec3 half = glm::abs(s.size) * 0.5;
    g.center = s.origin + s.rot * (s.size * 0.5);
    for (int i = 0; i < 3; ++i) g.axes[i] = s.rot[i];
    g.half_size = half;
    g.tags = s.tags;
    g.rule = s.symbol;
    out_.groups.push_back(g);
    return std::int32_t(out_.groups.size()) - 1;
}

bool Deriver::count_triangles(std::uint64_t n, const SourceLoc& at) {
    const std::uint64_t total = shared_.triangles.fetch_add(n, std::memory_order_relaxed) + n;
    if (total <= shared_.options.limits.max_triangles) return true;
    if (!shared_.triangle_limit_hit.exchange(true))
        shared_.diags.error(at, "triangle limit of " + std::to_string(shared_.options.limits.max_triangles) +
                                    " triangles reached (raise it with --max-triangles); derivation stopped");
    aborted_ = true;
    return false;
}

bool Deriver::count_model_bytes(std::uint64_t n, const SourceLoc& at) {
    const std::uint64_t total = shared_.model_bytes.fetch_add(n, std::memory_order_relaxed) + n;
    if (total <= shared_.options.limits.max_model_bytes) return true;
    if (!shared_.model_bytes_limit_hit.exchange(true))
        shared_.diags.error(at, "model size limit of " + std::to_string(shared_.options.limits.max_model_bytes) +
                                    " bytes" +
                                    (shared_.options.limits.max_model_bytes >> 20
                                         ? " (" + std::to_string(shared_.options.limits.max_model_bytes >> 20) + " MiB)"
                                         : std::string()) +
                                    " reached (" + std::to_string(out_.leaves.size()) +
                                    " leaves in this lot; runaway rule? raise it with --max-model-bytes); "
                                    "derivation stopped");
    aborted_ = true;
    return false;
}

bool Deriver::shape_vertices_ok(std::uint64_t vertices, const SourceLoc& at, const char* what) {
    if (vertices <= shared_.options.limits.max_shape_vertices) return true;
    shared_.diags.error(at, std::string(what) + " makes a shape of " + std::to_string(vertices) +
                                " vertices, more than the limit of " +
                                std::to_string(shared_.options.limits.max_shape_vertices) +
                                " (raise it with --max-shape-vertices); derivation of this lot stopped");
    aborted_ = true;
    return false;
}

bool Deriver::count_shape(const SourceLoc& loc, const std::string& rule) {
    ++out_.shapes;
    std::uint64_t n = shared_.shapes.fetch_add(1, std::memory_order_relaxed) + 1;
    if (n > shared_.options.limits.max_shapes) {
        if (!shared_.shape_limit_hit.exchange(true))
            shared_.diags.error(loc, "shape limit of " + std::to_string(shared_.options.limits.max_shapes) +
                                         " shapes reached in rule '" + rule +
                                         "' (raise it with --max-shapes); derivation stopped");
        aborted_ = true;
        return false;
    }
    return true;
}

bool Deriver::shape_finite(const Shape& s, const SourceLoc& at, const std::string& who, const char* verb,
                           bool geometry) {
    const char* what = nullptr;
    double bad = 0.0;
    auto test = [&](double x, const char* part) {
        if (what || std::fabs(x) <= kMaxCoordinate) return;  // (NaN fails the comparison)
        what = part;
        bad = x;
    };
    for (int i = 0; i < 3; ++i) {
        test(s.origin[i], "scope origin coordinate");
        test(s.size[i], "scope size");
        for (int k = 0; k < 3; ++k) test(s.rot[i][k], "scope axis component");
    }
    if (geometry && s.geom && !what) {
        if (s.geom->asset) {
            // The transform's entries need only be numbers (a far-off asset
            // scaled up has large ones); where its vertices land is what counts.
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r)
                    if (!std::isfinite(s.geom->asset_xform[c][r])) test(s.geom->asset_xform[c][r], "asset transform entry");
            const Box3 b = geometry_bounds(*s.geom);
            if (!b.empty())
                for (int i = 0; i < 3; ++i) {
                    test(b.min[i], "geometry coordinate");
                    test(b.max[i], "geometry coordinate");
                }
        }
        for (const Face& fc : s.geom->poly.faces) {
            for (const vec3& p : fc.outer)
                for (int i = 0; i < 3; ++i) test(p[i], "geometry coordinate");
            for (const auto& h : fc.holes)
                for (const vec3& p : h)
                    for (int i = 0; i < 3; ++i) test(p[i], "geometry coordinate");
            if (what) break;
        }
    }
    if (!what) return true;
    char num[40];
    std::snprintf(num, sizeof num, "%g", bad);
    if (!aborted_)
        shared_.diags.error(at, who + " " + verb + " a " + what +
                                    (std::isnan(bad) ? std::string(" that is not a number")
                                                     : std::string(" of ") + num + ", larger than the 1e12 m a model can hold") +
                                    "; derivation of this lot stopped");
    aborted_ = true;
    return false;
}

void Deriver::run_part(const ast::Stmt& op, const ast::Seq& seq, Shape& c, const Frame& f, int depth) {
    if (aborted_ || !shape_finite(c, op.loc, op.name, "makes")) return;
    run_seq(seq, c, f, depth);
}

Shape Deriver::child_of(Shape& parent) {
    Shape c = parent;
    c.rng = mix(parent.rng, ++parent.children);
    c.children = 0;
    return c;
}

void Deriver::run(int start_rule) {
    if (start_rule < 0) return;
    Shape s = initial_;
    if (!shape_finite(s, SourceLoc{intern_path(lot_.name), 0, 0}, "the lot", "has")) return;
    const RuleInfo& r = shared_.program.rules[start_rule];
    std::vector<Value> args;
    if (!r.rule->params.empty())
        shared_.diags.error(r.rule->loc, "start rule '" + r.qname + "' must not take parameters");
    else
        apply_rule(start_rule, s, std::move(args), 0, r.rule->loc);
}

void Deriver::apply_rule(int rule, Shape& s, std::vector<Value> args, int depth, SourceLoc call) {
    const RuleInfo& r = shared_.program.rules[rule];
    if (aborted_ || !count_shape(call, r.qname)) return;
    if (depth >= shared_.options.limits.max_depth) {
        shared_.diags.error(call, "derivation depth limit of " + std::to_string(shared_.options.limits.max_depth) +
                                      " reached in rule '" + r.qname +
                                      "' (runaway recursion? raise it with --max-depth); this branch stops here");
        return;
    }
    if (stack_exhausted(call, true)) return;
    s.tags = add_tag(s.tags, r.tag);
    s.symbol = r.tag;
    s.prev_origin = s.origin;
    s.prev_rot = s.rot;
    s.prev_size = s.size;
    std::uint32_t saved = current_rule_;
    current_rule_ = std::uint32_t(rule);
    Frame f{args.data(), int(args.size())};
    bool produced = run_seq(r.rule->body, s, f, depth + 1);
    if (!produced && !aborted_) emit_leaf(s, call);
    current_rule_ = saved;
}

bool Deriver::run_seq(const Seq& seq, Shape& cur, const Frame& f, int depth) {
    bool produced = false;
    for (const Stmt& st : seq) {
        if (aborted_) return true;
        switch (st.kind) {
        case StmtKind::Nil: return true;  // the shape is deleted
        case StmtKind::Push: {
            Shape copy = child_of(cur);
            copy.prev_origin = cur.origin;
            copy.prev_rot = cur.rot;
            copy.prev_size = cur.size;
            produced |= run_seq(st.body, copy, f, depth);
            break;
        }
        case StmtKind::Case: {
            for (const Branch& b : st.branches) {
                if (!b.cond || eval(*b.cond, cur, f).as_bool()) {
                    produced |= run_seq(b.seq, cur, f, depth);
                    break;
                }
            }
            break;
        }
        case StmtKind::Stochastic: {
            double r = rand01(cur) * 100.0, acc = 0.0;
            const Branch* chosen = nullptr;
            for (const Branch& b : st.branches) {
                if (!b.cond) { chosen = &b; break; }
                acc += eval_float(*b.cond, cur, f);
                if (r < acc) { chosen = &b; break; }
            }
            if (chosen) produced |= run_seq(chosen->seq, cur, f, depth);
            break;
        }
        case StmtKind::Call:
            switch (st.res_kind) {
            case CallKind::Operation: {
                const GeometryPtr before = cur.geom;
                produced |= exec_op(st, cur, f, depth);
                if (aborted_) return true;
                // Any operation that made a number a model cannot hold, or grew
                // the geometry past the limit, stops the lot. (Geometry is
                // immutable: the same pointer is the same, checked geometry.)
                if (!shape_finite(cur, st.loc, st.name, "makes", cur.geom != before)) return true;
                if (cur.geom && !cur.geom->poly.faces.empty() &&
                    !shape_vertices_ok(geometry::vertex_count(cur.geom->poly), st.loc, st.name.c_str()))
                    return true;
                break;
            }
            case CallKind::Rule: {
                std::vector<Value> args;
                args.reserve(st.args.size());
                for (const auto& a : st.args) args.push_back(eval(*a, cur, f));
                Shape c = child_of(cur);
                if (!st.import_args.empty()) set_import_attrs(st, c, cur, f);
                apply_rule(st.res_index, c, std::move(args), depth, st.loc);
                produced = true;
                break;
            }
            case CallKind::Leaf:
            case CallKind::Unresolved: {
                Shape c = child_of(cur);
                if (!count_shape(st.loc, st.name)) return true;
                c.tags = add_tag(c.tags, std::uint32_t(st.res_index));
                c.symbol = std::uint32_t(st.res_index);
                emit_leaf(c, st.loc);
                produced = true;
                break;
            }
            }
            break;
        }
    }
    return produced;
}

void Deriver::emit_leaf(const Shape& s, const SourceLoc& at) {
    if (capture_) {  // inside modify: the shape goes back into the modified geometry
        capture_->push_back(s);
        return;
    }
    LeafOut leaf;
    leaf.symbol = s.symbol;
    leaf.tags = s.tags;
    leaf.keep = s.keep;
    if (s.geom && s.geom->asset && s.geom->lod) leaf.lod_group = s.lod_group;
    if (s.material) {
        leaf.material_state = s.material;
        leaf.material = &s.material->mat;
    }
    mat4 world = scope_matrix(s);
    // A leaf's record here and in the Model (one per material part of an asset).
    const std::uint64_t record = sizeof(LeafOut) + sizeof(Leaf);
    if (!count_model_bytes(record, at)) return;
    if (s.geom && s.geom->asset) {
        if (!count_triangles(s.geom->asset->mesh.indices.size() / 3, at)) return;
        if (!count_model_bytes(record * (std::max<std::size_t>(1, s.geom->asset->parts.size()) - 1), at)) return;
        leaf.asset = s.geom->asset;
        leaf.asset_path = s.geom->asset_path;
        leaf.transform = glm::mat4(world * s.geom->asset_xform);
        // One leaf per material part; parts without a material of their own
        // take the shape's.
        const auto& parts = s.geom->asset->parts;
        const std::size_t n = std::max<std::size_t>(1, std::min<std::size_t>(parts.size(), 65535));
        leaf.parts = std::uint16_t(n);
        for (std::size_t k = 0; k + 1 < n; ++k) {
            LeafOut p = leaf;
            p.part = std::uint16_t(k);
            if (parts[k].has_material && !s.geom->default_materials) p.material = &parts[k].material;
            out_.leaves.push_back(std::move(p));
        }
        leaf.part = std::uint16_t(n - 1);
        if (n - 1 < parts.size() && parts[n - 1].has_material && !s.geom->default_materials)
            leaf.material = &parts[n - 1].material;
    } else if (s.geom && !s.geom->poly.faces.empty()) {
        TriMesh m;
        std::vector<vec3> verts;
        std::vector<std::uint32_t> idx;
        // UV set 0 becomes the mesh's texture coordinates (TEXCOORD_0), in
        // the meshes' convention (v down); a face without it gets (0, 0).
        bool uvs = false;
        for (const Face& face : s.geom->poly.faces) uvs = uvs || geometry::has_uv_set(face, 0);
        // setNormals / softenNormals: corner normals averaged across soft
        // edges; otherwise (and at hard edges) each face is flat.
        std::vector<std::vector<vec3>> smooth;
        if (s.soften_angle > 0.0f) smooth = geometry::smooth_corner_normals(s.geom->poly, double(s.soften_angle));
        for (std::size_t fi = 0; fi < s.geom->poly.faces.size(); ++fi) {
            const Face& face = s.geom->poly.faces[fi];
            verts.clear();
            idx.clear();
            geometry::triangulate(face, verts, idx);
            if (idx.empty()) continue;
            ++m.polygons;  // (the stats count faces as generated)
            vec3 n = glm::normalize(s.rot * geometry::normal(face.outer));
            if (!std::isfinite(n.x)) n = vec3(0, 1, 0);
            std::uint32_t base = std::uint32_t(m.positions.size());
            const bool soft = !smooth.empty() && smooth[fi].size() == verts.size();
            for (std::size_t k = 0; k < verts.size(); ++k) {
                m.positions.emplace_back(glm::vec3(s.origin + s.rot * verts[k]));
                if (soft && smooth[fi][k] != vec3(0.0)) m.normals.emplace_back(glm::vec3(s.rot * smooth[fi][k]));
                else m.normals.emplace_back(glm::vec3(n));
            }
            if (uvs) {
                // triangulate's vertices are the face's, outer loop then holes.
                if (geometry::has_uv_set(face, 0) && face.uvs[0].size() == verts.size())
                    for (const vec2& t : face.uvs[0]) m.uvs.emplace_back(float(t.x), float(1.0 - t.y));
                else
                    m.uvs.resize(m.positions.size(), glm::vec2(0.0f));
            }
            for (std::uint32_t i : idx) m.indices.push_back(base + i);
        }
        if (!m.indices.empty()) {
            if (!count_triangles(m.indices.size() / 3, at)) return;
            if (!count_model_bytes(sizeof(TriMesh) + m.positions.size() * (sizeof(m.positions[0]) + sizeof(m.normals[0])) +
                                       m.uvs.size() * sizeof(glm::vec2) + m.indices.size() * sizeof(m.indices[0]),
                                   at))
                return;
            leaf.own_mesh = int(out_.meshes.size());
            out_.meshes.push_back(std::move(m));
        }
    }
    out_.leaves.push_back(std::move(leaf));
}

}  // namespace proclod::interp

namespace proclod {

using namespace interp;

// Every Focus whose selection is a string literal, parsed once (errors
// reported once, at the literal) and bound to the program's tag names.
static void collect_focus(const ast::Seq& seq, std::vector<const ast::Stmt*>& out);
static void collect_focus_parts(const std::vector<ast::Part>& parts, std::vector<const ast::Stmt*>& out) {
    for (const ast::Part& part : parts) {
        collect_focus(part.seq, out);
        collect_focus_parts(part.parts, out);
    }
}
static void collect_focus(const ast::Seq& seq, std::vector<const ast::Stmt*>& out) {
    for (const ast::Stmt& st : seq) {
        if (st.kind == ast::StmtKind::Call && st.res_kind == ast::CallKind::Operation &&
            builtins::op_info(st.res_index).op == builtins::Op::Focus)
            out.push_back(&st);
        collect_focus(st.body, out);
        for (const ast::Branch& b : st.branches) collect_focus(b.seq, out);
        collect_focus_parts(st.parts, out);
    }
}

static void compile_focus_selections(const Program& program, std::unordered_map<const ast::Stmt*, TagExpr>& out,
                                     Diagnostics& diags) {
    std::vector<const ast::Stmt*> stmts;
    for (const RuleInfo& r : program.rules) collect_focus(r.rule->body, stmts);
    for (const ast::Stmt* st : stmts) {
        if (st->args.size() != 2 || st->args[0]->kind != ast::ExprKind::String) continue;
        std::string error;
        std::size_t at = 0;
        auto e = TagExpr::parse(st->args[0]->text, error, at);
        if (!e) {
            SourceLoc loc = st->args[0]->loc;
            loc.column += int(at) + 1;  // past the opening quote
            diags.error(loc, "Focus selection: " + error);
            continue;
        }
        e->bind([&](std::string_view n) { return std::int64_t(program.find_name(std::string(n))); });
        out.emplace(st, std::move(*e));
    }
}

// Whether an expression, statement sequence or block reads component tags.
static bool reads_tags(const ast::Expr& e) {
    if (e.kind == ast::ExprKind::Call && e.res_kind == ast::RefKind::Builtin &&
        (e.text == "isTagged" || e.text == "geometry.hasTags" || e.text == "geometry.tags"))
        return true;
    // comp(e)'s roof-edge selectors tell the roof surface by "roof.bottom".
    // (a keyword, not a parameter or attribute of that name)
    if (e.kind == ast::ExprKind::Ident && e.res_kind == ast::RefKind::Unresolved &&
        (e.text == "eave" || e.text == "hip" || e.text == "valley" || e.text == "ridge"))
        return true;
    for (const auto& k : e.kids)
        if (k && reads_tags(*k)) return true;
    return false;
}
static bool reads_tags(const ast::Seq& seq);
static bool reads_tags(const std::vector<ast::Part>& parts) {
    for (const ast::Part& p : parts)
        if ((p.key && reads_tags(*p.key)) || (p.depth && reads_tags(*p.depth)) || reads_tags(p.seq) ||
            reads_tags(p.parts))
            return true;
    return false;
}
static bool reads_tags(const ast::Seq& seq) {
    for (const ast::Stmt& st : seq) {
        for (const auto& a : st.args)
            if (a && reads_tags(*a)) return true;
        for (const auto& [name, a] : st.import_args)
            if (a && reads_tags(*a)) return true;
        for (const ast::Branch& b : st.branches)
            if ((b.cond && reads_tags(*b.cond)) || reads_tags(b.seq)) return true;
        if (reads_tags(st.body) || reads_tags(st.parts)) return true;
    }
    return false;
}
static bool program_reads_tags(const Program& program) {
    for (const RuleInfo& r : program.rules)
        if (r.rule && reads_tags(r.rule->body)) return true;
    for (const auto& fn : program.functions)
        if (fn.fn && fn.fn->body && reads_tags(*fn.fn->body)) return true;
    for (const auto& a : program.attrs)
        if (a.value && reads_tags(*a.value)) return true;
    return false;
}

// The value of an attribute given as text, typed by its declaration.
static Value attr_text_value(const AttrText& t) {
    switch (t.type) {
    case AttrType::Number: return Value(t.number);
    case AttrType::Bool: return Value(t.boolean);
    default: return Value(t.text);
    }
}

Model derive(const Program& program, const std::vector<Lot>& lots, const DeriveOptions& options,
             Diagnostics& diags) {
    auto t0 = std::chrono::steady_clock::now();
    std::string root = options.asset_root.empty()
                           ? std::filesystem::path(program.main_path).parent_path().string()
                           : options.asset_root;
    std::vector<std::string> roots{std::filesystem::path(program.main_path).parent_path().string(), root};
    roots.insert(roots.end(), options.allowed_roots.begin(), options.allowed_roots.end());
    AssetLibrary assets(root, roots);  // (copies the roots: they go on into Shared::file_roots)
    assets.set_limits(options.limits.max_asset_bytes, options.limits.max_asset_vertices);
    Shared shared{program, options, diags, assets, {}, {}, {}, {}, {}, {}, {}, {}, {}, roots};
    shared.attr_overrides.resize(program.attrs.size());
    shared.attr_overridden.assign(program.attrs.size(), false);
    for (const auto& [name, text] : options.attrs) {
        int id = program.find_attr(name);
        if (id < 0) {
            diags.error(SourceLoc{intern_path(program.main_path), 0, 0},
                        "--attr " + name + ": no attribute '" + name + "' in the rules");
            continue;
        }
        if (program.attrs[id].is_const)
            diags.warning(program.attrs[id].attr->loc, "--attr " + name + " overrides a const");
        AttrText value;
        std::string why;
        if (!parse_attr_text(text, declared_attr_type(program, id), value, why)) {
            diags.error(SourceLoc{intern_path(program.main_path), 0, 0},
                        "--attr " + name + ": attribute '" + name + "' " + why);
            continue;
        }
        shared.attr_overrides[id] = attr_text_value(value);
        shared.attr_overridden[id] = true;
    }

    compile_focus_selections(program, shared.focus_exprs, diags);
    shared.reads_tags = program_reads_tags(program);
    int default_start = program.start_rule(options.start_rule, diags);
    std::vector<LotResult> results(lots.size());
    auto derive_lot = [&](std::size_t i) {
        const Lot& lot = lots[i];
        int start = default_start;
        if (!lot.start_rule.empty()) {
            start = program.find_rule(lot.start_rule, 0);
            if (start < 0)
                diags.error(SourceLoc{intern_path(lot.name), 0, 0},
                            "start rule '" + lot.start_rule + "' is not defined");
        }
        std::uint64_t seed = mix(options.seed * 0x2545F4914F6CDD1Dull + 1, i + 1);
        Deriver d(shared, lot, seed, results[i]);
        d.run(start);
    };
    // Lots derive on threads of our own, whose stacks are sized for
    // max_depth nested rule applications (the interpreter recurses; the
    // caller's and TBB's threads have a few MiB), taking lots in turn.
    if (!lots.empty()) {
        const int wanted = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
        const int workers = int(std::min<std::size_t>(lots.size(), std::size_t(std::max(wanted, 1))));
        std::atomic<std::size_t> next{0};
        run_on_big_stacks(workers, derivation_stack_bytes(options.limits.max_depth), [&] {
            for (std::size_t i; (i = next.fetch_add(1)) < lots.size();) derive_lot(i);
        });
    }

    // Merge in lot order: asset meshes once, materials and tag sets deduplicated.
    Model model;
    model.names = program.names;
    std::map<std::pair<const Asset*, int>, int> asset_mesh;
    std::map<std::string, int> asset_index;
    std::unordered_set<std::string> asset_file_seen;  // Model::asset_files, each once
    std::map<std::vector<std::uint32_t>, std::uint32_t> tag_ids;
    // Materials ordered by every field, compared in place: a leaf's lookup
    // copies nothing (a city has a million leaves and a few materials).
    struct MaterialLess {
        static auto fields(const Material& m) {
            return std::tie(m.color.r, m.color.g, m.color.b, m.color.a, m.metallic, m.roughness, m.alpha_mask,
                            m.emissive.r, m.emissive.g, m.emissive.b, m.texture, m.texture_file, m.name, m.normal_file,
                            m.emissive_file, m.occlusion_file, m.metallic_file, m.roughness_file, m.opacity_file,
                            m.alpha_cutoff, m.transforms);
        }
        bool operator()(const Material& a, const Material& b) const {
            if (fields(a) != fields(b)) return fields(a) < fields(b);
            return std::less<const std::string*>()(a.texture_image.get(), b.texture_image.get());
        }
    };
    std::map<Material, std::uint32_t, MaterialLess> material_ids;
    auto material_id = [&](const Material& m) {
        auto it = material_ids.find(m);
        if (it != material_ids.end()) return it->second;
        const auto id = std::uint32_t(model.materials.size());
        material_ids.emplace(m, id);
        model.materials.push_back(m);
        return id;
    };
    // Leaves point at their shape's material, which many share: each
    // material object is looked up once (the results outlive this loop).
    std::unordered_map<const Material*, std::uint32_t> material_of_object;
    static const Material kDefault;
    auto leaf_material = [&](const Material* m) {
        if (!m) m = &kDefault;
        auto it = material_of_object.find(m);
        if (it != material_of_object.end()) return it->second;
        const std::uint32_t id = material_id(*m);
        material_of_object.emplace(m, id);
        return id;
    };
    for (std::size_t lot = 0; lot < results.size(); ++lot) {
        LotResult& r = results[lot];
        model.stats.shapes += r.shapes;
        for (const auto& [key, stats] : r.reports) model.stats.reports[key].merge(stats);
        for (PrintRecord& p : r.prints) model.stats.prints.push_back(std::move(p));
        std::unordered_map<std::uint32_t, std::uint32_t> local_ids;  // handle -> model set
        const auto local_tags = [&](std::uint32_t handle) {
            auto known = local_ids.find(handle);
            if (known != local_ids.end()) return known->second;
            std::vector<std::uint32_t> set = r.tag_table.elements(handle);
            auto [it, inserted] = tag_ids.emplace(set, std::uint32_t(model.tag_sets.size()));
            if (inserted) model.tag_sets.push_back(std::move(set));
            local_ids.emplace(handle, it->second);
            return it->second;
        };
        const std::int32_t group_base = std::int32_t(model.lod_groups.size());
        for (LodGroup g : r.groups) {
            g.tags = local_tags(g.tags);
            model.lod_groups.push_back(g);
        }
        for (const FocusHit& h : r.focus_hits) model.focus_hits.push_back(h);
        int mesh_base = int(model.meshes.size());
        for (TriMesh& m : r.meshes) model.meshes.push_back(std::move(m));
        model.mesh_keys.resize(model.meshes.size(), 0);
        for (LeafOut& l : r.leaves) {
            Leaf leaf;
            leaf.lot = std::uint32_t(lot);
            leaf.rule = l.symbol;
            leaf.tags = local_tags(l.tags);
            leaf.material = leaf_material(l.material);
            leaf.keep = l.keep;
            leaf.transform = l.transform;
            if (l.lod_group >= 0) leaf.lod_group = group_base + l.lod_group;
            if (l.asset) {
                auto [it, inserted] = asset_mesh.emplace(std::make_pair(l.asset.get(), int(l.part)), int(model.meshes.size()));
                if (inserted) {
                    const auto& parts = l.asset->parts;
                    model.meshes.push_back(l.part < parts.size() ? parts[l.part].mesh : l.asset->mesh);
                    // Part 0 of a single-part asset is keyed by the asset's hash alone.
                    model.mesh_keys.push_back(std::max<std::uint64_t>(
                        1, l.asset->hash ^ (std::uint64_t(l.part) * 0x9E3779B97F4A7C15ull)));
                }
                leaf.mesh = it->second;
                leaf.part = l.part;
                leaf.parts = l.parts;
                auto [ai, ains] = asset_index.emplace(l.asset_path, int(model.assets.size()));
                if (ains) {
                    model.assets.push_back(l.asset_path);
                    model.asset_hashes.push_back(l.asset->hash);
                    for (const std::string& f : l.asset->files)
                        if (asset_file_seen.insert(f).second) model.asset_files.push_back(f);
                }
                leaf.asset = ai->second;
            } else if (l.own_mesh >= 0) {
                leaf.mesh = mesh_base + l.own_mesh;
            }
            model.leaves.push_back(leaf);
        }
        r = LotResult{};
    }
    model.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return model;
}

}  // namespace proclod

namespace proclod {

Model derive(const Rules& rules, const std::vector<Lot>& lots, const DeriveOptions& options, Diagnostics& diags) {
    assert(rules.valid() && "derive() of rules that did not load");
    if (!rules.valid()) {
        diags.error(SourceLoc{intern_path(rules.path()), 0, 0}, "the rules did not load; nothing derived");
        return {};
    }
    return derive(rules.program(), lots, options, diags);
}

}  // namespace proclod
