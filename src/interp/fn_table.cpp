// The tables of built-in functions and shape attributes: the handler of
// every builtins::Fn and builtins::Query.
#include "interp/fns.hpp"

#include <cstddef>

namespace proclod::interp {

using builtins::Fn;
using builtins::Query;

namespace {

struct FnRow {
    Fn fn;
    FnHandler handler;
};

/// One row per Fn, in the order of the enum (checked below).
constexpr FnRow kFnHandlers[] = {
    {Fn::Rand, fns::rand},
    {Fn::P, fns::p},
    {Fn::Rint, fns::rint},
    {Fn::Floor, fns::floor},
    {Fn::Ceil, fns::ceil},
    {Fn::Round, fns::round},
    {Fn::Min, fns::min},
    {Fn::Max, fns::max},
    {Fn::Abs, fns::abs},
    {Fn::Sqrt, fns::sqrt},
    {Fn::Pow, fns::pow},
    {Fn::Exp, fns::exp},
    {Fn::Ln, fns::ln},
    {Fn::Log10, fns::log10},
    {Fn::Sin, fns::sin},
    {Fn::Cos, fns::cos},
    {Fn::Tan, fns::tan},
    {Fn::Asin, fns::asin},
    {Fn::Acos, fns::acos},
    {Fn::Atan, fns::atan},
    {Fn::Atan2, fns::atan2},
    {Fn::Sign, fns::sign},
    {Fn::Clamp, fns::clamp},
    {Fn::Fract, fns::fract},
    {Fn::IsNan, fns::is_nan},
    {Fn::IsInf, fns::is_inf},
    {Fn::Str, fns::str},
    {Fn::Float, fns::to_float},
    {Fn::Bool, fns::to_bool},
    {Fn::Len, fns::len},
    {Fn::Find, fns::find},
    {Fn::Count, fns::count},
    {Fn::Substring, fns::substring},
    {Fn::Replace, fns::replace},
    {Fn::ToUpper, fns::to_upper},
    {Fn::ToLower, fns::to_lower},
    {Fn::StartsWith, fns::starts_with},
    {Fn::EndsWith, fns::ends_with},
    {Fn::Trim, fns::trim},
    {Fn::GetRange, fns::get_range},
    {Fn::FileRandom, fns::file_random},
    {Fn::FileExists, fns::file_exists},
    {Fn::FileSearch, fns::file_search},
    {Fn::FileBasename, fns::file_basename},
    {Fn::FileName, fns::file_name},
    {Fn::FileDirectory, fns::file_directory},
    {Fn::FileExtension, fns::file_extension},
    {Fn::AssetInfo, fns::asset_info},
    {Fn::ListSize, fns::list_size},
    {Fn::ListItem, fns::list_item},
    {Fn::ListIndex, fns::list_index},
    {Fn::ListRandom, fns::list_random},
    {Fn::ListAdd, fns::list_add},
    {Fn::ListRange, fns::list_range},
    {Fn::ListRemove, fns::list_remove},
    {Fn::Size, fns::size},
    {Fn::Index, fns::index},
    {Fn::Transpose, fns::transpose},
    {Fn::ColorRamp, fns::color_ramp},
    {Fn::ComputeColor, fns::compute_color},
    {Fn::GeometryArea, fns::geometry_area},
    {Fn::GeometryHeight, fns::geometry_height},
    {Fn::GeometryDu, fns::geometry_du},
    {Fn::GeometryDv, fns::geometry_dv},
    {Fn::GeometryNVertices, fns::geometry_n_vertices},
    {Fn::GeometryNFaces, fns::geometry_n_faces},
    {Fn::GeometryIsRectangular, fns::geometry_is_rectangular},
    {Fn::GeometryIsPlanar, fns::geometry_is_planar},
    {Fn::GeometryIsClosed, fns::geometry_is_closed},
    {Fn::GeometryAngle, fns::geometry_angle},
    {Fn::InsideQuery, fns::inside},
    {Fn::OverlapsQuery, fns::overlaps},
    {Fn::TouchesQuery, fns::touches},
    {Fn::ContextCount, fns::context_count},
    {Fn::OcclusionQuery, fns::occlusion_query},
    {Fn::ImageInfo, fns::image_info},
    {Fn::PrintFn, fns::print},
    {Fn::ConvertFn, fns::convert},
    {Fn::FindFirst, fns::find_first},
    {Fn::MinimumDistance, fns::minimum_distance},
    {Fn::ListLast, fns::list_last},
    {Fn::ListFirst, fns::list_first},
    {Fn::NRows, fns::n_rows},
    {Fn::NColumns, fns::n_columns},
    {Fn::ReadTextFile, fns::read_text_file},
    {Fn::ReadStringTable, fns::read_string_table},
    {Fn::ReadFloatTable, fns::read_float_table},
    {Fn::Sum, fns::sum},
    {Fn::Avg, fns::avg},
    {Fn::GetHue, fns::get_hue},
    {Fn::IsTagged, fns::is_tagged},
    {Fn::GeometryHasTags, fns::geometry_has_tags},
    {Fn::GeometryTags, fns::geometry_tags},
};

constexpr bool one_handler_per_fn_in_order() {
    if (std::size(kFnHandlers) != std::size_t(Fn::Count_)) return false;
    for (std::size_t i = 0; i < std::size(kFnHandlers); ++i)
        if (kFnHandlers[i].fn != Fn(i) || kFnHandlers[i].handler == nullptr) return false;
    return true;
}
static_assert(one_handler_per_fn_in_order(), "kFnHandlers needs one row per builtins::Fn, in the order of the enum");

struct QueryRow {
    Query query;
    QueryHandler handler;
};

/// One row per Query, in the order of the enum (checked below).
constexpr QueryRow kQueryHandlers[] = {
    {Query::ScopeSx, queries::scope_sx},
    {Query::ScopeSy, queries::scope_sy},
    {Query::ScopeSz, queries::scope_sz},
    {Query::ScopeTx, queries::scope_tx},
    {Query::ScopeTy, queries::scope_ty},
    {Query::ScopeTz, queries::scope_tz},
    {Query::ScopeRx, queries::scope_rx},
    {Query::ScopeRy, queries::scope_ry},
    {Query::ScopeRz, queries::scope_rz},
    {Query::ScopeElevation, queries::scope_elevation},
    {Query::PivotPx, queries::pivot_px},
    {Query::PivotPy, queries::pivot_py},
    {Query::PivotPz, queries::pivot_pz},
    {Query::PivotOx, queries::pivot_ox},
    {Query::PivotOy, queries::pivot_oy},
    {Query::PivotOz, queries::pivot_oz},
    {Query::InitialShapeOriginPx, queries::initial_shape_origin_px},
    {Query::InitialShapeOriginPy, queries::initial_shape_origin_py},
    {Query::InitialShapeOriginPz, queries::initial_shape_origin_pz},
    {Query::InitialShapeOriginOx, queries::initial_shape_origin_ox},
    {Query::InitialShapeOriginOy, queries::initial_shape_origin_oy},
    {Query::InitialShapeOriginOz, queries::initial_shape_origin_oz},
    {Query::SplitIndex, queries::split_index},
    {Query::SplitTotal, queries::split_total},
    {Query::CompIndex, queries::comp_index},
    {Query::CompTotal, queries::comp_total},
    {Query::CompSel, queries::comp_sel},
    {Query::InitialShapeOrigin, queries::initial_shape_origin},
    {Query::InitialShapeName, queries::initial_shape_name},
    {Query::MaterialName, queries::material_name},
    {Query::MaterialColorR, queries::material_color_r},
    {Query::MaterialColorG, queries::material_color_g},
    {Query::MaterialColorB, queries::material_color_b},
    {Query::MaterialColorRgb, queries::material_color_rgb},
    {Query::MaterialOpacity, queries::material_opacity},
    {Query::MaterialColormap, queries::material_colormap},
    {Query::MaterialMetallic, queries::material_metallic},
    {Query::MaterialRoughness, queries::material_roughness},
    {Query::GeometryArea, queries::geometry_area},
    {Query::GeometryHeight, queries::geometry_height},
    {Query::GeometryNVertices, queries::geometry_n_vertices},
    {Query::GeometryNFaces, queries::geometry_n_faces},
    {Query::GeometryIsRectangular, queries::geometry_is_rectangular},
    {Query::GeometryIsPlanar, queries::geometry_is_planar},
    {Query::GeometryIsClosed, queries::geometry_is_closed},
    {Query::GeometryIsConcave, queries::geometry_is_concave},
    {Query::Seedian, queries::seedian},
    {Query::Pi, queries::pi},
    {Query::Nan, queries::nan},
    {Query::Inf, queries::inf},
    {Query::ShapeSymbol, queries::shape_symbol},
    {Query::ShapeTags, queries::shape_tags},
    {Query::TrimHorizontal, queries::trim_horizontal},
    {Query::TrimVertical, queries::trim_vertical},
};

constexpr bool one_handler_per_query_in_order() {
    if (std::size(kQueryHandlers) != std::size_t(Query::Count_)) return false;
    for (std::size_t i = 0; i < std::size(kQueryHandlers); ++i)
        if (kQueryHandlers[i].query != Query(i) || kQueryHandlers[i].handler == nullptr) return false;
    return true;
}
static_assert(one_handler_per_query_in_order(),
              "kQueryHandlers needs one row per builtins::Query, in the order of the enum");

}  // namespace

FnHandler fn_handler(Fn fn) { return kFnHandlers[std::size_t(fn)].handler; }
QueryHandler query_handler(Query q) { return kQueryHandlers[std::size_t(q)].handler; }

}  // namespace proclod::interp
