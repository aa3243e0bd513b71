// Tables of built-in operations, functions and queries.
#include "resolve/builtins.hpp"

#include <array>
#include <string>
#include <unordered_map>

namespace proclod::builtins {

namespace {

// CGA's insert modes and up axes (i, insert, InsertLoD).
constexpr std::string_view kInsertKeywords =
    "yUp zUp keepSizeAndPosition keepSizeAlignPosition alignSizeAndPosition alignSizeKeepPosition "
    "keepSizeAdjustSize keepSize fitSize zeroScope zeroScopeCenter";

constexpr OpInfo kOps[] = {
    {"extrude", Op::Extrude, 1, 2, false, "world.y world.up world.up.flatTop face.normal vertex.normal"},
    {"comp", Op::Comp, 1, 1, true, "f e v fe fv g"},
    {"split", Op::Split, 1, 3, true, "x y z u v adjust noAdjust unitSpace uvSpace"},
    {"i", Op::Insert, 1, 3, false, kInsertKeywords},
    {"insert", Op::Insert, 1, 3, false, kInsertKeywords},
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
    {"alignScopeToAxes", Op::AlignScopeToAxes, 0, 1, false, "x y z"},
    {"alignScopeToGeometry", Op::AlignScopeToGeometry, 2, 3, false, "xUp yUp zUp largestArea largest smallest any lowest highest longest shortest world. object."},
    {"offset", Op::Offset, 1, 2, true, "inside border all"},
    {"setback", Op::Setback, 1, 2, true, ""},
    {"setbackPerEdge", Op::Setback, 1, 2, true, ""},
    {"setbackToArea", Op::Setback, 1, 3, true, ""},
    {"innerRectangle", Op::InnerRectangle, 0, 2, true, "edge scope"},
    {"innerRect", Op::InnerRectangle, 0, 1, true, "edge scope"},
    {"shapeL", Op::ShapeL, 2, 2, true, ""},
    {"shapeU", Op::ShapeU, 3, 3, true, ""},
    {"shapeO", Op::ShapeO, 4, 4, true, ""},
    {"roofGable", Op::RoofGable, 1, 5, false, "byAngle byHeight"},
    {"roofHip", Op::RoofHip, 1, 3, false, "byAngle byHeight"},
    {"roofShed", Op::RoofShed, 1, 2, false, "byAngle byHeight"},
    {"roofPyramid", Op::RoofPyramid, 1, 2, false, "byAngle byHeight"},
    {"color", Op::Color, 1, 4, false, ""},
    {"set", Op::Set, 2, 2, false},
    {"texture", Op::Texture, 1, 1, false, ""},
    {"primitiveCube", Op::PrimitiveCube, 0, 3, false, ""},
    {"primitiveQuad", Op::PrimitiveQuad, 0, 2, false, ""},
    {"primitiveCylinder", Op::PrimitiveCylinder, 0, 3, false, ""},
    {"primitiveSphere", Op::PrimitiveSphere, 0, 3, false, ""},
    {"primitiveCone", Op::PrimitiveCone, 0, 3, false, ""},
    {"primitiveDisk", Op::PrimitiveDisk, 0, 1, false, ""},
    {"reverseNormals", Op::ReverseNormals, 0, 0, false, ""},
    {"footprint", Op::Footprint, 0, 1, false},
    {"envelope", Op::Envelope, 1, 8, false},
    {"Focus", Op::Focus, 2, 2, false, ""},
    {"ConditionalLoD", Op::ConditionalLoD, 0, 1, false, ""},
    {"InsertLoD", Op::InsertLoD, 1, 3, false, kInsertKeywords},
    // Accepted without geometric effect (texturing, reporting, cleanup).
    {"setupProjection", Op::NoEffect, 1, 8, false},
    {"projectUV", Op::NoEffect, 1, 1, false},
    {"tileUV", Op::NoEffect, 1, 3, false},
    {"scaleUV", Op::NoEffect, 3, 3, false},
    {"translateUV", Op::NoEffect, 3, 3, false},
    {"rotateUV", Op::NoEffect, 2, 2, false},
    {"normalizeUV", Op::NoEffect, 1, 4, false},
    {"deleteUV", Op::NoEffect, 1, 1, false},
    {"setupUV", Op::NoEffect, 1, 8, false},
    {"bakeUV", Op::NoEffect, 1, 1, false},
    {"report", Op::NoEffect, 2, 2, false},
    {"print", Op::NoEffect, 1, 1, false},
    {"label", Op::NoEffect, 1, 1, false},
    {"cleanupGeometry", Op::NoEffect, 2, 3, false},
    {"convexify", Op::NoEffect, 0, 2, false},
    {"setNormals", Op::NoEffect, 1, 1, false},
    {"softenNormals", Op::NoEffect, 1, 1, false},
    {"resetMaterial", Op::NoEffect, 0, 0, false},
    {"resetGeometry", Op::NoEffect, 0, 0, false},
    {"deleteHoles", Op::NoEffect, 0, 2, false},
    {"trim", Op::NoEffect, 0, 0, false},
    {"tag", Op::NoEffect, 1, 1, false},
    {"deleteTags", Op::NoEffect, 0, 1, false},
    {"scatter", Op::NoEffect, 2, 5, true},
    {"insertAlongUV", Op::NoEffect, 2, 3, false},
    {"reduceGeometry", Op::NoEffect, 1, 2, false},
    {"rectify", Op::NoEffect, 0, 2, false},
    {"modify", Op::NoEffect, 1, 4, false},
    {"splitArea", Op::NoEffect, 1, 3, true},
    {"roofRidge", Op::NoEffect, 1, 4, false},
    {"taper", Op::NoEffect, 1, 4, false},
    {"polygon", Op::NoEffect, 1, -1, false},
    {"mirrorUV", Op::NoEffect, 1, 2, false},
};

constexpr FnInfo kFns[] = {
    {"rand", Fn::Rand, 0, 2}, {"p", Fn::P, 1, 1}, {"rint", Fn::Rint, 1, 1},
    {"floor", Fn::Floor, 1, 1}, {"ceil", Fn::Ceil, 1, 1}, {"round", Fn::Round, 1, 1},
    {"min", Fn::Min, 1, -1}, {"max", Fn::Max, 1, -1}, {"abs", Fn::Abs, 1, 1},
    {"sqrt", Fn::Sqrt, 1, 1}, {"pow", Fn::Pow, 2, 2}, {"exp", Fn::Exp, 1, 1},
    {"ln", Fn::Ln, 1, 1}, {"log10", Fn::Log10, 1, 1}, {"sin", Fn::Sin, 1, 1},
    {"cos", Fn::Cos, 1, 1}, {"tan", Fn::Tan, 1, 1}, {"asin", Fn::Asin, 1, 1},
    {"acos", Fn::Acos, 1, 1}, {"atan", Fn::Atan, 1, 1}, {"atan2", Fn::Atan2, 2, 2},
    {"sign", Fn::Sign, 1, 1}, {"clamp", Fn::Clamp, 3, 3}, {"fract", Fn::Fract, 1, 1},
    {"isNaN", Fn::IsNan, 1, 1}, {"isInf", Fn::IsInf, 1, 1},
    {"str", Fn::Str, 1, 1}, {"float", Fn::Float, 1, 1}, {"bool", Fn::Bool, 1, 1},
    {"len", Fn::Len, 1, 1}, {"find", Fn::Find, 2, 3}, {"count", Fn::Count, 2, 2},
    {"substring", Fn::Substring, 3, 3}, {"replace", Fn::Replace, 3, 3},
    {"toUpper", Fn::ToUpper, 1, 1}, {"toLower", Fn::ToLower, 1, 1},
    {"startsWith", Fn::StartsWith, 2, 2}, {"endsWith", Fn::EndsWith, 2, 2},
    {"trim", Fn::Trim, 1, 1}, {"getRange", Fn::GetRange, 3, 3},
    {"fileRandom", Fn::FileRandom, 1, 1}, {"fileExists", Fn::FileExists, 1, 1},
    {"fileSearch", Fn::FileSearch, 1, 1}, {"fileBasename", Fn::FileBasename, 1, 1},
    {"fileName", Fn::FileName, 1, 1}, {"fileDirectory", Fn::FileDirectory, 1, 1},
    {"fileExtension", Fn::FileExtension, 1, 1}, {"assetInfo", Fn::AssetInfo, 2, 3, kAnyKeyword},
    {"listSize", Fn::ListSize, 1, 1}, {"listItem", Fn::ListItem, 2, 2},
    {"listIndex", Fn::ListIndex, 2, 2}, {"listRandom", Fn::ListRandom, 1, 1},
    {"listAdd", Fn::ListAdd, 2, 2}, {"listRange", Fn::ListRange, 3, 3},
    {"listRemove", Fn::ListRemove, 2, 2}, {"size", Fn::Size, 1, 1},
    {"index", Fn::Index, 2, 2}, {"transpose", Fn::Transpose, 1, 1},
    {"colorRamp", Fn::ColorRamp, 2, 2}, {"getHue", Fn::GetHue, 1, 1},
    {"geometry.area", Fn::GeometryArea, 0, 1, kAnyKeyword}, {"geometry.height", Fn::GeometryHeight, 0, 1, kAnyKeyword},
    {"geometry.du", Fn::GeometryDu, 0, 2, kAnyKeyword}, {"geometry.dv", Fn::GeometryDv, 0, 2, kAnyKeyword},
    {"geometry.nVertices", Fn::GeometryNVertices, 0, 1, kAnyKeyword}, {"geometry.nFaces", Fn::GeometryNFaces, 0, 1, kAnyKeyword},
    {"geometry.isRectangular", Fn::GeometryIsRectangular, 0, 1, kAnyKeyword},
    {"geometry.isPlanar", Fn::GeometryIsPlanar, 0, 1, kAnyKeyword}, {"geometry.isClosed", Fn::GeometryIsClosed, 0, 1, kAnyKeyword},
    {"geometry.angle", Fn::GeometryAngle, 1, 1, kAnyKeyword},
    {"inside", Fn::InsideQuery, 0, 3, kAnyKeyword}, {"overlaps", Fn::OverlapsQuery, 0, 3, kAnyKeyword},
    {"touches", Fn::TouchesQuery, 0, 3, kAnyKeyword}, {"contextCount", Fn::ContextCount, 0, 3, kAnyKeyword},
    {"occlusionQuery", Fn::OcclusionQuery, 0, 3, kAnyKeyword}, {"imageInfo", Fn::ImageInfo, 2, 2, kAnyKeyword},
    {"print", Fn::PrintFn, 1, 1}, {"convert", Fn::ConvertFn, 4, 7, kAnyKeyword},
    {"findFirst", Fn::FindFirst, 2, 2}, {"minimumDistance", Fn::MinimumDistance, 0, 3, kAnyKeyword},
    {"listLast", Fn::ListLast, 1, 1}, {"listFirst", Fn::ListFirst, 1, 1},
    {"nRows", Fn::NRows, 1, 1}, {"nColumns", Fn::NColumns, 1, 1},
    {"readTextFile", Fn::ReadTextFile, 1, 1}, {"readStringTable", Fn::ReadStringTable, 1, 1},
    {"readFloatTable", Fn::ReadFloatTable, 1, 1}, {"sum", Fn::Sum, 1, 1}, {"avg", Fn::Avg, 1, 1},
};

struct QueryName {
    std::string_view name;
    Query q;
};
constexpr QueryName kQueries[] = {
    {"scope.sx", Query::ScopeSx}, {"scope.sy", Query::ScopeSy}, {"scope.sz", Query::ScopeSz},
    {"scope.tx", Query::ScopeTx}, {"scope.ty", Query::ScopeTy}, {"scope.tz", Query::ScopeTz},
    {"scope.rx", Query::ScopeRx}, {"scope.ry", Query::ScopeRy}, {"scope.rz", Query::ScopeRz},
    {"scope.elevation", Query::ScopeElevation},
    {"split.index", Query::SplitIndex}, {"split.total", Query::SplitTotal},
    {"comp.index", Query::CompIndex}, {"comp.total", Query::CompTotal}, {"comp.sel", Query::CompSel},
    {"initialShape.origin", Query::InitialShapeOrigin}, {"initialShape.name", Query::InitialShapeName},
    {"material.name", Query::MaterialName}, {"material.color.r", Query::MaterialColorR},
    {"material.color.g", Query::MaterialColorG}, {"material.color.b", Query::MaterialColorB},
    {"material.color.rgb", Query::MaterialColorRgb}, {"material.opacity", Query::MaterialOpacity},
    {"material.colormap", Query::MaterialColormap}, {"material.metallic", Query::MaterialMetallic},
    {"material.roughness", Query::MaterialRoughness},
    {"geometry.area", Query::GeometryArea}, {"geometry.height", Query::GeometryHeight},
    {"geometry.nVertices", Query::GeometryNVertices}, {"geometry.nFaces", Query::GeometryNFaces},
    {"geometry.isRectangular", Query::GeometryIsRectangular},
    {"geometry.isPlanar", Query::GeometryIsPlanar}, {"geometry.isClosed", Query::GeometryIsClosed},
    {"geometry.isConcave", Query::GeometryIsConcave},
    {"seedian", Query::Seedian}, {"pi", Query::Pi}, {"nan", Query::Nan}, {"inf", Query::Inf},
    {"shape.symbol", Query::ShapeSymbol}, {"shape.tags", Query::ShapeTags},
};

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

std::vector<std::string_view> query_names() {
    std::vector<std::string_view> out;
    for (const auto& q : kQueries) out.push_back(q.name);
    return out;
}

}  // namespace proclod::builtins
