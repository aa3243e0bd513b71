// Inserting assets (i, insert) fitted to the scope, and the primitives
// (primitiveCube, primitiveQuad, primitiveCylinder, primitiveSphere,
// primitiveCone, primitiveDisk).
#include "interp/numbers.hpp"
#include "interp/ops.hpp"

#include "geometry/polygon.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace proclod::interp {

using namespace ast;
using builtins::Op;

void insert_asset(Deriver& d, const std::string& path, SourceLoc loc, Shape& cur, bool lod) {
    auto asset = d.shared_.assets.get(path, loc, d.shared_.diags);
    if (!asset) {
        cur.geom = std::make_shared<Geometry>();
        return;
    }
    vec3 a = asset->bounds.size();
    vec3 s = cur.size;
    // CGA fitting: axes with zero scope size take the mean scale of the others.
    double sum = 0.0;
    int nonzero = 0;
    for (int i = 0; i < 3; ++i)
        if (s[i] > 1e-12 && a[i] > 1e-12) { sum += s[i] / a[i]; ++nonzero; }
    double mean = nonzero ? sum / nonzero : 1.0;
    vec3 k;
    for (int i = 0; i < 3; ++i) k[i] = s[i] > 1e-12 ? (a[i] > 1e-12 ? s[i] / a[i] : 1.0) : mean;
    vec3 final_size = a * k;
    for (int i = 0; i < 3; ++i)
        if (a[i] <= 1e-12) final_size[i] = s[i];
    if (path.rfind("builtin:cube", 0) == 0) {
        // The builtin cube is ordinary polygon geometry (comp can split it).
        PolyMesh pm;
        const TriMesh& t = asset->mesh;
        for (std::size_t i = 0; i + 5 < t.indices.size(); i += 6) {
            Face fc;
            for (std::uint32_t j : {t.indices[i], t.indices[i + 1], t.indices[i + 2], t.indices[i + 5]})
                fc.outer.push_back(vec3(t.positions[j]) * final_size);
            pm.faces.push_back(std::move(fc));
        }
        cur.geom = make_poly(std::move(pm));
        cur.size = final_size;
        return;
    }
    auto g = std::make_shared<Geometry>();
    g->asset = asset;
    g->asset_path = path;
    mat4 m = glm::scale(mat4(1.0), k);
    m = m * glm::translate(mat4(1.0), -asset->bounds.min);
    g->asset_xform = m;
    g->lod = lod;
    cur.geom = g;
    cur.size = final_size;
}

bool ops::insert(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    std::string path = d.eval(*st.args[0], cur, f).as_string();
    insert_asset(d, path, st.loc, cur);
    return false;
}

// ---- primitives ------------------------------------------------------------------

bool ops::primitive_cube(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    vec3 sz = cur.size;
    for (std::size_t i = 0; i < 3 && i < st.args.size(); ++i)
        if (!finite_arg(d, st, i, cur, f, sz[int(i)])) return false;
    for (int i = 0; i < 3; ++i)
        if (!(sz[i] > 0)) sz[i] = 1.0;
    cur.size = sz;
    insert_asset(d, "builtin:cube", st.loc, cur);
    return false;
}

bool ops::primitive_quad(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    double w = cur.size.x, h = cur.size.y;
    if ((st.args.size() > 0 && !finite_arg(d, st, 0, cur, f, w)) || (st.args.size() > 1 && !finite_arg(d, st, 1, cur, f, h)))
        return false;
    if (!(w > 0)) w = 1;
    if (!(h > 0)) h = 1;
    PolyMesh pm;
    pm.faces.push_back(Face{{vec3(0, 0, 0), vec3(w, 0, 0), vec3(w, h, 0), vec3(0, h, 0)}, {}});
    cur.geom = make_poly(std::move(pm));
    cur.size = vec3(w, h, 0);
    return false;
}

namespace {

/// A closed n-gon prism (cylinder/disk) or pyramid (cone) fitted to the
/// scope; a sphere is made as a cylinder.
bool round_primitive(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, Op op) {
    int nseg = 16;
    if (!st.args.empty() && op != Op::PrimitiveDisk) {
        // Segments: 3 to 256 (values beyond are clamped); NaN is an error.
        const std::optional<std::int64_t> k = to_integer(d.eval_float(*st.args[0], cur, f), 3, 256);
        if (!k) {
            d.shared_.diags.error(st.loc, "'" + st.name + "' segment count is not a number");
            return false;
        }
        nseg = int(*k);
    }
    vec3 sz = cur.size;
    for (int i = 0; i < 3; ++i)
        if (!(sz[i] > 0)) sz[i] = 1.0;
    PolyMesh base;
    Face disk;
    for (int k = 0; k < nseg; ++k) {
        double a = 2 * M_PI * k / nseg;
        disk.outer.push_back(vec3(0.5 + 0.5 * std::cos(a), 0, 0.5 - 0.5 * std::sin(a)) * vec3(sz.x, 1, sz.z));
    }
    base.faces.push_back(disk);
    PolyMesh m = op == Op::PrimitiveDisk ? base : geometry::extrude(base, vec3(0, 1, 0), sz.y);
    if (op == Op::PrimitiveCone) {
        vec3 apex(0.5 * sz.x, sz.y, 0.5 * sz.z);
        m.faces.clear();
        m.faces.push_back(Face{geometry::reversed(disk.outer), {}});
        for (int k = 0; k < nseg; ++k) m.faces.push_back(Face{{disk.outer[k], disk.outer[(k + 1) % nseg], apex}, {}});
    }
    cur.geom = make_poly(std::move(m));
    cur.size = op == Op::PrimitiveDisk ? vec3(sz.x, 0, sz.z) : sz;
    return false;
}

}  // namespace

bool ops::primitive_cylinder(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    return round_primitive(d, st, cur, f, Op::PrimitiveCylinder);
}

bool ops::primitive_sphere(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    return round_primitive(d, st, cur, f, Op::PrimitiveSphere);
}

bool ops::primitive_cone(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    return round_primitive(d, st, cur, f, Op::PrimitiveCone);
}

bool ops::primitive_disk(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    return round_primitive(d, st, cur, f, Op::PrimitiveDisk);
}

}  // namespace proclod::interp
