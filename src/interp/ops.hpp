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

// ---- subdivision: split and repeat (ops_split.cpp) ----
bool split(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- component split and its selectors (ops_comp.cpp) ----
bool comp(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- polygon operations (ops_polygon.cpp) ----
bool extrude(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool offset(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool setback(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool inner_rectangle(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool shape_l(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool shape_u(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool shape_o(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool reverse_normals(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool footprint(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool envelope(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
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

// ---- assets and primitives (ops_insert.cpp) ----
bool insert(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool primitive_cube(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool primitive_quad(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool primitive_cylinder(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool primitive_sphere(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool primitive_cone(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool primitive_disk(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- material and attributes (ops_material.cpp) ----
bool color(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool set(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool texture(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- the LoD commands, paper §5.1 (ops_lod.cpp) ----
bool focus(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool conditional_lod(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);
bool insert_lod(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

// ---- accepted without effect (ops.cpp) ----
bool no_effect(Deriver& d, const ast::Stmt& st, Shape& cur, const Frame& f, int depth);

}  // namespace ops

// ---- helpers shared by several families ----

/// Evaluates a size argument: 'r is relative to `ref` (ops_scope.cpp).
double size_arg(Deriver& d, const ast::Expr& e, Shape& s, const Frame& f, double ref);

/// Argument `i` of `st`, evaluated on `s`, as a number in `out`; false (with an
/// error at the operation naming the argument and its value) when it is NaN or
/// infinite. `out` is left alone then.
bool finite_arg(Deriver& d, const ast::Stmt& st, std::size_t i, Shape& s, const Frame& f, double& out);

inline bool finite3(const vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// Does a comp or setback selector match a face or edge with normal
/// `n_scope` (scope frame) and `n_world`? (ops_comp.cpp)
bool selector_matches(const std::string& sel, int index, const vec3& n_scope, const vec3& n_world);

/// Replaces the shape's geometry by the asset at `path` fitted to its scope;
/// `lod`: inserted by InsertLoD (ops_insert.cpp).
void insert_asset(Deriver& d, const std::string& path, SourceLoc loc, Shape& cur, bool lod = false);

}  // namespace proclod::interp
