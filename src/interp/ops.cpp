// The operation table: the handler of every builtins::Op, and exec_op,
// which dispatches a resolved operation call to it.
#include "interp/ops.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <string>

namespace proclod::interp {

using namespace ast;
using builtins::Op;

bool ops::no_effect(Deriver& d, const Stmt& st, Shape&, const Frame&, int) {
    if (st.has_block) {
        d.shared_.diags.warning(st.loc, "operation '" + st.name + "' is not supported yet; its block is skipped");
        return true;
    }
    return false;
}

bool finite_arg(Deriver& d, const Stmt& st, std::size_t i, Shape& s, const Frame& f, double& out) {
    const Value v = d.eval(*st.args[i], s, f);
    const double x = v.as_float();
    if (std::isfinite(x)) {
        out = x;
        return true;
    }
    if (!d.aborted_)
        d.shared_.diags.error(st.args[i]->loc, "argument " + std::to_string(i + 1) + " of '" + st.name + "' is " +
                                                   v.as_string() + ", not a finite number");
    return false;
}

namespace {

struct OpRow {
    Op op;
    OpHandler handler;
};

/// One row per Op, in the order of the enum (checked below).
constexpr OpRow kOpHandlers[] = {
    {Op::Extrude, ops::extrude},
    {Op::Comp, ops::comp},
    {Op::Split, ops::split},
    {Op::Insert, ops::insert},
    {Op::Scale, ops::scale},
    {Op::Translate, ops::translate},
    {Op::Rotate, ops::rotate},
    {Op::Center, ops::center},
    {Op::TranslateCS, ops::translate_cs},
    {Op::RotateCS, ops::rotate_cs},
    {Op::RotateScope, ops::rotate_scope},
    {Op::SetPivot, ops::set_pivot},
    {Op::Mirror, ops::mirror},
    {Op::MirrorScope, ops::mirror_scope},
    {Op::AlignScopeToAxes, ops::align_scope_to_axes},
    {Op::AlignScopeToGeometry, ops::align_scope_to_geometry},
    {Op::AlignScopeToGeometryBBox, ops::align_scope_to_geometry_bbox},
    {Op::Offset, ops::offset},
    {Op::Setback, ops::setback},
    {Op::InnerRectangle, ops::inner_rectangle},
    {Op::ShapeL, ops::shape_l},
    {Op::ShapeU, ops::shape_u},
    {Op::ShapeO, ops::shape_o},
    {Op::RoofGable, ops::roof_gable},
    {Op::RoofHip, ops::roof_hip},
    {Op::RoofShed, ops::roof_shed},
    {Op::RoofPyramid, ops::roof_pyramid},
    {Op::Color, ops::color},
    {Op::Set, ops::set},
    {Op::Texture, ops::texture},
    {Op::PrimitiveCube, ops::primitive_cube},
    {Op::PrimitiveQuad, ops::primitive_quad},
    {Op::PrimitiveCylinder, ops::primitive_cylinder},
    {Op::PrimitiveSphere, ops::primitive_sphere},
    {Op::PrimitiveCone, ops::primitive_cone},
    {Op::PrimitiveDisk, ops::primitive_disk},
    {Op::ReverseNormals, ops::reverse_normals},
    {Op::Footprint, ops::footprint},
    {Op::Envelope, ops::envelope},
    {Op::RoofRidge, ops::roof_ridge},
    {Op::Taper, ops::taper},
    {Op::InsertAlongUV, ops::insert_along_uv},
    {Op::Scatter, ops::scatter},
    {Op::Report, ops::report},
    {Op::Print, ops::print},
    {Op::Trim, ops::trim},
    {Op::SetbackPerEdge, ops::setback_per_edge},
    {Op::SetbackToArea, ops::setback_to_area},
    {Op::SplitAndSetbackPerimeter, ops::split_and_setback_perimeter},
    {Op::SplitArea, ops::split_area},
    {Op::Convexify, ops::convexify},
    {Op::DeleteHoles, ops::delete_holes},
    {Op::CleanupGeometry, ops::cleanup_geometry},
    {Op::Rectify, ops::rectify},
    {Op::ReduceGeometry, ops::reduce_geometry},
    {Op::ResetGeometry, ops::reset_geometry},
    {Op::Modify, ops::modify},
    {Op::Focus, ops::focus},
    {Op::ConditionalLoD, ops::conditional_lod},
    {Op::InsertLoD, ops::insert_lod},
    {Op::SetupProjection, ops::setup_projection},
    {Op::ProjectUV, ops::project_uv},
    {Op::TileUV, ops::tile_uv},
    {Op::ScaleUV, ops::scale_uv},
    {Op::TranslateUV, ops::translate_uv},
    {Op::RotateUV, ops::rotate_uv},
    {Op::NormalizeUV, ops::normalize_uv},
    {Op::DeleteUV, ops::delete_uv},
    {Op::CopyUV, ops::copy_uv},
    {Op::Tag, ops::tag},
    {Op::DeleteTags, ops::delete_tags},
    {Op::SetNormals, ops::set_normals},
    {Op::SoftenNormals, ops::soften_normals},
    {Op::ResetMaterial, ops::reset_material},
    {Op::SetMaterial, ops::set_material},
    {Op::NoEffect, ops::no_effect},
};

constexpr bool one_handler_per_op_in_order() {
    if (std::size(kOpHandlers) != std::size_t(Op::Count)) return false;
    for (std::size_t i = 0; i < std::size(kOpHandlers); ++i)
        if (kOpHandlers[i].op != Op(i) || kOpHandlers[i].handler == nullptr) return false;
    return true;
}
static_assert(one_handler_per_op_in_order(),
              "kOpHandlers needs one row per builtins::Op, in the order of the enum");

}  // namespace

OpHandler op_handler(Op op) { return kOpHandlers[std::size_t(op)].handler; }

bool Deriver::exec_op(const Stmt& st, Shape& cur, const Frame& f, int depth) {
    const Op op = builtins::op_info(st.res_index).op;
    const bool done = kOpHandlers[std::size_t(op)].handler(*this, st, cur, f, depth);
    // An inserted asset or primitive is cut by the shape's trim planes (the
    // reference: i(), insert and the primitive operations trim). InsertLoD
    // is the LoD rewrite's i(): it trims the same, so the rewritten rules
    // derive the original geometry (a cut asset is the shape's own polygons
    // then, shown at every level).
    if (cur.trim_face >= 0 && !done &&
        (op == Op::Insert || op == Op::InsertLoD || (op >= Op::PrimitiveCube && op <= Op::PrimitiveDisk)))
        apply_trim_planes(*this, st.loc, cur);
    return done;
}

}  // namespace proclod::interp
