// The interpreter's private types: shapes, geometry, and the per-lot Deriver.
#pragma once

#include "assets/assets.hpp"
#include "core/id_sets.hpp"
#include "resolve/builtins.hpp"
#include "grammar/ast.hpp"
#include "interp/derive.hpp"
#include "resolve/program.hpp"
#include "grammar/tag_expr.hpp"
#include "interp/value.hpp"

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <unordered_map>
#include <vector>

namespace proclod::interp {

/// The largest magnitude of a coordinate, scope size or offset a shape may
/// have, in metres: beyond it (or NaN, or infinite) the model's 32-bit
/// coordinates, the normals made from them and the 2D booleans' integer
/// coordinates would overflow. A shape past it is an error at the operation
/// that made it (Deriver::shape_finite).
constexpr double kMaxCoordinate = 1e12;

/// Shape geometry in the shape's scope frame: polygons, or an inserted asset
/// placed by `asset_xform` (asset coordinates -> scope frame).
struct Geometry {
    PolyMesh poly;
    std::shared_ptr<const Asset> asset;
    std::string asset_path;  ///< as written in the rules
    mat4 asset_xform{1.0};
    bool lod = false;  ///< inserted by InsertLoD: its level is picked per frame
    /// What made each face of `poly`, for comp's inside / border selectors:
    /// empty (the usual case: no face is marked), or one entry per face,
    /// FaceClass values. offset sets it; operations that keep faces in place
    /// keep it (transformed copies), others drop it.
    std::vector<std::uint8_t> face_class;

    /// The values of face_class.
    enum FaceClass : std::uint8_t { kNoClass = 0, kInside = 1, kBorder = 2 };

    bool empty() const { return !asset && poly.faces.empty(); }
};
using GeometryPtr = std::shared_ptr<const Geometry>;

struct MaterialState {
    Material mat;  ///< mat.color: the colour below, linear (set it with set_color)
    std::string name;
    /// The colour as the rules set it (sRGB, 0..1): what material.color.r,
    /// .g, .b and .rgb read back, as in CityEngine.
    glm::dvec3 srgb{1.0};

    /// Sets the colour (sRGB components as written in the rules) and its
    /// linear form in mat.color; alpha is left alone.
    void set_color(const glm::dvec3& c) {
        srgb = c;
        for (int k = 0; k < 3; ++k) mat.color[k] = srgb_to_linear(float(c[k]));
    }
};

/// Attribute values set with set(attr, value) for a shape and its descendants.
using AttrOverrides = std::vector<std::pair<int, Value>>;

struct Shape {
    // Scope: origin and axes in world space, size along the axes.
    vec3 origin{0.0};
    mat3 rot{1.0};   ///< columns: scope x, y, z axes (unit, orthonormal)
    vec3 size{0.0};
    // The scope when the current rule started (center() centers within it).
    vec3 prev_origin{0.0};
    mat3 prev_rot{1.0};
    vec3 prev_size{0.0};
    GeometryPtr geom;
    std::shared_ptr<const MaterialState> material;
    std::shared_ptr<const AttrOverrides> overrides;
    std::uint32_t tags = 0;    ///< tag set id in the Deriver's table
    std::uint32_t symbol = 0;  ///< name id of the shape symbol (rule) that made it
    int split_index = 0, split_total = 1, comp_index = 0, comp_total = 1;
    std::string comp_sel;
    std::uint64_t rng = 0;
    std::uint64_t children = 0;  ///< number of children spawned (seeds them)
    float keep = -1.0f;          ///< LoD keep factor set by ConditionalLoD
    std::int32_t lod_group = -1; ///< LotResult::groups index set by ConditionalLoD
};

/// The rule parameters of the rule or function being evaluated.
struct Frame {
    const Value* args = nullptr;
    int count = 0;
};

/// A leaf product before merging into the Model.
struct LeafOut {
    std::uint32_t symbol = 0;
    std::uint32_t tags = 0;
    int own_mesh = -1;  ///< index into LotResult::meshes
    std::shared_ptr<const Asset> asset;
    std::string asset_path;  ///< as written in the rules
    glm::mat4 transform{1.0f};
    Material material;
    float keep = -1.0f;
    std::int32_t lod_group = -1;  ///< LotResult::groups index for InsertLoD products
    std::uint16_t part = 0, parts = 1;  ///< material part of the asset
};

struct LotResult {
    std::vector<LeafOut> leaves;
    std::vector<LodGroup> groups;    ///< tags are local tag-set ids until merged
    std::vector<FocusHit> focus_hits;
    std::vector<TriMesh> meshes;
    /// Local tag sets: a shape's tags are a handle here. Sets share their
    /// storage (a chain of n rule applications costs O(n log n), not O(n^2));
    /// the merge materializes only the sets that leaves and groups hold.
    IdSets tag_table;
    std::uint64_t shapes = 0;
};

struct Shared {
    const Program& program;
    const DeriveOptions& options;
    Diagnostics& diags;
    AssetLibrary& assets;
    std::vector<Value> attr_overrides;   ///< from --attr, per attribute id (if set)
    std::vector<bool> attr_overridden;
    std::atomic<std::uint64_t> shapes{0};
    std::atomic<bool> shape_limit_hit{false};
    std::atomic<std::uint64_t> triangles{0};
    std::atomic<bool> triangle_limit_hit{false};
    std::atomic<std::uint64_t> model_bytes{0};
    std::atomic<bool> model_bytes_limit_hit{false};
    /// Focus selections written as string literals, parsed once and bound.
    std::unordered_map<const ast::Stmt*, TagExpr> focus_exprs;
    /// The folders every file a rule names (assets, and the files of
    /// fileExists, imageInfo, readTextFile ...) must lie in (path_within).
    std::vector<std::string> file_roots;
};

class Deriver {
public:
    Deriver(Shared& shared, const Lot& lot, std::uint64_t seed, LotResult& out);
    void run(int start_rule);

    // ---- evaluation (eval.cpp) ----
    Value eval(const ast::Expr& e, Shape& s, const Frame& f);
    double eval_float(const ast::Expr& e, Shape& s, const Frame& f) { return eval(e, s, f).as_float(); }
    Value attr_value(int id, Shape& s);
    double rand01(Shape& s);

    // ---- sequences and rules (deriver.cpp) ----
    /// Runs `seq` on `cur`; returns true when it produced successors (so
    /// `cur` is not a leaf) or deleted the shape.
    bool run_seq(const ast::Seq& seq, Shape& cur, const Frame& f, int depth);
    void apply_rule(int rule, Shape& s, std::vector<Value> args, int depth, SourceLoc call);
    /// A child of `parent` for a successor (copies the state, new seed).
    Shape child_of(Shape& parent);
    /// `at`: the rule application or successor that made the leaf.
    void emit_leaf(const Shape& s, const SourceLoc& at);
    bool count_triangles(std::uint64_t n, const SourceLoc& at);
    /// Adds `n` bytes to the model's size (Limits::max_model_bytes); false
    /// (with one error for the run, stopping every lot) past the limit.
    bool count_model_bytes(std::uint64_t n, const SourceLoc& at);
    /// False (with an error, stopping the lot) when a shape of `vertices`
    /// would pass --max-shape-vertices; `what` names the operation.
    bool shape_vertices_ok(std::uint64_t vertices, const SourceLoc& at, const char* what);
    bool count_shape(const SourceLoc& loc, const std::string& rule);
    /// False (with an error at `at`, stopping the lot) when a number of the
    /// shape's scope or, if `geometry`, of its geometry is NaN, infinite or
    /// beyond ±kMaxCoordinate. `who` and `verb` start the message ("extrude"
    /// "makes"), built only when there is one to report.
    bool shape_finite(const Shape& s, const SourceLoc& at, const std::string& who, const char* verb,
                      bool geometry = true);
    /// Runs `seq` (a part of operation `op`) on `c`, a shape the operation
    /// made, once shape_finite accepts it: every shape an operation makes
    /// passes here or the check after exec_op in run_seq.
    void run_part(const ast::Stmt& op, const ast::Seq& seq, Shape& c, const Frame& f, int depth);

    // ---- operations (ops.cpp dispatches to the handlers of ops_*.cpp) ----
    bool exec_op(const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

    /// alias(attr = value, ...).Rule: the values as overrides on the child.
    void set_import_attrs(const ast::Stmt& st, Shape& child, Shape& cur, const Frame& f);
    /// A new LoD group from the shape's current scope; returns its index.
    std::int32_t add_lod_group(const Shape& s);

    // ---- limits (deriver.cpp) ----
    /// Whether the derivation thread's stack is nearly used up; the first time,
    /// reports it at `loc` (a rule call if `rule`, else an expression) and stops the lot.
    bool stack_exhausted(const SourceLoc& loc, bool rule);
    /// Whether a string value of `size` bytes is within --max-string-length;
    /// if not, reports it at `loc` and stops the lot.
    bool string_fits(std::size_t size, const SourceLoc& loc);
    /// The same for an array value of `size` elements (--max-array-size).
    bool array_fits(std::size_t size, const SourceLoc& loc);

    std::uint32_t add_tag(std::uint32_t set, std::uint32_t tag);
    /// The sorted tag ids of a tag-set handle.
    std::vector<std::uint32_t> tag_set(std::uint32_t id) const { return out_.tag_table.elements(id); }

    Shared& shared_;
    const Lot& lot_;
    LotResult& out_;
    Shape initial_;
    std::vector<Value> attr_cache_;
    std::vector<unsigned char> attr_state_;  ///< 0 unset, 1 evaluating, 2 done
    std::uint32_t current_rule_ = 0;  ///< for diagnostics
    int call_depth_ = 0;
    bool aborted_ = false;
    std::uint64_t eval_steps_ = 0;     ///< expression nodes evaluated for this lot
    std::uintptr_t stack_floor_ = 0;   ///< frames below this address are refused (0: unknown)
    std::size_t stack_bytes_ = 0;      ///< size of the thread's stack (for messages)
};

// Geometry helpers shared by the operations (geom_ops.cpp).
/// Re-expresses the shape in a new frame whose axes are the columns of
/// `axes` (in the current scope frame), fitting the scope to the geometry.
void realign_scope(Shape& s, const mat3& axes);
/// Fits the scope to the geometry's bounding box without rotating it.
void fit_scope_to_geometry(Shape& s);
Box3 geometry_bounds(const Geometry& g);
/// The polygons of the geometry (an asset's triangles as faces), in the scope frame.
PolyMesh geometry_faces(const Geometry& g);
GeometryPtr make_poly(PolyMesh m);
/// Local-to-world transform of the shape's scope.
mat4 scope_matrix(const Shape& s);
/// Applies an affine map (scope frame -> scope frame) to the geometry.
void transform_geometry(Shape& s, const mat4& m);

}  // namespace proclod::interp
