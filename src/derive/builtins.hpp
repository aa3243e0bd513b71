// The registry of built-in shape operations, functions and queries, shared by
// the resolver (arity checks) and the interpreter (dispatch by id).
#pragma once

#include <string_view>

namespace proclod::builtins {

enum class Op : int {
    Extrude, Comp, Split, Insert, Scale, Translate, Rotate, Center, TranslateCS, RotateCS,
    RotateScope, SetPivot, Mirror, MirrorScope, AlignScopeToAxes, AlignScopeToGeometry,
    Offset, Setback, InnerRectangle, ShapeL, ShapeU, ShapeO, RoofGable, RoofHip, RoofShed,
    RoofPyramid, Color, Set, Texture, PrimitiveCube, PrimitiveQuad, PrimitiveCylinder,
    PrimitiveSphere, PrimitiveCone, PrimitiveDisk, ReverseNormals, Footprint, Envelope,
    // LoD commands (paper §5.1)
    Focus, ConditionalLoD, InsertLoD,
    // accepted, no geometric effect
    NoEffect,
    Count
};

struct OpInfo {
    std::string_view name;
    Op op;
    int min_args;
    int max_args;  ///< -1 = any
    bool block;    ///< takes a { ... } block
};

/// Operation id for a name, or -1: the name's row in the operation table,
/// not an Op value (several names share an Op: i and insert, setback and
/// setbackPerEdge); compare op_info(id).op with an Op. Names accepted
/// without effect map to Op::NoEffect entries (setupProjection, projectUV,
/// report, print, ...).
int find_op(std::string_view name);
const OpInfo& op_info(int id);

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
    Count_
};

struct FnInfo {
    std::string_view name;
    Fn fn;
    int min_args;
    int max_args;
};

/// Function id for a name, or -1: a row of the function table, not an Fn
/// value; compare fn_info(id).fn with an Fn.
int find_fn(std::string_view name);
const FnInfo& fn_info(int id);

enum class Query : int {
    ScopeSx, ScopeSy, ScopeSz, ScopeTx, ScopeTy, ScopeTz, ScopeRx, ScopeRy, ScopeRz, ScopeElevation,
    SplitIndex, SplitTotal, CompIndex, CompTotal, CompSel, InitialShapeOrigin, InitialShapeName,
    MaterialName, MaterialColorR, MaterialColorG, MaterialColorB, MaterialColorRgb, MaterialOpacity,
    MaterialColormap, MaterialMetallic, MaterialRoughness,
    GeometryArea, GeometryHeight, GeometryNVertices, GeometryNFaces, GeometryIsRectangular,
    GeometryIsPlanar, GeometryIsClosed, GeometryIsConcave,
    Seedian, Pi, Nan, Inf, ShapeSymbol, ShapeTags,
    Count_
};

/// Query for a name as an int(Query), or -1.
int find_query(std::string_view name);

}  // namespace proclod::builtins
