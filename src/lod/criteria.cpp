// LoD criteria (paper §5.3) and the focus spatial index behind SemanticDist_LoD.
//
// Silhouette_LoD adapts the normal-cone / viewing-cone test of Luebke &
// Erikson, "View-Dependent Simplification of Arbitrary Polygonal
// Environments" (SIGGRAPH 1997); the cone model is documented in keep.hpp.
// FocusIndex is a plain median-split bounding volume hierarchy with
// branch-and-bound nearest search.
#include "lod/keep.hpp"
#include "grammar/lod_config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace proclod {

static_assert(std::size_t(kMaxFocus) == kFocusBits, "a configuration may define one focus per bit of focus_mask");

double LodProduct::radius() const { return glm::length(half_size); }

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// 100 at x <= full, 0 at x >= none, linear between. With full >= none it is
/// a step at `full` (100 up to it, 0 beyond), so swapped thresholds stay defined.
double ramp_down(double x, double full, double none) {
    if (x <= full) return 100.0;
    if (x >= none) return 0.0;
    return 100.0 * (none - x) / (none - full);
}

double distance_to_camera(const CameraView& view, const LodProduct& prod) {
    return glm::length(prod.center - view.position);
}

}  // namespace

CameraView::CameraView(const Camera& camera) : valid(true) {
    position = camera.position;
    forward = camera.forward();
    vec3 r = glm::cross(forward, camera.up);
    if (glm::length(r) < 1e-12) {
        // `up` along the viewing direction: any perpendicular will do.
        const vec3 alt = std::abs(forward.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
        r = glm::cross(forward, alt);
    }
    right = glm::normalize(r);
    up = glm::cross(right, forward);
    focal_px = camera.focal_px();
    const double aspect =
        camera.width > 0 && camera.height > 0 ? double(camera.width) / double(camera.height) : 1.0;
    const double tan_y = std::tan(glm::radians(camera.fov_y) * 0.5);
    const double half_y = std::atan(tan_y), half_x = std::atan(tan_y * aspect);
    cos_half_x = std::cos(half_x);
    sin_half_x = std::sin(half_x);
    cos_half_y = std::cos(half_y);
    sin_half_y = std::sin(half_y);
    near_plane = camera.near_plane;
    far_plane = camera.far_plane;
}

KeepEnv::KeepEnv(const Camera* camera, std::span<const FocusIndex> focus_indices) : focus(focus_indices) {
    if (camera) view = CameraView(*camera);
}

// ---------------------------------------------------------------------------
// View-dependent criteria

double distance_lod(const CameraView& view, const LodProduct& prod, double min_dist, double max_dist) {
    if (!view.valid) return 100.0;
    return ramp_down(distance_to_camera(view, prod), min_dist, max_dist);
}

double projected_size_px(const CameraView& view, const LodProduct& prod) {
    const double d = distance_to_camera(view, prod), r = prod.radius();
    if (d <= r) return kInf;
    return 2.0 * r * view.focal_px / d;
}

double screen_size_lod(const CameraView& view, const LodProduct& prod, double full_px, double min_px) {
    if (!view.valid) return 100.0;
    // Bigger is more detail, so ramp over the negated size.
    return ramp_down(-projected_size_px(view, prod), -full_px, -min_px);
}

Facing classify_facing(const CameraView& view, const LodProduct& prod) {
    constexpr double kRight = std::numbers::pi / 2.0;
    const vec3 to_eye = view.position - prod.center;
    const double d = glm::length(to_eye), r = prod.radius();
    if (d <= r || d == 0.0) return Facing::Silhouette;  // inside the bounding sphere: all directions
    const vec3& h = prod.half_size;
    const double theta = std::atan2(h.z, std::min(h.x, h.y));
    const double phi = std::asin(r / d);
    const double alpha = std::acos(std::clamp(glm::dot(prod.axes[2], to_eye / d), -1.0, 1.0));
    if (alpha + theta + phi < kRight) return Facing::Front;
    if (alpha - theta - phi > kRight) return Facing::Back;
    return Facing::Silhouette;
}

double silhouette_lod(const CameraView& view, const LodProduct& prod, double front, double back,
                      double silhouette) {
    if (!view.valid) return 100.0;
    switch (classify_facing(view, prod)) {
    case Facing::Front: return front;
    case Facing::Back: return back;
    case Facing::Silhouette: break;
    }
    return silhouette;
}

double screen_error_lod(const CameraView& view, const LodProduct& prod, double max_px) {
    if (!view.valid || prod.level_error.size() < 2) return 100.0;
    const std::size_t levels = prod.level_error.size() - 1;
    // Pixels per metre of error at the product's distance; the camera at the
    // centre makes every non-zero error infinitely large.
    const double d = distance_to_camera(view, prod);
    const double px_per_m = d > 0.0 ? view.focal_px / d : kInf;
    for (std::size_t l = 0; l < levels; ++l) {
        const double e = prod.level_error[l];
        if (e <= 0.0 || e * px_per_m <= max_px) return 100.0 * double(l) / double(levels);
    }
    return 100.0;
}

double frustum_lod(const CameraView& view, const LodProduct& prod) {
    if (!view.valid) return 100.0;
    const vec3 p = prod.center - view.position;
    const double x = glm::dot(p, view.right), y = glm::dot(p, view.up), z = glm::dot(p, view.forward);
    const double r = prod.radius();
    // Signed distances to the four side planes (positive = outside).
    const bool outside = x * view.cos_half_x - z * view.sin_half_x > r ||
                         -x * view.cos_half_x - z * view.sin_half_x > r ||
                         y * view.cos_half_y - z * view.sin_half_y > r ||
                         -y * view.cos_half_y - z * view.sin_half_y > r ||
                         z < view.near_plane - r || z > view.far_plane + r;
    return outside ? -1.0 : 100.0;
}

// ---------------------------------------------------------------------------
// Semantic criteria

double semantic_lod(const LodProduct& prod, unsigned focus, double keep_max) {
    return prod.has_focus(focus) ? keep_max : 0.0;
}

double semantic_dist_lod(const LodProduct& prod, unsigned focus, const FocusIndex* index, double near,
                         double far) {
    if (prod.has_focus(focus)) return ramp_down(0.0, near, far);
    if (!index || index->empty()) return 0.0;
    // Beyond both thresholds the answer is 0 whatever the distance, so the
    // search may stop there (most products of a city are far from any focus).
    return ramp_down(index->distance(prod.center, std::max(near, far)), near, far);
}

// ---------------------------------------------------------------------------
// FocusIndex

namespace {

constexpr std::uint32_t kLeafSize = 4;

double point_box_dist2(const vec3& p, const vec3& c, const vec3 (&axes)[3], const vec3& half) {
    const vec3 d = p - c;
    double s = 0.0;
    for (int j = 0; j < 3; ++j) {
        const double excess = std::max(std::abs(glm::dot(d, axes[j])) - half[j], 0.0);
        s += excess * excess;
    }
    return s;
}

double point_aabb_dist2(const vec3& p, const vec3& lo, const vec3& hi) {
    const vec3 v = glm::max(glm::max(lo - p, p - hi), vec3(0.0));
    return glm::dot(v, v);
}

}  // namespace

FocusIndex::FocusIndex(std::span<const LodProduct> focused) {
    const std::size_t n = focused.size();
    if (n == 0) return;
    std::vector<Box> boxes(n);
    std::vector<vec3> lo(n), hi(n);
    std::vector<std::uint32_t> order(n);
    for (std::size_t i = 0; i < n; ++i) {
        const LodProduct& p = focused[i];
        Box& b = boxes[i];
        b.center = p.center;
        for (int j = 0; j < 3; ++j) b.axes[j] = p.axes[j];
        b.half = glm::abs(p.half_size);
        // World-axis extent of the oriented box.
        const vec3 e = glm::abs(b.axes[0]) * b.half.x + glm::abs(b.axes[1]) * b.half.y + glm::abs(b.axes[2]) * b.half.z;
        lo[i] = b.center - e;
        hi[i] = b.center + e;
        order[i] = std::uint32_t(i);
    }
    nodes_.reserve(2 * (n / kLeafSize + 1));
    build(0, std::uint32_t(n), lo, hi, order);
    // Store boxes in leaf order so that a leaf's boxes are contiguous.
    boxes_.reserve(n);
    for (std::uint32_t i : order) boxes_.push_back(boxes[i]);
}

std::uint32_t FocusIndex::build(std::uint32_t first, std::uint32_t count, std::vector<vec3>& lo,
                                std::vector<vec3>& hi, std::vector<std::uint32_t>& order) {
    const std::uint32_t self = std::uint32_t(nodes_.size());
    nodes_.push_back({});
    Node node;
    node.lo = vec3(kInf);
    node.hi = vec3(-kInf);
    vec3 cmin(kInf), cmax(-kInf);
    for (std::uint32_t i = first; i < first + count; ++i) {
        node.lo = glm::min(node.lo, lo[order[i]]);
        node.hi = glm::max(node.hi, hi[order[i]]);
        const vec3 c = (lo[order[i]] + hi[order[i]]) * 0.5;
        cmin = glm::min(cmin, c);
        cmax = glm::max(cmax, c);
    }
    if (count <= kLeafSize) {
        node.first = first;
        node.count = count;
        nodes_[self] = node;
        return self;
    }
    // Median split along the longest axis of the box centres keeps the tree balanced.
    const vec3 ext = cmax - cmin;
    const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
    const std::uint32_t half = count / 2;
    auto centre = [&](std::uint32_t i) { return lo[i][axis] + hi[i][axis]; };
    std::nth_element(order.begin() + first, order.begin() + first + half, order.begin() + first + count,
                     [&](std::uint32_t a, std::uint32_t b) { return centre(a) < centre(b); });
    build(first, half, lo, hi, order);
    node.first = build(first + half, count - half, lo, hi, order);
    node.count = 0;
    nodes_[self] = node;
    return self;
}

std::vector<FocusIndex> FocusIndex::build_all(std::span<const LodProduct> products, std::size_t focus_count) {
    focus_count = std::min(focus_count, kFocusBits);
    std::vector<std::vector<LodProduct>> members(focus_count);
    for (const LodProduct& p : products)
        for (std::size_t f = 0; f < focus_count; ++f)
            if (p.has_focus(f)) members[f].push_back(p);
    std::vector<FocusIndex> out;
    out.reserve(focus_count);
    for (auto& m : members) out.emplace_back(m);
    return out;
}

double FocusIndex::distance(const vec3& p, double max_dist) const {
    if (nodes_.empty() || !(max_dist > 0.0)) return kInf;
    // Only boxes nearer than max_dist count; nextafter keeps one exactly at it.
    const double limit = std::isinf(max_dist) ? kInf : std::nextafter(max_dist * max_dist, kInf);
    double best = limit;
    // A balanced median-split tree over < 2^32 boxes is < 32 levels deep, and
    // the traversal keeps at most one pending sibling per level. Entries carry
    // their box distance so that it is computed once.
    struct Entry { std::uint32_t node; double d2; };
    Entry stack[64];
    int top = 0;
    stack[top++] = {0, point_aabb_dist2(p, nodes_[0].lo, nodes_[0].hi)};
    while (top > 0) {
        const Entry e = stack[--top];
        if (e.d2 >= best) continue;
        const Node& node = nodes_[e.node];
        if (node.count > 0) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i)
                best = std::min(best, point_box_dist2(p, boxes_[i].center, boxes_[i].axes, boxes_[i].half));
            continue;
        }
        const Entry l{e.node + 1, point_aabb_dist2(p, nodes_[e.node + 1].lo, nodes_[e.node + 1].hi)};
        const Entry r{node.first, point_aabb_dist2(p, nodes_[node.first].lo, nodes_[node.first].hi)};
        // Visit the nearer child first so `best` shrinks early and prunes more.
        const Entry& near = l.d2 < r.d2 ? l : r;
        const Entry& far = l.d2 < r.d2 ? r : l;
        if (far.d2 < best) stack[top++] = far;
        if (near.d2 < best) stack[top++] = near;
    }
    return best < limit ? std::sqrt(best) : kInf;
}

}  // namespace proclod
