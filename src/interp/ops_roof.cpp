// Roofs: roofGable, roofHip, roofShed and roofPyramid on the first face of
// the shape (the straight skeleton is in src/geometry/roof.cpp).
#include "interp/numbers.hpp"
#include "interp/ops.hpp"

#include "geometry/polygon.hpp"
#include "geometry/roof.hpp"

#include <algorithm>
#include <cmath>

namespace proclod::interp {

using namespace ast;

namespace {

bool roof(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, geometry::RoofKind kind) {
    if (!cur.geom || cur.geom->poly.faces.empty()) return false;
    const Face& base = cur.geom->poly.faces[0];
    vec3 n = geometry::normal(base.outer);
    if (glm::length(n) < 0.5) {
        d.shared_.diags.warning(st.loc, "roof on a degenerate polygon (zero area); no roof made");
        return false;
    }
    // Work in the base polygon's frame: x along its first edge, z up the normal.
    vec3 x = base.outer[1] - base.outer[0];
    x -= n * glm::dot(x, n);
    x = glm::normalize(x);
    vec3 y = glm::cross(n, x);
    vec3 o = base.outer[0];
    std::vector<vec2> fp;
    for (const vec3& p : base.outer) fp.emplace_back(glm::dot(p - o, x), glm::dot(p - o, y));
    geometry::RoofParams rp;
    rp.kind = kind;
    std::size_t ai = 0;
    if (!st.args.empty()) {
        Value a0 = d.eval(*st.args[0], cur, f);
        if (a0.is_string() && (a0.as_string() == "byHeight" || a0.as_string() == "byAngle")) {
            rp.use_height = a0.as_string() == "byHeight";
            ai = 1;
        }
    }
    double v = st.args.size() > ai ? d.eval_float(*st.args[ai], cur, f) : 30.0;
    if (!std::isfinite(v)) {
        d.shared_.diags.error(st.loc, "roof angle is not a finite number");
        return false;
    }
    if (rp.use_height) rp.height = v; else rp.angle_deg = v;
    if (kind == geometry::RoofKind::Hip || kind == geometry::RoofKind::Gable) {
        if (st.args.size() > ai + 1) {
            double overhang = 0.0;
            if (!finite_arg(d, st, ai + 1, cur, f, overhang)) return false;
            rp.overhang = std::clamp(overhang, 0.0, kMaxCoordinate);
        }
    }
    if (kind == geometry::RoofKind::Shed && st.args.size() > ai + 1) {
        // The edge index wraps around the footprint (reduced here, in range of an int).
        const std::optional<std::int64_t> e =
            to_integer(d.eval_float(*st.args[ai + 1], cur, f), std::numeric_limits<std::int64_t>::min(),
                       std::numeric_limits<std::int64_t>::max());
        if (!e) {
            d.shared_.diags.error(st.loc, "roofShed edge index is not a number");
            return false;
        }
        const std::int64_t n = std::int64_t(std::max<std::size_t>(fp.size(), 1));
        rp.shed_edge = int(((*e % n) + n) % n);
    }
    std::string why;
    std::vector<Face> faces = geometry::build_roof(fp, rp, &why);
    if (faces.empty()) {
        d.shared_.diags.warning(st.loc, "'" + st.name + "': " + (why.empty() ? std::string("no roof made") : why) +
                                            "; no roof made");
    }
    PolyMesh pm;
    for (Face& fc : faces) {
        Face w;
        for (const vec3& p : fc.outer) w.outer.push_back(o + x * p.x + y * p.y + n * p.z);
        pm.faces.push_back(std::move(w));
    }
    cur.geom = make_poly(std::move(pm));
    realign_scope(cur, mat3(x, n, glm::cross(x, n)));
    return false;
}

}  // namespace

bool ops::roof_gable(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    return roof(d, st, cur, f, geometry::RoofKind::Gable);
}

bool ops::roof_hip(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    return roof(d, st, cur, f, geometry::RoofKind::Hip);
}

bool ops::roof_shed(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    return roof(d, st, cur, f, geometry::RoofKind::Shed);
}

bool ops::roof_pyramid(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    return roof(d, st, cur, f, geometry::RoofKind::Pyramid);
}

}  // namespace proclod::interp
