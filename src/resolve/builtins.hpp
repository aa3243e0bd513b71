// The registry of built-in shape operations, functions and queries, shared by
// the resolver (arity checks) and the interpreter (dispatch by id).
#pragma once

#include <string_view>
#include <vector>

namespace proclod::builtins {

enum class Op : int {
    Extrude, Comp, Split, Insert, Scale, Translate, Rotate, Center, TranslateCS, RotateCS,
    RotateScope, SetPivot, Mirror, MirrorScope, AlignScopeToAxes, AlignScopeToGeometry, AlignScopeToGeometryBBox,
    Offset, Setback, InnerRectangle, ShapeL, ShapeU, ShapeO, RoofGable, RoofHip, RoofShed,
    RoofPyramid, Color, Set, Texture, PrimitiveCube, PrimitiveQuad, PrimitiveCylinder,
    PrimitiveSphere, PrimitiveCone, PrimitiveDisk, ReverseNormals, Footprint, Envelope,
    RoofRidge, Taper,
    // insert along uv, scattering (ops_insert.cpp, ops_scatter.cpp); reports (ops_report.cpp)
    InsertAlongUV, Scatter, Report, Print,
    // trim planes (ops_trim.cpp)
    Trim,
    // polygon operations (ops_polygon.cpp) and geometry clean-up (ops_cleanup.cpp)
    SetbackPerEdge, SetbackToArea, SplitAndSetbackPerimeter, SplitArea, Convexify, DeleteHoles,
    CleanupGeometry, Rectify, ReduceGeometry, ResetGeometry, Modify,
    // LoD commands (paper §5.1)
    Focus, ConditionalLoD, InsertLoD,
    // texture coordinates (ops_texture.cpp)
    SetupProjection, ProjectUV, TileUV, ScaleUV, TranslateUV, RotateUV, NormalizeUV, DeleteUV, CopyUV,
    // component tags (ops_tags.cpp); normals and materials (ops_material.cpp)
    Tag, DeleteTags, SetNormals, SoftenNormals, ResetMaterial, SetMaterial,
    // accepted, no geometric effect
    NoEffect,
    Count
};

/// The keyword symbols an operation or function takes as bare arguments
/// (split(x), extrude(world.up, 3), i(path, yUp, keepSizeAndPosition)):
/// space-separated names, a trailing '.' for a namespace of keywords
/// ("world." takes world.up, world.lowest, ...). "*" takes every keyword the
/// resolver knows (operations proclod accepts without effect, whose
/// arguments it does not check); "" none, so a bare name there must be a
/// parameter, attribute, function or shape attribute.
inline constexpr std::string_view kAnyKeyword = "*";

/// How much of an element's CGA meaning proclod implements (a row's
/// `support`; its `note` says what is missing).
enum class Support : unsigned char {
    Full,         ///< as the CGA reference describes it, for ordinary inputs
    Partial,      ///< runs, but some arguments, modes or cases are missing or differ
    Unsupported,  ///< accepted so that rule files run, with no effect or a placeholder value;
                  ///< the resolver warns at every use ("'x' is not supported yet: <note>")
};

struct OpInfo {
    std::string_view name;
    Op op;
    int min_args;
    int max_args;  ///< -1 = any
    bool block;    ///< takes a { ... } block
    std::string_view keywords = kAnyKeyword;
    Support support = Support::Full;
    std::string_view note = "";  ///< Partial / Unsupported: what is missing, as a clause
};

/// Operation id for a name, or -1: the name's row in the operation table,
/// not an Op value (several names share an Op: i and insert, setback and
/// setbackPerEdge); compare op_info(id).op with an Op. Names accepted
/// without effect map to Op::NoEffect entries, each marked unsupported so
/// that check warns at every use (setupUV, bakeUV, label, polygon, mirrorUV).
int find_op(std::string_view name);
const OpInfo& op_info(int id);
/// Number of rows of the operation table (ids 0 .. op_count() - 1).
int op_count();

enum class Fn : int {
    Rand, P, Rint, Floor, Ceil, Round, Min, Max, Abs, Sqrt, Pow, Exp, Ln, Log10, Sin, Cos, Tan,
    Asin, Acos, Atan, Atan2, Sign, Clamp, Fract, IsNan, IsInf,
    Str, Float, Bool, Len, Find, Count, Substring, Replace, ToUpper, ToLower, StartsWith,
    EndsWith, Trim, GetRange, FileRandom, FileExists, FileSearch, FileBasename, FileName,
    FileDirectory, FileExtension, AssetInfo, ListSize, ListItem, ListIndex, ListRandom,
    ListAdd, ListRange, ListRemove, Size, Index, Transpose, ColorRamp, ComputeColor,
    GeometryArea, GeometryHeight, GeometryDu, GeometryDv, GeometryNVertices, GeometryNFaces,
    GeometryIsRectangular, GeometryIsPlanar, GeometryIsClosed, GeometryAngle, InsideQuery,
    OverlapsQuery, TouchesQuery, ContextCount, OcclusionQuery, ImageInfo, PrintFn, ConvertFn,
    FindFirst, MinimumDistance, ListLast, ListFirst, NRows, NColumns, ReadTextFile, ReadStringTable, ReadFloatTable, Sum, Avg, GetHue,
    IsTagged,  // comp's isTagged(query [, e | v]) (ops_comp.cpp)
    GeometryHasTags, GeometryTags,  // component tags (ops_tags.cpp)
    Count_
};

struct FnInfo {
    std::string_view name;
    Fn fn;
    int min_args;
    int max_args;
    std::string_view keywords = "";  ///< as OpInfo::keywords
    Support support = Support::Full;
    std::string_view note = "";      ///< as OpInfo::note
};

/// Does `keywords` (an OpInfo/FnInfo list) name `word`? "*" is not handled
/// here (the resolver's own list).
bool keyword_listed(std::string_view keywords, std::string_view word);

/// Function id for a name, or -1: a row of the function table, not an Fn
/// value; compare fn_info(id).fn with an Fn.
int find_fn(std::string_view name);
const FnInfo& fn_info(int id);
/// Number of rows of the function table (ids 0 .. fn_count() - 1).
int fn_count();

enum class Query : int {
    ScopeSx, ScopeSy, ScopeSz, ScopeTx, ScopeTy, ScopeTz, ScopeRx, ScopeRy, ScopeRz, ScopeElevation,
    PivotPx, PivotPy, PivotPz, PivotOx, PivotOy, PivotOz,
    InitialShapeOriginPx, InitialShapeOriginPy, InitialShapeOriginPz,
    InitialShapeOriginOx, InitialShapeOriginOy, InitialShapeOriginOz,
    SplitIndex, SplitTotal, CompIndex, CompTotal, CompSel, InitialShapeOrigin, InitialShapeName,
    MaterialName, MaterialColorR, MaterialColorG, MaterialColorB, MaterialColorRgb, MaterialOpacity,
    MaterialColormap, MaterialMetallic, MaterialRoughness,
    GeometryArea, GeometryHeight, GeometryNVertices, GeometryNFaces, GeometryIsRectangular,
    GeometryIsPlanar, GeometryIsClosed, GeometryIsConcave,
    Seedian, Pi, Nan, Inf, ShapeSymbol, ShapeTags,
    TrimHorizontal, TrimVertical,  // the trim attribute (ops_trim.cpp)
    Count_
};

struct QueryInfo {
    std::string_view name;
    Query q;
    Support support = Support::Full;
    std::string_view note = "";  ///< as OpInfo::note
};

/// Query for a name as an int(Query), or -1.
int find_query(std::string_view name);
/// The table row of a query (one per Query, in its order).
const QueryInfo& query_info(Query q);
/// Every query name (scope.sx, split.index, material.color.rgb, pi, ...).
std::vector<std::string_view> query_names();

}  // namespace proclod::builtins
