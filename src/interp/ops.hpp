// The shape operations: one handler per builtins::Op, grouped by family in
// ops_*.cpp, and the table that dispatches to them (ops.cpp).
//
// Adding an operation: its row in the built-in table (src/resolve/builtins.cpp)
// and an Op value, a handler declared here and defined in its family's file,
// and the (Op, handler) row in kOpHandlers (ops.cpp), which the compiler
// checks covers every Op in order.
#pragma once

#include "interp/interp.hpp"

#include <cmath>
#include <string>

namespace proclod::interp {

/// Runs the operation `st` on `cur` (a rule's current shape) with the rule's
/// parameters `f` at derivation depth `depth`. Returns true when it produced
/// successors (so `cur` is not a leaf) or deleted the shape, as run_seq does.
using OpHandler = bool (*)(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

/// The handler of `op` (never null; op < Op::Count).
OpHandler op_handler(builtins::Op op);

namespace ops {

// ---- scope and transformations (ops_scope.cpp) ----
bool scale(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool translate(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool rotate(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool rotate_scope(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool center(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool translate_cs(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool rotate_cs(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool set_pivot(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool mirror(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool mirror_scope(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool align_scope_to_axes(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool align_scope_to_geometry(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool align_scope_to_geometry_bbox(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- subdivision: split and repeat (ops_split.cpp) ----
bool split(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- component split and its selectors (ops_comp.cpp) ----
bool comp(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- trim planes (ops_trim.cpp) ----
bool trim(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- extrusions: extrude, taper, envelope, footprint (ops_extrude.cpp) ----
bool extrude(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool taper(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool footprint(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool envelope(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- polygon operations (ops_polygon.cpp) ----
bool offset(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool setback(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool inner_rectangle(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool shape_l(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool shape_u(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool shape_o(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool reverse_normals(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool setback_per_edge(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool setback_to_area(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool split_and_setback_perimeter(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- splitArea (ops_split.cpp) ----
bool split_area(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- geometry clean-up (ops_cleanup.cpp) ----
bool convexify(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool delete_holes(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool cleanup_geometry(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool rectify(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool reduce_geometry(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool reset_geometry(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool modify(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- roofs (ops_roof.cpp) ----
bool roof_gable(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool roof_hip(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool roof_shed(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool roof_pyramid(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool roof_ridge(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- assets and primitives (ops_insert.cpp) ----
bool insert(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool primitive_cube(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool primitive_quad(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool primitive_cylinder(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool primitive_sphere(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool primitive_cone(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool primitive_disk(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool insert_along_uv(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- scattering points (ops_scatter.cpp) ----
bool scatter(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- reports and prints (ops_report.cpp) ----
bool report(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool print(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- material and attributes (ops_material.cpp) ----
bool color(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool set(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool texture(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool reset_material(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool set_material(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool set_normals(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool soften_normals(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- component tags (ops_tags.cpp) ----
bool tag(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool delete_tags(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- texture coordinates (ops_texture.cpp) ----
bool setup_projection(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool project_uv(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool tile_uv(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool scale_uv(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool translate_uv(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool rotate_uv(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool normalize_uv(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool delete_uv(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool copy_uv(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- the LoD commands, paper §5.1 (ops_lod.cpp) ----
bool focus(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool conditional_lod(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool insert_lod(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- accepted without effect (ops.cpp) ----
bool no_effect(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

}  // namespace ops

// ---- helpers shared by several families ----

/// set(scope.NAME, v) and set(pivot.NAME, v) for the shape attribute `name`
/// (scope.tx ... scope.sz, pivot.px ... pivot.oz): sets that coordinate of
/// scope.t, scope.r (relative to the pivot; the geometry moves with the
/// scope), scope.s (the geometry is scaled, as by s()), pivot.p or pivot.o
/// (in object coordinates; the scope moves with the pivot). Errors at `st`
/// for another scope.* or pivot.* name (scope.elevation is read only) or a
/// value that is not a finite number (ops_scope.cpp).
void set_scope_attribute(Deriver& d, const ast::Stmt& st, Shape& cur, const std::string& name, const Value& v);

/// Evaluates a size argument: 'r is relative to `ref` (ops_scope.cpp).
double size_arg(Deriver& d, const ast::Expr& e, Shape& s, const Frame& f, double ref);

/// Argument `i` of `st`, evaluated on `s`, as a number in `out`; false (with an
/// error at the operation naming the argument and its value) when it is NaN or
/// infinite. `out` is left alone then.
bool finite_arg(Deriver& d, const ast::Stmt& st, std::size_t i, Shape& s, const Frame& f, double& out);

/// The warning of an operation that reshapes polygons when the shape is an
/// inserted asset, which it leaves as it is (ops_cleanup.cpp).
void warn_asset_kept(Deriver& d, const ast::Stmt& st);

inline bool finite3(const vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// A comp or setback selector expression as a condition on one component
/// (a face, an edge): a selector keyword (an identifier `is_keyword` accepts)
/// is `keyword(name)`, isTagged(...) is `tagged(call)`, true and false are
/// themselves, !, || and && combine, and any other expression is `other(e)`.
template <class IsKeyword, class Keyword, class Tagged, class Other>
bool selector_condition(const ast::Expr& e, const IsKeyword& is_keyword, const Keyword& keyword, const Tagged& tagged,
                        const Other& other) {
    using ast::BinaryOp;
    using ast::ExprKind;
    auto self = [&](const ast::Expr& x) { return selector_condition(x, is_keyword, keyword, tagged, other); };
    switch (e.kind) {
    case ExprKind::Ident:
        if (is_keyword(e)) return keyword(e.text);
        break;
    case ExprKind::Bool: return e.boolean;
    case ExprKind::Unary:
        if (e.unary_op == ast::UnaryOp::Not) return !self(*e.kids[0]);
        break;
    case ExprKind::Binary:
        if (!e.elementwise && e.binary_op == BinaryOp::Or) return self(*e.kids[0]) || self(*e.kids[1]);
        if (!e.elementwise && e.binary_op == BinaryOp::And) return self(*e.kids[0]) && self(*e.kids[1]);
        break;
    case ExprKind::Call:
        if (e.text == "isTagged" && e.res_kind == ast::RefKind::Builtin) return tagged(e);
        break;
    default: break;
    }
    return other(e);
}

/// The initial shape's street edges for the street.* selectors
/// (ops_comp.cpp): the outward horizontal normals (world) of the lot's
/// street edges (Lot::street_edges, else its streetWidth attribute: a list
/// of one width per edge, a width above 0 a street edge) and `front`, their
/// mean weighted by the edges' lengths. Empty: the lot has no street edges,
/// and street.* selectors act as object.*.
struct StreetFrame {
    std::vector<vec3> normals;
    vec3 front{0.0};
    bool empty() const { return normals.empty(); }
};
StreetFrame street_frame(const Lot& lot);

/// Does a comp or setback selector match a face or edge with normal
/// `n_scope` (scope frame) and `n_world`? street.* selectors classify
/// `n_world` by `streets` (object.* in `to_object`, the world -> object
/// rotation, when it is empty or null). (ops_comp.cpp)
bool selector_matches(const std::string& sel, int index, const vec3& n_scope, const vec3& n_world,
                      const StreetFrame* streets = nullptr, const mat3* to_object = nullptr);
/// Is `w` a comp or setback selector keyword (front, side, world.*, ...)? (ops_comp.cpp)
bool selector_word(std::string_view w);
/// Does face `face` of `g` carry a component tag that `query` matches? (ops_comp.cpp)
bool face_has_tag(const Geometry& g, int face, std::string_view query);

/// Does the component-tag query `query` match `tag`? Subtags are separated
/// by '.'; '?' matches one subtag, '*' one or more; a query matches the tags
/// that start with what it matches ("Facade" matches "Facade.Front") (ops_comp.cpp).
bool tag_query_matches(std::string_view query, std::string_view tag);

/// Component tags that follow the faces an operation makes (ops_tags.cpp):
/// face j of `out` gets the tags of face source_of[j] of `source` (none for
/// -1 or past the end), except those the query `replaced` matches (the
/// operation's own auto-tags: a second extrude replaces the first one's, as
/// the reference says), followed by the tags `out` already has. Does nothing
/// when the rules never read tags (Shared::reads_tags) or `source` has none.
void inherit_face_tags(const Deriver& d, const Geometry& source, Geometry& out, const std::vector<int>& source_of,
                       std::string_view replaced = {});
/// For each face of `pieces` (made from `source`'s faces and lying in their
/// planes, as split's pieces do), the face of `source` in whose plane it
/// lies and that holds its centre; -1 for a face in no face's plane (a cap).
std::vector<int> source_faces_by_plane(const PolyMesh& source, const PolyMesh& pieces);

/// The trim planes of the shape (those of the comp(f) face it came from; all
/// of them, on or off), world coordinates (ops_trim.cpp).
const std::vector<TrimPlane>& trim_planes_of(const Shape& s);
/// Cuts the shape's geometry with its trim planes that trim.horizontal /
/// trim.vertical switch on (an asset becomes polygons when a plane cuts
/// it); true when it cut. For trim() and every operation that inserts.
bool apply_trim_planes(Deriver& d, const SourceLoc& at, Shape& s);
/// set(trim.horizontal | trim.vertical, value): false for any other name.
bool set_trim_attribute(Shape& s, const std::string& name, const Value& v);

/// Replaces the shape's geometry by the asset at `path` fitted to its scope;
/// `lod`: inserted by InsertLoD (ops_insert.cpp).
void insert_asset(Deriver& d, const std::string& path, SourceLoc loc, Shape& cur, bool lod = false);
/// The call i(path[, upAxis[, insertMode[, cleanupMode]]]) (or InsertLoD with
/// the same arguments, `lod`) on `cur` (ops_insert.cpp).
void insert_call(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, bool lod);

}  // namespace proclod::interp
