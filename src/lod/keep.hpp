// The keep expression (the paper's "programmable interface", §5.3) and the LoD
// criteria it combines.
//
// A keep expression is a small, pure language in the LoD configuration:
//
//     let a = ScreenSize_LoD(camera, prod, full_px = 300, min_px = 4);
//     let b = SemanticDist_LoD(door, prod, near = 2, far = 25);
//     max(a, b)
//
// compile_keep() checks it once (types, names, parameters; errors carry
// file:line:col) and turns it into flat register bytecode; KeepProgram::eval()
// runs that per product with no allocation, no I/O and no loops, so its cost
// is bounded by the program size.
//
// The language:
//   program   { let NAME = expr ; } expr [;]        comments: # or // to end of line
//   expr      or < and < not < comparison (< <= > >= == !=, not chainable)
//             < + - < * / % < unary - + < postfix (.member, .method(...))
//   values    numbers (1, 2.5, .5, 1e3), "strings" or 'strings', true, false,
//             camera, prod, focus names (only as arguments of the semantic
//             criteria), let names (bound earlier; no redefinition)
//   functions if(c, a, b) (lazy), min/max (2+ args), avg (1+), clamp(x, lo, hi)
//             = min(max(x, lo), hi), lerp(a, b, t) = a + (b - a) t, abs,
//             floor, ceil, sqrt; criteria below, with positional or named
//             arguments (named ones in any order, after any positional ones)
//   queries   prod.center, prod.size (full extents along the scope axes),
//             camera.position: vectors, with .x .y .z; prod.radius;
//             prod.has("Tag") (a focus name tests its focus bit instead);
//             prod.distance(camera)
// Booleans are 1/0 in arithmetic; numbers are true when non-zero (NaN too);
// `and`/`or` short-circuit and give 1/0; % is fmod (sign of the dividend).
// Vectors, strings, camera, prod and foci exist only at compile time, so
// using one where a number is needed is a compile error. A binding used once
// is compiled where it is used (so inside if() it runs only when taken); one
// used more often is computed once, before the final expression.
//
// Criteria implemented (each also callable directly from C++):
//   Distance_LoD, ScreenSize_LoD, Silhouette_LoD, Semantic_LoD and
//   SemanticDist_LoD from Besuievsky & Patow, "Customizable LoD for Procedural
//   Architecture" (§5.3); the silhouette test adapts the normal/viewing cone
//   test of Luebke & Erikson, "View-Dependent Simplification of Arbitrary
//   Polygonal Environments" (SIGGRAPH 1997); ScreenError_LoD (projected
//   simplification error) and Frustum_LoD (culling) are our additions.
#pragma once

#include "grammar/keep_syntax.hpp"
#include "proclod/diagnostics.hpp"
#include "lod/product.hpp"

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace proclod {

// ---------------------------------------------------------------------------
// Camera data derived once per frame

/// What the view-dependent criteria need of a Camera, computed once per frame
/// so that no product pays for a tan() or a normalisation.
/// A default-constructed view is invalid (no camera): view-dependent criteria
/// then return 100 and camera queries return 0.
struct CameraView {
    bool valid = false;
    vec3 position{0.0};
    vec3 forward{0.0, 0.0, -1.0};  ///< unit viewing direction
    vec3 right{1.0, 0.0, 0.0};     ///< unit, forward x up
    vec3 up{0.0, 1.0, 0.0};        ///< unit, right x forward (re-orthogonalised)
    double focal_px = 0.0;         ///< Camera::focal_px()
    /// Frustum side planes: cos/sin of the horizontal and vertical half angles.
    double cos_half_x = 0.0, sin_half_x = 1.0, cos_half_y = 0.0, sin_half_y = 1.0;
    double near_plane = 0.0, far_plane = 0.0;

    CameraView() = default;
    /// Precondition: camera.fov_y in (0, 180); width and height > 0 (an
    /// invalid size is read as square). An `up` parallel to the viewing
    /// direction is replaced by another axis.
    explicit CameraView(const Camera& camera);
};

// ---------------------------------------------------------------------------
// Focus spatial index (for SemanticDist_LoD)

/// Nearest-distance index over the products that carry one focus: a bounding
/// volume hierarchy (median split, leaves of <= 4 boxes) over the axis-aligned
/// bounds of their oriented scope boxes. Built once per derivation; camera
/// independent; queries are const and thread safe, O(log n) expected.
class FocusIndex {
public:
    FocusIndex() = default;
    /// Builds the index over the oriented boxes of `focused` (copied).
    explicit FocusIndex(std::span<const LodProduct> focused);

    /// Builds one index per focus bit 0..focus_count-1 over the products whose
    /// focus_mask has that bit. Precondition: focus_count <= 64.
    static std::vector<FocusIndex> build_all(std::span<const LodProduct> products, std::size_t focus_count);

    std::size_t size() const { return boxes_.size(); }
    bool empty() const { return boxes_.empty(); }

    /// Euclidean distance from `p` to the nearest point of any indexed
    /// oriented box (0 when p is inside one); +infinity when the index is
    /// empty or no box is within max_dist (a bound makes the search cheaper).
    double distance(const vec3& p, double max_dist = std::numeric_limits<double>::infinity()) const;

private:
    struct Box {
        vec3 center;
        vec3 axes[3];
        vec3 half;
    };
    struct Node {
        vec3 lo, hi;               ///< bounds of everything below
        std::uint32_t first = 0;   ///< leaf: first box; inner: index of the right child
        std::uint32_t count = 0;   ///< boxes in a leaf; 0 for an inner node (left child = this + 1)
    };
    std::uint32_t build(std::uint32_t first, std::uint32_t count, std::vector<vec3>& lo, std::vector<vec3>& hi,
                        std::vector<std::uint32_t>& order);

    std::vector<Box> boxes_;
    std::vector<Node> nodes_;
};

// ---------------------------------------------------------------------------
// Criteria. Each returns a keep factor in [0, 100] (Frustum_LoD: -1 or 100),
// given parameters as documented. "ramp" below means linear interpolation
// between the two thresholds, clamped.

/// Distance_LoD(camera, prod, min_dist, max_dist): d = |camera - prod.center|;
/// 100 when d <= min_dist, 0 when d >= max_dist, linear between.
double distance_lod(const CameraView& view, const LodProduct& prod, double min_dist, double max_dist);

/// Projected diameter in pixels of the product's bounding sphere:
/// 2 r focal_px / d with d = |camera - prod.center|; +infinity when d <= r
/// (the camera is inside the sphere: it fills the screen).
double projected_size_px(const CameraView& view, const LodProduct& prod);

/// ScreenSize_LoD(camera, prod, full_px, min_px): s = projected_size_px();
/// 100 when s >= full_px, 0 when s <= min_px, linear between.
double screen_size_lod(const CameraView& view, const LodProduct& prod, double full_px, double min_px);

enum class Facing { Front, Back, Silhouette };

/// Luebke–Erikson facing test of one product.
///
/// Normal cone (our model of "an approximate cone of normals of the oriented
/// bounding box"): a closed box has normals in every direction, which would
/// put everything on the silhouette, so we model the product as CGA makes it:
/// geometry on the xy face of its scope, facing the scope z axis (after
/// comp(f) that is the face's outward normal), as a relief of depth 2 hz over
/// a face of 2 hx by 2 hy. The cone axis is axes[2]; its half angle is
/// theta = atan(hz / min(hx, hy)): 0 for a flat product (a single normal),
/// 45 degrees for a cube, approaching 90 degrees for a deep, narrow one.
///
/// Viewing cone: from the camera to the bounding sphere, half angle
/// phi = asin(r / d) (90 degrees when the camera is inside the sphere).
/// With alpha the angle between the cone axis and the direction from the
/// product's centre to the camera: Front when alpha + theta + phi < 90°,
/// Back when alpha - theta - phi > 90°, else Silhouette.
/// Precondition: view.valid.
Facing classify_facing(const CameraView& view, const LodProduct& prod);

/// Silhouette_LoD(camera, prod, front, back, silhouette): `front`, `back` or
/// `silhouette` by classify_facing() (not clamped: back = -1 culls products
/// that face away).
double silhouette_lod(const CameraView& view, const LodProduct& prod, double front, double back,
                      double silhouette);

/// Semantic_LoD(focus, prod, keep_max = 100): keep_max when the product
/// carries focus bit `focus`, else 0. Precondition: focus < 64.
double semantic_lod(const LodProduct& prod, unsigned focus, double keep_max);

/// SemanticDist_LoD(focus, prod, near, far): d = distance from the product's
/// centre to the nearest focused product's oriented box (0 for a product that
/// carries the focus); 100 when d <= near, 0 when d >= far, linear between.
/// 0 when no product carries the focus (`index` null or empty) and this one
/// does not either. Precondition: focus < 64.
double semantic_dist_lod(const LodProduct& prod, unsigned focus, const FocusIndex* index, double near,
                         double far);

/// ScreenError_LoD(camera, prod, max_px = 1): with L = level_error.size() - 1,
/// the smallest l in 0..L whose level_error[l] * focal_px / d <= max_px
/// (d = |camera - prod.center|), returned as keep 100 l / L. 100 when
/// level_error has fewer than 2 entries.
double screen_error_lod(const CameraView& view, const LodProduct& prod, double max_px);

/// Frustum_LoD(camera, prod): -1 when the bounding sphere is wholly outside
/// the view frustum (fov_y, aspect width/height, near and far planes), else 100.
double frustum_lod(const CameraView& view, const LodProduct& prod);

// ---------------------------------------------------------------------------
// Keep programs

/// Names a keep expression may use besides the built-ins.
struct KeepSymbols {
    /// Focus names; index = bit in LodProduct::focus_mask (so at most 64 usable).
    std::vector<std::string> focus;
    /// Tag name -> tag id as in LodProduct::tags, or -1 when the model has no
    /// such tag. When empty, a tag's id is its index in known_tags.
    std::function<int(std::string_view)> tag_id;
    /// The model's tag names; when not empty, prod.has("X") with an X not in
    /// it is warned about, naming the nearest tags.
    std::vector<std::string> known_tags;
};

/// Per-frame evaluation environment.
struct KeepEnv {
    CameraView view;                      ///< invalid when there is no camera
    std::span<const FocusIndex> focus;    ///< index i for focus i; may be shorter (missing = no focused product)

    KeepEnv() = default;
    /// `camera` may be null (then view-dependent criteria return 100); `focus`
    /// must outlive the environment.
    explicit KeepEnv(const Camera* camera, std::span<const FocusIndex> focus = {});
};

/// One bytecode instruction (internal layout; see keep_expr.cpp).
struct KeepInstr {
    std::uint8_t op = 0;
    std::uint16_t dst = 0, a = 0, b = 0, c = 0;
    std::uint32_t aux = 0;  ///< jump target, tag id, or focus index
};

/// A compiled keep expression: immutable, cheap to copy, safe to evaluate
/// from many threads at once. A default-constructed program returns 100.
class KeepProgram {
public:
    /// The keep factor of `prod`: the expression's value (booleans as 1/0)
    /// clamped to [-1, 100]; negative means culled; NaN (e.g. sqrt(-1)) gives
    /// 100, so an arithmetic accident never hides geometry.
    /// Does not allocate. Precondition: env.focus holds indices built from the
    /// same derivation as `prod`.
    double eval(const LodProduct& prod, const KeepEnv& env) const;

    /// Number of instructions eval() executes for `prod` (tests, profiling).
    std::size_t steps(const LodProduct& prod, const KeepEnv& env) const;

    /// True when the result depends on the camera (re-evaluate per frame).
    bool uses_camera() const { return uses_camera_; }
    /// Bit i set: SemanticDist_LoD needs env.focus[i] (build only those).
    std::uint64_t focus_indices_used() const { return focus_used_; }
    /// Instructions in the program (0 for a constant).
    std::size_t size() const { return code_.size(); }
    /// Human-readable bytecode listing, one instruction a line.
    std::string disassemble() const;

    /// Slots (constants, bindings and temporaries) a program may use; larger
    /// programs are rejected by compile_keep.
    static constexpr std::size_t kMaxSlots = 1024;

private:
    friend class KeepCompiler;
    template <bool Count>
    double run(const LodProduct& prod, const KeepEnv& env, std::size_t* steps) const;

    std::vector<KeepInstr> code_;
    std::vector<double> consts_{100.0};  ///< copied into slots 0..n-1 before running
    std::uint16_t result_ = 0;           ///< slot holding the result
    std::uint16_t slot_count_ = 1;
    bool uses_camera_ = false;
    std::uint64_t focus_used_ = 0;
};


/// Compiles a keep expression.
///
/// `locate` maps a byte offset in `text` to a source location (e.g. inside
/// the TOML file, see keep_text_locator); when empty, locations are
/// line:column within `text` with no file. Errors and warnings go to `diags`
/// (unknown names come with the nearest known name); returns nullopt when
/// there was an error. Never throws for bad input.
std::optional<KeepProgram> compile_keep(std::string_view text, const KeepSymbols& symbols,
                                        const std::function<SourceLoc(std::size_t)>& locate, Diagnostics& diags);

/// A locator for compile_keep: `start` is where text[0] sits in its file;
/// columns count UTF-8 characters. Exact when the text appears verbatim in
/// the file (TOML literal strings, or basic strings without escapes).
std::function<SourceLoc(std::size_t)> keep_text_locator(std::string_view text, SourceLoc start);

}  // namespace proclod
