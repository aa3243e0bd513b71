// Roofs: roofGable, roofHip, roofShed, roofPyramid and roofRidge on every
// face of the shape (the constructions are in src/geometry/roof.cpp). Each
// face gets its roof in its own plane; the roof geometry is, per face, the
// face itself turned over (roof.bottom, keeping its texture coordinates)
// and the roof's faces, labelled with CGA's component tags and, on the
// edges, eave / hip / valley / ridge (Geometry::face_tags and edge_class) for comp.
#include "interp/numbers.hpp"
#include "interp/ops.hpp"

#include "geometry/polygon.hpp"
#include "geometry/uv.hpp"
#include "geometry/roof.hpp"

#include <algorithm>
#include <cmath>

namespace proclod::interp {

using namespace ast;

namespace {

FaceTag tag_of(geometry::RoofPart part, geometry::RoofKind kind) {
    switch (part) {
        case geometry::RoofPart::Bottom: return FaceTag::RoofBottom;
        case geometry::RoofPart::Plane: return FaceTag::RoofTop;
        case geometry::RoofPart::GableEnd: return FaceTag::RoofSide;
        case geometry::RoofPart::Wall:
            // roofGable with an edge index builds its gable ends as walls.
            return kind == geometry::RoofKind::Gable ? FaceTag::RoofSide : FaceTag::RoofSideOuter;
        case geometry::RoofPart::WallInner: return FaceTag::RoofSideInner;
    }
    return FaceTag::None;
}

EdgeClass class_of(geometry::RoofEdge e) {
    switch (e) {
        case geometry::RoofEdge::None: return EdgeClass::None;
        case geometry::RoofEdge::Eave: return EdgeClass::Eave;
        case geometry::RoofEdge::Hip: return EdgeClass::Hip;
        case geometry::RoofEdge::Valley: return EdgeClass::Valley;
        case geometry::RoofEdge::Ridge: return EdgeClass::Ridge;
    }
    return EdgeClass::None;
}

/// The face turned over from its first vertex (v0, vn-1, ..., v1), holes
/// and texture coordinates alike: the roof's bottom.
Face turned_over(const Face& f) {
    auto idx = [](std::size_t k, std::size_t n) { return k == 0 ? 0 : n - k; };
    Face r;
    auto loop = [&](const std::vector<vec3>& l) {
        std::vector<vec3> o(l.size());
        for (std::size_t k = 0; k < l.size(); ++k) o[k] = l[idx(k, l.size())];
        return o;
    };
    r.outer = loop(f.outer);
    for (const auto& h : f.holes) r.holes.push_back(loop(h));
    r.uvs.resize(f.uvs.size());
    for (std::size_t s = 0; s < f.uvs.size(); ++s) {
        if (f.uvs[s].size() != geometry::vertex_count(f)) continue;
        std::size_t base = 0;
        auto put = [&](std::size_t n) {
            for (std::size_t k = 0; k < n; ++k) r.uvs[s].push_back(f.uvs[s][base + idx(k, n)]);
            base += n;
        };
        put(f.outer.size());
        for (const auto& h : f.holes) put(h.size());
    }
    return r;
}

/// Reads the optional trailing arguments of a roof operation; false after an error.
struct RoofArgs {
    geometry::RoofParams p;
    bool has_index = false;
    std::int64_t index = 0;
};

bool read_args(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, geometry::RoofKind kind, RoofArgs& out) {
    geometry::RoofParams& rp = out.p;
    rp.kind = kind;
    rp.overhang_on_slope = true;  // CGA measures overhangs on the roof planes
    rp.overhang_gable = 0.0;
    std::size_t ai = 0;
    const Value a0 = d.eval(*st.args[0], cur, f);
    if (a0.is_string()) {
        if (a0.as_string() != "byHeight" && a0.as_string() != "byAngle") {
            d.shared_.diags.error(st.args[0]->loc, "'" + st.name + "' takes byAngle or byHeight, got '" +
                                                       a0.as_string() + "'");
            return false;
        }
        rp.use_height = a0.as_string() == "byHeight";
        ai = 1;
    } else if (kind == geometry::RoofKind::Ridge) {
        d.shared_.diags.error(st.args[0]->loc, "roofRidge takes byAngle or byHeight first");
        return false;
    }
    if (st.args.size() <= ai) {
        d.shared_.diags.error(st.loc, "'" + st.name + "' needs the " + std::string(rp.use_height ? "height" : "angle"));
        return false;
    }
    double v = 0.0;
    if (!finite_arg(d, st, ai, cur, f, v)) return false;
    if (rp.use_height) rp.height = v;
    else rp.angle_deg = v;
    // The arguments after the value, by operation (the resolver bounds their number).
    const std::size_t rest = st.args.size() - ai - 1;
    auto number = [&](std::size_t k, double& x) { return finite_arg(d, st, ai + 1 + k, cur, f, x); };
    auto index_arg = [&](std::size_t k) {
        // Any number is an index (it wraps around the outline); NaN is not.
        const double x = d.eval_float(*st.args[ai + 1 + k], cur, f);
        const std::optional<std::int64_t> e = to_integer(x, std::numeric_limits<std::int64_t>::min(),
                                                         std::numeric_limits<std::int64_t>::max());
        if (!e) {
            d.shared_.diags.error(st.loc, st.name + " edge index is not a number");
            return false;
        }
        out.has_index = true;
        out.index = *e;
        return true;
    };
    auto too_many = [&](std::size_t most) {
        if (rest <= most) return false;
        d.shared_.diags.error(st.args[ai + 1 + most]->loc, "'" + st.name + "' takes at most " +
                                                               std::to_string(ai + 1 + most) + " arguments in this form");
        return true;
    };
    switch (kind) {
        case geometry::RoofKind::Gable: {
            // (angle, overhangX, overhangY, even, index) or (valueType, value, overhangX, overhangY, even)
            if (too_many(ai == 0 ? 4 : 3)) return false;
            if (rest > 0 && !number(0, rp.overhang)) return false;
            if (rest > 1 && !number(1, rp.overhang_gable)) return false;
            if (rest > 2) rp.even = d.eval(*st.args[ai + 3], cur, f).as_bool();
            if (rest > 3 && !index_arg(3)) return false;
            break;
        }
        case geometry::RoofKind::Hip:
            if (too_many(2)) return false;
            if (rest > 0 && !number(0, rp.overhang)) return false;
            if (rest > 1) rp.even = d.eval(*st.args[ai + 2], cur, f).as_bool();
            break;
        case geometry::RoofKind::Shed:
            if (too_many(1)) return false;
            if (rest > 0 && !index_arg(0)) return false;
            break;
        case geometry::RoofKind::Pyramid:
        case geometry::RoofKind::Ridge:
            if (too_many(0)) return false;
            break;
    }
    rp.overhang = std::clamp(rp.overhang, 0.0, kMaxCoordinate);
    rp.overhang_gable = std::clamp(rp.overhang_gable, 0.0, kMaxCoordinate);
    return true;
}

bool roof(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, geometry::RoofKind kind) {
    RoofArgs args;
    if (!read_args(d, st, cur, f, kind, args)) return false;
    if (!cur.geom || cur.geom->empty()) return false;
    const PolyMesh base = geometry_faces(*cur.geom);
    if (!d.shape_vertices_ok(8 * geometry::vertex_count(base) + 16, st.loc, st.name.c_str())) return false;

    std::vector<std::vector<std::string>> face_tags;
    std::vector<std::vector<EdgeClass>> edge_class;
    std::vector<int> from;  // each roof face's base face (its tags follow it)
    PolyMesh pm;
    vec3 first_normal(0.0);
    std::string why;
    bool some_failed = false;
    for (const Face& face : base.faces) {
        if (face.outer.size() < 3) continue;
        const vec3 n = geometry::normal(face.outer);
        if (n == vec3(0.0)) {
            some_failed = true;
            why = "a face is degenerate (zero area)";
            continue;
        }
        // The face's frame: x the scope's x projected onto the face (the
        // ridge of roofRidge runs along it), z along the normal.
        vec3 x = vec3(1, 0, 0) - n * n.x;
        if (glm::length(x) < 1e-9) x = face.outer[1] - face.outer[0] - n * glm::dot(face.outer[1] - face.outer[0], n);
        if (glm::length(x) < 1e-12) continue;
        x = glm::normalize(x);
        const vec3 y = glm::cross(n, x);
        const vec3 o = face.outer[0];
        auto flat = [&](const std::vector<vec3>& l) {
            std::vector<vec2> r;
            r.reserve(l.size());
            for (const vec3& p : l) r.emplace_back(glm::dot(p - o, x), glm::dot(p - o, y));
            return r;
        };
        const std::vector<vec2> fp = flat(face.outer);
        std::vector<std::vector<vec2>> holes;
        for (const auto& h : face.holes) holes.push_back(flat(h));
        geometry::RoofParams rp = args.p;
        const std::int64_t nv = std::int64_t(fp.size());
        if (kind == geometry::RoofKind::Shed && args.has_index) rp.shed_edge = int(((args.index % nv) + nv) % nv);
        if (kind == geometry::RoofKind::Gable && args.has_index) {
            // The ridge along the edge: a single-ridge roof with gable walls
            // (the reference: even is neglected then).
            const std::size_t e = std::size_t(((args.index % nv) + nv) % nv);
            rp.kind = geometry::RoofKind::Ridge;
            rp.ridge_dir = fp[(e + 1) % fp.size()] - fp[e];
            rp.even = false;
        }
        std::string reason;
        geometry::RoofMesh m = geometry::build_roof_mesh(fp, holes, rp, &reason);
        if (m.faces.empty()) {
            some_failed = true;
            why = reason;
            continue;
        }
        if (pm.faces.empty()) first_normal = n;
        for (std::size_t i = 0; i < m.faces.size(); ++i) {
            Face w;
            if (m.parts[i] == geometry::RoofPart::Bottom) {
                w = turned_over(face);  // the original face, exactly
            } else {
                for (const vec3& p : m.faces[i].outer) w.outer.push_back(o + x * p.x + y * p.y + n * p.z);
                for (const auto& h : m.faces[i].holes) {
                    w.holes.emplace_back();
                    for (const vec3& p : h) w.holes.back().push_back(o + x * p.x + y * p.y + n * p.z);
                }
            }
            pm.faces.push_back(std::move(w));
            from.push_back(int(&face - base.faces.data()));
            face_tags.emplace_back();
            if (const FaceTag t = tag_of(m.parts[i], kind); t != FaceTag::None) face_tags.back().emplace_back(face_tag_name(t));
            std::vector<EdgeClass> ec;
            for (geometry::RoofEdge e : m.edges[i]) ec.push_back(class_of(e));
            edge_class.push_back(std::move(ec));
        }
    }
    if (some_failed)
        d.shared_.diags.warning(st.loc, "'" + st.name + "': " + (why.empty() ? std::string("no roof made") : why) +
                                            "; no roof made" + (pm.faces.empty() ? "" : " on that face"));
    if (pm.faces.empty()) {
        cur.geom = make_poly(PolyMesh{});
        return false;
    }
    auto g = std::make_shared<Geometry>();
    g->poly = std::move(pm);
    g->edit_labels().face_tags = std::move(face_tags);
    g->edit_labels().edge_class = std::move(edge_class);
    inherit_face_tags(d, *cur.geom, *g, from, "roof");  // a new roof's tags replace an old one's
    cur.geom = std::move(g);
    realign_scope(cur, axes_keeping_x(first_normal));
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

bool ops::roof_ridge(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    return roof(d, st, cur, f, geometry::RoofKind::Ridge);
}

}  // namespace proclod::interp
