// The interpreter's private types: shapes, geometry, and the per-lot Deriver.
#pragma once

#include "assets/assets.hpp"
#include "geometry/uv.hpp"
#include "core/id_sets.hpp"
#include "resolve/builtins.hpp"
#include "grammar/ast.hpp"
#include "interp/derive.hpp"
#include "resolve/program.hpp"
#include "grammar/tag_expr.hpp"
#include "interp/value.hpp"

#include <glm/gtc/quaternion.hpp>


#include <array>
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

/// The semantic component tag CGA gives a face an operation made
/// (extrude's "extrude.top", a roof's "roof.side" ...; face_tag_name gives
/// the name Geometry::face_tags holds).
enum class FaceTag : std::uint8_t {
    None,
    ExtrudeBottom, ExtrudeSideOuter, ExtrudeSideInner, ExtrudeTop,
    TaperBottom, TaperSide,
    RoofBottom,     ///< the face the roof stands on, turned over
    RoofTop,        ///< a roof plane
    RoofSide,       ///< roofGable's gable end (pediment)
    RoofSideOuter,  ///< roofShed's and roofRidge's walls on the outer loop
    RoofSideInner,  ///< ... and on a hole
    EnvelopeBottom, EnvelopeSideBase, EnvelopeSideSlope, EnvelopeSideInner, EnvelopeTop,
};
/// The tag's CGA name ("extrude.side.outer"), or "" for None.
const char* face_tag_name(FaceTag tag);

/// The class of a roof edge, for comp(e)'s selectors eave, hip, valley and
/// ridge (classified over the roof planes, FaceTag::RoofTop, only):
/// Eave: a horizontal border edge of the roof planes at the bottom of its
/// plane; Valley: an edge two roof planes share where they form a concavity;
/// Hip: any other shared edge with an end on an eave edge; Ridge: the other
/// shared edges. Border edges that are not eaves (a gable's rake, a shed's
/// sides) and the edges of non-roof faces are None, unless the same edge is
/// an eave of a roof plane (the bottom face shares the eaves when there is
/// no overhang).
enum class EdgeClass : std::uint8_t { None, Eave, Hip, Valley, Ridge };

/// Shape geometry in the shape's scope frame: polygons, or an inserted asset
/// placed by `asset_xform` (asset coordinates -> scope frame).
struct Geometry {
    PolyMesh poly;
    std::shared_ptr<const Asset> asset;
    std::string asset_path;  ///< as written in the rules
    mat4 asset_xform{1.0};
    bool lod = false;  ///< inserted by InsertLoD: its level is picked per frame
    /// resetMaterial(geometry | all): the asset's own materials are dropped
    /// (its parts take the shape's material, as parts without one do).
    bool default_materials = false;
    /// inside/border of a face as the making operation decides it.
    enum class FaceClass : std::uint8_t { Unknown, Inside, Border };
    /// Per-face labels for comp's selectors, set by the operations that know
    /// them. Each list is empty or has one entry per face of `poly`, in its
    /// order; transforms keep them (sharing one Labels), an operation that
    /// makes new faces sets its own or leaves them empty.
    struct Labels {
        /// offset: its offset polygons Inside, its border faces Border (also
        /// where a positive distance makes them overlap); convexify's pieces,
        /// rectify and reduceGeometry keep their face's. Unknown (or empty):
        /// comp decides by topology (a border face has an edge no other face
        /// shares).
        std::vector<FaceClass> face_class;
        /// Component tags (CityEngine's auto-tags such as "roof.bottom",
        /// "roof.side", "extrude.top", named by face_tag_name where extrude,
        /// taper, envelope and the roofs set them): comp's isTagged(query)
        /// selects by them; roof-edge classification leaves out "roof.bottom".
        std::vector<std::vector<std::string>> face_tags;
        /// Roof-edge class of each edge (edge k of the outer loop runs from
        /// outer[k] to outer[k + 1], then each hole's edges alike), set by
        /// the roofs for comp(e)'s eave/hip/valley/ridge selectors; empty:
        /// comp classifies the edges geometrically.
        std::vector<std::vector<EdgeClass>> edge_class;
        /// Component tags of the edges, indexed as edge_class (per face,
        /// its outer loop's edges then each hole's): tag(name, edges) and
        /// the setbacks' auto-tags ("setback.front", ...); comp(e)'s
        /// isTagged and geometry.hasTags(q, edges) read them. Empty: none.
        std::vector<std::vector<std::vector<std::string>>> edge_tags;
        /// Per face: for an edge (a face of 2 points) that comp(e) or
        /// comp(fe) made, the direction extrude takes it along by default,
        /// unit, in the scope frame (comp(e): the mean of its faces'
        /// normals; comp(fe): out of its face, in the face's plane); empty:
        /// none (transforms turn them with the geometry).
        std::vector<vec3> edge_normal;
    };
    /// Null (most geometry: no labels, no cost) or the faces' labels.
    std::shared_ptr<const Labels> labels;

    const std::vector<FaceClass>& face_class() const { return labels ? labels->face_class : no_labels().face_class; }
    const std::vector<std::vector<std::string>>& face_tags() const {
        return labels ? labels->face_tags : no_labels().face_tags;
    }
    const std::vector<std::vector<EdgeClass>>& edge_class() const {
        return labels ? labels->edge_class : no_labels().edge_class;
    }
    const std::vector<std::vector<std::vector<std::string>>>& edge_tags() const {
        return labels ? labels->edge_tags : no_labels().edge_tags;
    }
    /// The labels to change: this geometry's own (copied first when shared).
    Labels& edit_labels() {
        if (!labels || labels.use_count() > 1) labels = std::make_shared<Labels>(labels ? *labels : Labels{});
        return const_cast<Labels&>(*labels);  // made here, never const
    }
    static const Labels& no_labels() {
        static const Labels none;
        return none;
    }

    bool empty() const { return !asset && poly.faces.empty(); }
};
using GeometryPtr = std::shared_ptr<const Geometry>;

/// Where a comp(f) ':' component's trim planes come from: the geometry the
/// comp split (its faces give the shared edges) and its frame. The planes are
/// built when an operation applies them (ops_trim.cpp), so shapes that never
/// insert or trim pay one shared pointer.
struct TrimPlane {
    vec3 point{0.0};   ///< world
    vec3 normal{0.0};  ///< world, unit: geometry with dot(normal, p - point) < 0 is cut away
    bool horizontal = false;  ///< its edge is within 40 degrees of the xz-plane of the component's pivot
};
struct TrimSource {
    GeometryPtr geom;          ///< the split shape's geometry, in its scope frame
    mat4 to_world{1.0};        ///< that scope frame -> world
    /// The pivot whose xz-plane classifies the planes: each face's own
    /// (x along its first edge, z its normal: comp's zUp) when `per_face`,
    /// else the split shape's (noAlign keeps the pivot), whose y is `up` (world).
    bool per_face = true;
    vec3 up{0.0, 1.0, 0.0};
    /// The planes of each face, built on first use (trim_planes_of, ops_trim.cpp;
    /// a lot is derived on one thread, so the cache needs no lock).
    mutable std::vector<std::vector<TrimPlane>> planes;
    mutable bool built = false;
};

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

/// A colour a shape's material was given (color(), ops_material.cpp), kept
/// so that the next shape giving the same material the same colour shares
/// the result instead of copying it: a facade's thousand walls coloured
/// alike hold one material, not a thousand.
struct ColorMemo {
    std::shared_ptr<const MaterialState> base;  ///< the material coloured (null: the default)
    glm::dvec3 srgb{0.0};
    float alpha = 1.0f;
    bool sets_alpha = false;
    std::shared_ptr<const MaterialState> result;
};

/// The texture projections of setupProjection, one per UV set: the world
/// position -> uv map that projectUV bakes into the faces (null when that
/// set was never set up).
struct Projections {
    std::array<std::optional<geometry::AffineUV>, kUVSets> sets;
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
    // The pivot (CGA's pivot; scope.t and scope.r are relative to it): its
    // origin and axes in world space, 56 bytes copied with the shape. It
    // starts as the object frame (object_frame); setPivot, comp and the
    // alignScopeTo* operations move it (set_pivot), nothing else does.
    vec3 pivot_origin{0.0};
    glm::dquat pivot_rot{1.0, 0.0, 0.0, 0.0};
    GeometryPtr geom;
    std::shared_ptr<const MaterialState> material;
    std::shared_ptr<const AttrOverrides> overrides;
    /// setupProjection's state; null on shapes that never set one up.
    std::shared_ptr<const Projections> projections;
    std::uint32_t tags = 0;    ///< tag set id in the Deriver's table
    std::uint32_t symbol = 0;  ///< name id of the shape symbol (rule) that made it
    int split_index = 0, split_total = 1, comp_index = 0, comp_total = 1;
    std::string comp_sel;
    /// Trim planes: the comp(f) that made this shape (or an ancestor) and
    /// the face it took (-1: none); trim.horizontal / trim.vertical switch
    /// the two classes (CityEngine's defaults: off, on).
    std::shared_ptr<const TrimSource> trim_source;
    int trim_face = -1;
    bool trim_horizontal = false, trim_vertical = true;
    std::uint64_t rng = 0;
    std::uint64_t children = 0;  ///< number of children spawned (seeds them)
    float keep = -1.0f;          ///< LoD keep factor set by ConditionalLoD
    std::int32_t lod_group = -1; ///< LotResult::groups index set by ConditionalLoD
    /// setNormals / softenNormals: the angle in degrees below which faces
    /// that meet at an edge are shaded smooth across it (180: soft, 30:
    /// auto); 0 (hard, conform) or never set: each face flat, as the leaf
    /// writes it without any cost (emit_leaf).
    float soften_angle = 0.0f;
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
    /// The leaf's material (null: the default), not copied: the shape's
    /// (kept alive by material_state) or its asset part's (kept alive by asset).
    const Material* material = nullptr;
    std::shared_ptr<const MaterialState> material_state;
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
    std::map<std::string, ReportStats> reports;  ///< report(key, value) of this lot
    std::vector<PrintRecord> prints;             ///< print(value) of this lot, in derivation order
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
    /// Whether the rules read component tags anywhere (isTagged,
    /// geometry.hasTags, geometry.tags, comp(e)'s roof-edge selectors): only
    /// then do split, extrude, the roofs and the polygon operations carry
    /// the tags of their faces to the faces they make (inherit_face_tags),
    /// so rules that never read them pay nothing for it.
    bool reads_tags = false;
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
    /// The object frame (initialShape.origin) in world space: see object_frame.
    vec3 object_origin_{0.0};
    mat3 object_rot_{1.0};
    std::vector<Value> attr_cache_;
    std::vector<unsigned char> attr_state_;  ///< 0 unset, 1 evaluating, 2 done
    std::uint32_t current_rule_ = 0;  ///< for diagnostics
    int call_depth_ = 0;
    bool aborted_ = false;
    /// While modify runs a component's operations: the leaves they end in are
    /// collected here (for the recomposition) instead of going to the model.
    std::vector<Shape>* capture_ = nullptr;
    std::array<ColorMemo, 8> color_memo_{};  ///< the last colours set (ops_material.cpp)
    std::uint8_t color_memo_next_ = 0;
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
/// Scope axes (columns, in the current scope frame) with y along `y` (unit)
/// and x the current scope x projected onto the plane across y, as CGA's
/// extrude, taper and roofs set the scope (the current z, then y, when x
/// is along y); z = x cross y.
mat3 axes_keeping_x(const vec3& y);
Box3 geometry_bounds(const Geometry& g);
/// The polygons of the geometry (an asset's triangles as faces), in the scope frame.
PolyMesh geometry_faces(const Geometry& g);
GeometryPtr make_poly(PolyMesh m);
/// Local-to-world transform of the shape's scope.
mat4 scope_matrix(const Shape& s);
/// The axes of the shape's pivot in world space (columns: x, y, z).
inline mat3 pivot_axes(const Shape& s) { return glm::mat3_cast(s.pivot_rot); }
/// Puts the shape's pivot at `origin` with axes `axes` (world space; the
/// columns orthonormal and right-handed). The scope does not move; scope.t
/// and scope.r are read relative to the new pivot. (comp puts it at the
/// component's first vertex with the component scope's axes.)
void set_pivot(Shape& s, const vec3& origin, const mat3& axes);
/// The object frame of a shape: object coordinates -> world (a rigid map).
/// It is CGA's initialShape.origin, the frame of translate/rotate(..., object,
/// ...), alignScopeToAxes(object.*) and comp's object.* selectors, and the
/// frame pivot.p/pivot.o are given in. The lot's, shared by all its shapes:
/// origin at the lot polygon's first vertex, x along its first edge, y along
/// its normal (the initial scope's axes); the initial shape's pivot is it.
mat4 object_frame(const Deriver& d, const Shape& s);
/// Applies an affine map (scope frame -> scope frame) to the geometry.
void transform_geometry(Shape& s, const mat4& m);

}  // namespace proclod::interp
