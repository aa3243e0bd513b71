// Tables of built-in operations, functions and queries.
#include "resolve/builtins.hpp"

#include <array>
#include <string>
#include <unordered_map>

namespace proclod::builtins {

namespace {

// CGA's insert modes and up axes (i, insert, InsertLoD).
constexpr std::string_view kInsertKeywords =
    "yUp zUp keepSizeAndPosition keepSizeAlignPosition alignSizeAndPosition numericalCleanup noCleanup";

// A row marked Partial or Unsupported, with a note of what is missing: a
// clause that completes "'name' is not supported yet: ..." (for Unsupported
// rows, the resolver's warning at every use).
template <class Row>
constexpr Row marked(Row row, Support support, std::string_view note) {
    row.support = support;
    row.note = note;
    return row;
}
constexpr OpInfo partial(OpInfo row, std::string_view note) { return marked(row, Support::Partial, note); }
constexpr OpInfo unsupported(OpInfo row, std::string_view note) { return marked(row, Support::Unsupported, note); }
constexpr FnInfo partial(FnInfo row, std::string_view note) { return marked(row, Support::Partial, note); }
constexpr FnInfo unsupported(FnInfo row, std::string_view note) { return marked(row, Support::Unsupported, note); }
constexpr QueryInfo partial(QueryInfo row, std::string_view note) { return marked(row, Support::Partial, note); }
constexpr QueryInfo unsupported(QueryInfo row, std::string_view note) {
    return marked(row, Support::Unsupported, note);
}

constexpr std::string_view kInsertNote = "OBJ, glTF and GLB assets only (not FBX, Collada, 3DS or the other formats CityEngine reads)";

constexpr std::string_view kPerimeterNote = "no setback.* edge tags are made";

constexpr OpInfo kOps[] = {
    {"extrude", Op::Extrude, 1, 2, false, "world.y world.up world.up.flatTop face.normal vertex.normal"},
    {"comp", Op::Comp, 1, 2, true, "f e v fe fv g m h faces edges vertices groups materials holes zUp noAlign"},
    {"split", Op::Split, 1, 3, true, "x y z u v adjust noAdjust unitSpace uvSpace"},
    partial({"i", Op::Insert, 1, 4, false, kInsertKeywords}, kInsertNote),
    partial({"insert", Op::Insert, 1, 4, false, kInsertKeywords}, kInsertNote),
    {"s", Op::Scale, 3, 3, false, ""},
    {"t", Op::Translate, 3, 3, false, ""},
    {"r", Op::Rotate, 3, 4, false, "scopeCenter scopeOrigin"},
    {"center", Op::Center, 1, 1, false, "x y z xy xz yz xyz"},
    {"translate", Op::TranslateCS, 5, 5, false, "abs rel world object scope pivot"},
    {"rotate", Op::RotateCS, 5, 5, false, "abs rel world object scope pivot"},
    {"rotateScope", Op::RotateScope, 3, 3, false, ""},
    {"setPivot", Op::SetPivot, 2, 2, false, "xyz xzy yxz yzx zxy zyx"},
    {"mirror", Op::Mirror, 3, 3, false, ""},
    {"mirrorScope", Op::MirrorScope, 3, 3, false, ""},
    {"alignScopeToAxes", Op::AlignScopeToAxes, 0, 1, false,
     "x y z world.x world.y world.z world.xyz object.x object.y object.z object.xyz"},
    {"alignScopeToGeometry", Op::AlignScopeToGeometry, 2, 3, false, "yUp zUp largest any longest world.lowest"},
    {"alignScopeToGeometryBBox", Op::AlignScopeToGeometryBBox, 1, 1, false, "xy yx xz zx yz zy"},
    {"offset", Op::Offset, 1, 2, true, "inside border all"},
    {"setback", Op::Setback, 1, 2, true, ""},
    {"setbackPerEdge", Op::SetbackPerEdge, 1, 2, true, ""},
    {"setbackToArea", Op::SetbackToArea, 1, 4, true, ""},
    {"innerRectangle", Op::InnerRectangle, 0, 1, true, "edge scope"},
    {"innerRect", Op::InnerRectangle, 0, 1, true, "edge scope"},
    {"shapeL", Op::ShapeL, 2, 2, true, ""},
    {"shapeU", Op::ShapeU, 3, 3, true, ""},
    {"shapeO", Op::ShapeO, 4, 4, true, ""},
    partial({"splitAndSetbackPerimeter", Op::SplitAndSetbackPerimeter, 1, 3, true, ""}, kPerimeterNote),
    {"splitArea", Op::SplitArea, 1, 2, true, "x y z adjust noAdjust"},
    // On an inserted asset (read as triangles: convex, without holes)
    // convexify without a maximum edge length and deleteHoles change
    // nothing, which is exact; the other reshaping operations leave it as it
    // is and warn at derive time (ops_cleanup.cpp).
    {"convexify", Op::Convexify, 0, 1, false, ""},
    {"deleteHoles", Op::DeleteHoles, 0, 0, false, ""},
    {"cleanupGeometry", Op::CleanupGeometry, 2, 2, false, "vertices edges faces all"},
    {"rectify", Op::Rectify, 1, 1, false, ""},
    partial({"reduceGeometry", Op::ReduceGeometry, 1, 1, false, ""},
            "each polygon loop loses its vertices on its own (not edge collapses over a shared mesh)"),
    {"resetGeometry", Op::ResetGeometry, 0, 0, false, ""},
    partial({"modify", Op::Modify, 1, 2, true, "f e v fe fv faces edges vertices noAlign zUp"},
            "the materials the component operations set are not recomposed (the faces keep the shape's)"),
    {"roofGable", Op::RoofGable, 1, 5, false, "byAngle byHeight"},
    {"roofHip", Op::RoofHip, 1, 4, false, "byAngle byHeight"},
    {"roofShed", Op::RoofShed, 1, 3, false, "byAngle byHeight"},
    {"roofPyramid", Op::RoofPyramid, 1, 2, false, "byAngle byHeight"},
    {"color", Op::Color, 1, 4, false, ""},
    partial({"set", Op::Set, 2, 2, false},
            "rule attributes and material.color, opacity, opacitymap, opacitymap.mode, opacitymap.cutoff, colormap, "
            "normalmap, emissivemap, occlusionmap, metallicmap, roughnessmap and these maps' su/sv/tu/tv/rw, emissive, "
            "name, metallic, roughness; bumpmap, dirtmap and specularmap are not written (warned at the call), "
            "others (shader ...) are ignored; opacitymap.mode opaque blends as blend; every map is written with uv "
            "set 0's coordinates (CGA's opacitymap and normalmap have uv sets 4 and 5)"),
    partial({"texture", Op::Texture, 1, 1, false, ""},
            "the opacity map is not set from the image's alpha channel; PNG and JPEG images only"),
    {"primitiveCube", Op::PrimitiveCube, 0, 3, false, ""},
    {"primitiveQuad", Op::PrimitiveQuad, 0, 2, false, ""},
    {"primitiveCylinder", Op::PrimitiveCylinder, 0, 3, false, ""},
    {"primitiveSphere", Op::PrimitiveSphere, 0, 3, false, ""},
    {"primitiveCone", Op::PrimitiveCone, 0, 3, false, ""},
    {"primitiveDisk", Op::PrimitiveDisk, 0, 2, false, ""},
    {"insertAlongUV", Op::InsertAlongUV, 3, 5, false, "scope.y vertex.normal alignPosition keepPosition"},
    {"scatter", Op::Scatter, 3, 5, true, "surface volume scope uniform gaussian center front back left right top bottom"},
    {"report", Op::Report, 2, 2, false, ""},
    {"print", Op::Print, 1, 1, false, ""},
    {"reverseNormals", Op::ReverseNormals, 0, 0, false, ""},
    {"footprint", Op::Footprint, 0, 0, false, ""},
    {"envelope", Op::Envelope, 4, 10, false, "normal world.up"},
    {"Focus", Op::Focus, 2, 2, false, ""},
    {"ConditionalLoD", Op::ConditionalLoD, 0, 1, false, ""},
    {"InsertLoD", Op::InsertLoD, 1, 4, false, kInsertKeywords},
    // Accepted without geometric effect (texturing, reporting, cleanup).
    // Texture coordinates (ops_texture.cpp).
    {"setupProjection", Op::SetupProjection, 4, 7, false,
     "scope.xy scope.xz scope.yx scope.yz scope.zx scope.zy world.xy world.xz world.yx world.yz world.zx world.zy"},
    {"projectUV", Op::ProjectUV, 1, 1, false, ""},
    {"tileUV", Op::TileUV, 3, 3, false, ""},
    {"scaleUV", Op::ScaleUV, 3, 3, false, ""},
    {"translateUV", Op::TranslateUV, 3, 3, false, ""},
    {"rotateUV", Op::RotateUV, 2, 2, false, ""},
    {"normalizeUV", Op::NormalizeUV, 1, 3, false, "uv uvUniform u v separatePerFace collectiveAllFaces"},
    {"deleteUV", Op::DeleteUV, 1, 1, false, ""},
    {"copyUV", Op::CopyUV, 2, 2, false, ""},
    unsupported({"setupUV", Op::NoEffect, 1, 8, false},
                "it has no effect (deprecated in CGA: use setupProjection and projectUV)"),
    unsupported({"bakeUV", Op::NoEffect, 1, 1, false},
                "it has no effect (deprecated in CGA: use setupProjection and projectUV)"),
    unsupported({"label", Op::NoEffect, 1, 1, false}, "it has no effect (there are no occlusion or context queries)"),
    partial({"setNormals", Op::SetNormals, 1, 1, false, "hard conform soft auto"},
            "conform is hard (face orientations are not made consistent); an inserted asset keeps its own normals"),
    partial({"softenNormals", Op::SoftenNormals, 1, 1, false, ""}, "an inserted asset keeps its own normals"),
    {"resetMaterial", Op::ResetMaterial, 0, 1, false, "shape geometry all"},
    partial({"setMaterial", Op::SetMaterial, 1, 1, false, ""},
            "each attribute as set() sets it (the attributes set() ignores are ignored here too)"),
    {"trim", Op::Trim, 0, 0, false, ""},
    partial({"tag", Op::Tag, 1, 2, false, "auto faces edges vertices"},
            "vertices carry no tags (tag(name, vertices) tags nothing); edge tags are kept by transforms and comp, "
            "not by the operations that make new edges (split, extrude, ...); envelope's and "
            "splitAndSetbackPerimeter's faces do not take their face's tags"),
    {"deleteTags", Op::DeleteTags, 0, 2, false, "all faces edges vertices"},
    {"roofRidge", Op::RoofRidge, 2, 2, false, "byAngle byHeight"},
    {"taper", Op::Taper, 1, 1, false, ""},
    unsupported({"polygon", Op::NoEffect, 1, -1, false}, "it has no effect (the geometry is kept)"),
    unsupported({"mirrorUV", Op::NoEffect, 1, 2, false},
                "it has no effect (the CGA reference does not define it; use scaleUV(set, -1, 1) and translateUV)"),
};

constexpr FnInfo kFns[] = {
    {"rand", Fn::Rand, 0, 2},
    {"p", Fn::P, 1, 1},
    {"rint", Fn::Rint, 1, 1},
    {"floor", Fn::Floor, 1, 1},
    {"ceil", Fn::Ceil, 1, 1},
    {"round", Fn::Round, 1, 1},
    {"min", Fn::Min, 1, -1},
    {"max", Fn::Max, 1, -1},
    {"abs", Fn::Abs, 1, 1},
    {"sqrt", Fn::Sqrt, 1, 1},
    {"pow", Fn::Pow, 2, 2},
    {"exp", Fn::Exp, 1, 1},
    {"ln", Fn::Ln, 1, 1},
    {"log10", Fn::Log10, 1, 1},
    {"sin", Fn::Sin, 1, 1},
    {"cos", Fn::Cos, 1, 1},
    {"tan", Fn::Tan, 1, 1},
    {"asin", Fn::Asin, 1, 1},
    {"acos", Fn::Acos, 1, 1},
    {"atan", Fn::Atan, 1, 1},
    {"atan2", Fn::Atan2, 2, 2},
    {"sign", Fn::Sign, 1, 1},
    {"clamp", Fn::Clamp, 3, 3},
    {"fract", Fn::Fract, 1, 1},
    {"isNaN", Fn::IsNan, 1, 1},
    {"isInf", Fn::IsInf, 1, 1},
    {"str", Fn::Str, 1, 1},
    {"float", Fn::Float, 1, 1},
    {"bool", Fn::Bool, 1, 1},
    {"len", Fn::Len, 1, 1},
    {"find", Fn::Find, 2, 3},
    {"count", Fn::Count, 2, 2},
    {"substring", Fn::Substring, 3, 3},
    {"replace", Fn::Replace, 3, 3},
    {"toUpper", Fn::ToUpper, 1, 1},
    {"toLower", Fn::ToLower, 1, 1},
    {"startsWith", Fn::StartsWith, 2, 2},
    {"endsWith", Fn::EndsWith, 2, 2},
    {"trim", Fn::Trim, 1, 1},
    unsupported({"getRange", Fn::GetRange, 3, 3}, "it is a numeric clamp(x, lo, hi), not the text between two matches"),
    unsupported({"fileRandom", Fn::FileRandom, 1, 1}, "it returns the search pattern unchanged (no file is chosen)"),
    {"fileExists", Fn::FileExists, 1, 1},
    unsupported({"fileSearch", Fn::FileSearch, 1, 1},
                "it returns the search pattern unchanged (no files are searched)"),
    {"fileBasename", Fn::FileBasename, 1, 1},
    {"fileName", Fn::FileName, 1, 1},
    partial({"fileDirectory", Fn::FileDirectory, 1, 1}, "the folder has no trailing '/'"),
    {"fileExtension", Fn::FileExtension, 1, 1},
    partial({"assetInfo", Fn::AssetInfo, 2, 3, kAnyKeyword}, "sx, sy, sz, tx, ty and tz only"),
    {"listSize", Fn::ListSize, 1, 1},
    {"listItem", Fn::ListItem, 2, 2},
    {"listIndex", Fn::ListIndex, 2, 2},
    {"listRandom", Fn::ListRandom, 1, 1},
    {"listAdd", Fn::ListAdd, 2, 2},
    unsupported({"listRange", Fn::ListRange, 3, 3}, "it returns the list unchanged"),
    unsupported({"listRemove", Fn::ListRemove, 2, 2}, "it returns the list unchanged"),
    {"size", Fn::Size, 1, 1},
    {"index", Fn::Index, 2, 2},
    unsupported({"transpose", Fn::Transpose, 1, 1}, "it returns its argument unchanged"),
    unsupported({"colorRamp", Fn::ColorRamp, 2, 2}, "it is always \"#ffffff\""),
    unsupported({"getHue", Fn::GetHue, 1, 1}, "it is always 0"),
    partial({"geometry.area", Fn::GeometryArea, 0, 1, kAnyKeyword},
            "the total area (the face orientation argument is ignored)"),
    {"geometry.height", Fn::GeometryHeight, 0, 1, kAnyKeyword},
    partial({"geometry.du", Fn::GeometryDu, 0, 2, kAnyKeyword}, "the scope's size (there are no texture coordinates)"),
    partial({"geometry.dv", Fn::GeometryDv, 0, 2, kAnyKeyword}, "the scope's size (there are no texture coordinates)"),
    partial({"geometry.nVertices", Fn::GeometryNVertices, 0, 1, kAnyKeyword}, "counts the corners of every face"),
    {"geometry.nFaces", Fn::GeometryNFaces, 0, 1, kAnyKeyword},
    partial({"geometry.isRectangular", Fn::GeometryIsRectangular, 0, 1, kAnyKeyword},
            "the tolerance argument is ignored"),
    partial({"geometry.isPlanar", Fn::GeometryIsPlanar, 0, 1, kAnyKeyword}, "true for exactly one face"),
    partial({"geometry.isClosed", Fn::GeometryIsClosed, 0, 1, kAnyKeyword}, "true for more than three faces"),
    unsupported({"geometry.angle", Fn::GeometryAngle, 1, 1, kAnyKeyword}, "it is always 0"),
    unsupported({"inside", Fn::InsideQuery, 0, 3, kAnyKeyword},
                "it is always false (no shapes are kept for occlusion queries)"),
    unsupported({"overlaps", Fn::OverlapsQuery, 0, 3, kAnyKeyword},
                "it is always false (no shapes are kept for occlusion queries)"),
    unsupported({"touches", Fn::TouchesQuery, 0, 3, kAnyKeyword},
                "it is always false (no shapes are kept for occlusion queries)"),
    unsupported({"contextCount", Fn::ContextCount, 0, 3, kAnyKeyword},
                "it is always 0 (no shapes are kept for context queries)"),
    unsupported({"occlusionQuery", Fn::OcclusionQuery, 0, 3, kAnyKeyword},
                "it is always false (no shapes are kept for occlusion queries)"),
    unsupported({"imageInfo", Fn::ImageInfo, 2, 2, kAnyKeyword}, "it is always 0 (images are not read)"),
    {"print", Fn::PrintFn, 1, 1},
    {"convert", Fn::ConvertFn, 4, 7, "x y z scope pivot object world pos orient"},
    partial({"findFirst", Fn::FindFirst, 2, 2}, "arrays only, compared exactly (no epsilon)"),
    unsupported({"minimumDistance", Fn::MinimumDistance, 0, 3, kAnyKeyword},
                "it is always infinite (no shapes are kept for context queries)"),
    {"listLast", Fn::ListLast, 1, 1},
    {"listFirst", Fn::ListFirst, 1, 1},
    partial({"nRows", Fn::NRows, 1, 1}, "the size of the array (arrays are one-dimensional)"),
    unsupported({"nColumns", Fn::NColumns, 1, 1}, "it is always 1 (arrays are one-dimensional)"),
    unsupported({"readTextFile", Fn::ReadTextFile, 1, 1}, "it is always an empty array (files are not read)"),
    unsupported({"readStringTable", Fn::ReadStringTable, 1, 1}, "it is always an empty array (files are not read)"),
    unsupported({"readFloatTable", Fn::ReadFloatTable, 1, 1}, "it is always an empty array (files are not read)"),
    {"sum", Fn::Sum, 1, 1},
    {"avg", Fn::Avg, 1, 1},
    {"isTagged", Fn::IsTagged, 1, 2, "e v"},
    partial({"geometry.hasTags", Fn::GeometryHasTags, 0, 2, "all faces edges vertices"},
            "vertices carry no tags"),
    partial({"geometry.tags", Fn::GeometryTags, 0, 2, "all faces edges vertices"},
            "vertices carry no tags"),
};

/// One row per Query, in its order (checked below).
constexpr QueryInfo kQueries[] = {
    {"scope.sx", Query::ScopeSx},
    {"scope.sy", Query::ScopeSy},
    {"scope.sz", Query::ScopeSz},
    {"scope.tx", Query::ScopeTx},
    {"scope.ty", Query::ScopeTy},
    {"scope.tz", Query::ScopeTz},
    {"scope.rx", Query::ScopeRx},
    {"scope.ry", Query::ScopeRy},
    {"scope.rz", Query::ScopeRz},
    {"scope.elevation", Query::ScopeElevation},
    {"pivot.px", Query::PivotPx},
    {"pivot.py", Query::PivotPy},
    {"pivot.pz", Query::PivotPz},
    {"pivot.ox", Query::PivotOx},
    {"pivot.oy", Query::PivotOy},
    {"pivot.oz", Query::PivotOz},
    {"initialShape.origin.px", Query::InitialShapeOriginPx},
    {"initialShape.origin.py", Query::InitialShapeOriginPy},
    {"initialShape.origin.pz", Query::InitialShapeOriginPz},
    {"initialShape.origin.ox", Query::InitialShapeOriginOx},
    {"initialShape.origin.oy", Query::InitialShapeOriginOy},
    {"initialShape.origin.oz", Query::InitialShapeOriginOz},
    {"split.index", Query::SplitIndex},
    {"split.total", Query::SplitTotal},
    {"comp.index", Query::CompIndex},
    {"comp.total", Query::CompTotal},
    {"comp.sel", Query::CompSel},
    unsupported({"initialShape.origin", Query::InitialShapeOrigin},
                "it is always 0 (CGA's are initialShape.origin.px ... .oz)"),
    {"initialShape.name", Query::InitialShapeName},
    {"material.name", Query::MaterialName},
    {"material.color.r", Query::MaterialColorR},
    {"material.color.g", Query::MaterialColorG},
    {"material.color.b", Query::MaterialColorB},
    {"material.color.rgb", Query::MaterialColorRgb},
    {"material.opacity", Query::MaterialOpacity},
    {"material.colormap", Query::MaterialColormap},
    {"material.metallic", Query::MaterialMetallic},
    {"material.roughness", Query::MaterialRoughness},
    {"geometry.area", Query::GeometryArea},
    {"geometry.height", Query::GeometryHeight},
    partial({"geometry.nVertices", Query::GeometryNVertices}, "counts the corners of every face"),
    {"geometry.nFaces", Query::GeometryNFaces},
    {"geometry.isRectangular", Query::GeometryIsRectangular},
    partial({"geometry.isPlanar", Query::GeometryIsPlanar}, "true for exactly one face"),
    partial({"geometry.isClosed", Query::GeometryIsClosed}, "true for more than three faces"),
    unsupported({"geometry.isConcave", Query::GeometryIsConcave}, "it is always false"),
    partial({"seedian", Query::Seedian}, "a new random number at every read"),
    {"pi", Query::Pi},
    {"nan", Query::Nan},
    {"inf", Query::Inf},
    {"shape.symbol", Query::ShapeSymbol},
    {"shape.tags", Query::ShapeTags},
    {"trim.horizontal", Query::TrimHorizontal},
    {"trim.vertical", Query::TrimVertical},
};

constexpr bool queries_in_order() {
    if (std::size(kQueries) != std::size_t(Query::Count_)) return false;
    for (std::size_t i = 0; i < std::size(kQueries); ++i)
        if (kQueries[i].q != Query(i)) return false;
    return true;
}
static_assert(queries_in_order(), "kQueries needs one row per Query, in the order of the enum");

template <class T>
std::unordered_map<std::string, int> index_of(const T& table) {
    std::unordered_map<std::string, int> m;
    int i = 0;
    for (const auto& e : table) m.emplace(std::string(e.name), i++);
    return m;
}

}  // namespace

bool keyword_listed(std::string_view keywords, std::string_view word) {
    for (std::size_t at = 0; at < keywords.size();) {
        std::size_t end = keywords.find(' ', at);
        if (end == std::string_view::npos) end = keywords.size();
        const std::string_view k = keywords.substr(at, end - at);
        if (k == word || (k.size() > 1 && k.back() == '.' && word.size() > k.size() && word.substr(0, k.size()) == k))
            return true;
        at = end + 1;
    }
    return false;
}

int find_op(std::string_view name) {
    static const auto m = index_of(kOps);
    auto it = m.find(std::string(name));
    return it == m.end() ? -1 : it->second;
}
const OpInfo& op_info(int id) { return kOps[id]; }
int op_count() { return int(std::size(kOps)); }

int find_fn(std::string_view name) {
    static const auto m = index_of(kFns);
    auto it = m.find(std::string(name));
    return it == m.end() ? -1 : it->second;
}
const FnInfo& fn_info(int id) { return kFns[id]; }
int fn_count() { return int(std::size(kFns)); }

int find_query(std::string_view name) {
    static const auto m = [] {
        std::unordered_map<std::string, int> r;
        for (const auto& q : kQueries) r.emplace(std::string(q.name), int(q.q));
        return r;
    }();
    auto it = m.find(std::string(name));
    return it == m.end() ? -1 : it->second;
}

const QueryInfo& query_info(Query q) { return kQueries[std::size_t(q)]; }

std::vector<std::string_view> query_names() {
    std::vector<std::string_view> out;
    for (const auto& q : kQueries) out.push_back(q.name);
    return out;
}

}  // namespace proclod::builtins
