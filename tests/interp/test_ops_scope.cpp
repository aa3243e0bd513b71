// The scope and pivot operations (ops_scope.cpp) and the scope., pivot. and
// initialShape.origin. attributes (queries.cpp), on the CGA reference's
// examples and hand-computed cases. Each case runs one rule's operations on
// a lot's initial shape and reads the shape's frames back.
#include "grammar/parser.hpp"
#include "test_support.hpp"
#include "interp/fns.hpp"
#include "interp/interp.hpp"
#include "resolve/program.hpp"

#include "geometry/rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

using namespace proclod;
using namespace proclod::interp;

namespace {

const vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);

mat3 ry(double deg) { return geometry::euler_rotation(vec3(0, deg, 0)); }

/// A lot from its outer loop.
Lot lot_of(std::vector<vec3> pts) {
    Lot l;
    l.polygon.outer = std::move(pts);
    l.name = "probe lot";
    return l;
}

/// The W x D rectangle lot (first edge along +x from the origin, on the -z
/// side), turned by `deg` about y and moved to `at`.
Lot turned_rectangle(double w, double d, double deg, const vec3& at) {
    const mat3 r = ry(deg);
    return lot_of({at, at + r * vec3(w, 0, 0), at + r * vec3(w, 0, -d), at + r * vec3(0, 0, -d)});
}

/// The operations `ops` run on the initial shape of `lot`; the shape after them.
struct Probe {
    Diagnostics diags;
    std::unique_ptr<Program> program;
    DeriveOptions options;
    AssetLibrary assets{"."};
    std::unique_ptr<Shared> shared;
    LotResult out;
    std::unique_ptr<Deriver> d;
    Shape s;

    Probe(const std::string& ops, const Lot& lot) {
        program = build_program(parse_source("Lot --> " + ops + "\n", "probe.cga", diags), diags);
        if (!program || diags.has_errors()) return;
        // The run's state as derive() makes it; the other members start empty.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
        shared.reset(new Shared{*program, options, diags, assets});
#pragma GCC diagnostic pop
        shared->file_roots = {"."};
        d = std::make_unique<Deriver>(*shared, lot, 1, out);
        s = d->initial_;
        s.prev_origin = s.origin;  // as a rule's start sets them (center() reads them)
        s.prev_rot = s.rot;
        s.prev_size = s.size;
        const int start = program->start_rule("", diags);
        d->run_seq(program->rules[std::size_t(start)].rule->body, s, Frame{}, 0);
    }
    bool ok() const { return d && !diags.has_errors() && diags.warning_count() == 0; }
    std::string messages() const {
        std::string m;
        for (const Diagnostic& x : diags.all()) m += x.str() + "\n";
        return m;
    }
    vec3 t() { return {q(queries::scope_tx), q(queries::scope_ty), q(queries::scope_tz)}; }
    vec3 r() { return {q(queries::scope_rx), q(queries::scope_ry), q(queries::scope_rz)}; }
    vec3 pivot_p() { return {q(queries::pivot_px), q(queries::pivot_py), q(queries::pivot_pz)}; }
    vec3 pivot_o() { return {q(queries::pivot_ox), q(queries::pivot_oy), q(queries::pivot_oz)}; }
    double q(Value (*f)(Deriver&, Shape&)) { return f(*d, s).as_float(); }
    /// The world bounding box of the geometry.
    Box3 world_box() const {
        Box3 b;
        if (s.geom)
            for (const Face& f : s.geom->poly.faces)
                for (const vec3& p : f.outer) b.extend(s.origin + s.rot * p);
        return b;
    }
};

#define EXPECT_VEC(a, b, eps)                                   \
    do {                                                        \
        const vec3 a_ = (a), b_ = (b);                          \
        for (int k_ = 0; k_ < 3; ++k_)                          \
            EXPECT_NEAR(a_[k_], b_[k_], eps) << "component " << k_; \
    } while (0)

void expect_axes(const mat3& m, const vec3& x, const vec3& y, const vec3& z, double eps = 1e-9) {
    EXPECT_VEC(m[0], x, eps);
    EXPECT_VEC(m[1], y, eps);
    EXPECT_VEC(m[2], z, eps);
}

// The convert() example of the reference: a 2 x 2 lot whose pivot is turned
// so that the scope, turned by (-10, 70, 0) relative to the pivot, has the
// world orientation (-10, 23.46, 0); the scope's origin in pivot coordinates
// is (0.4, 0, -0.6) and in world coordinates (1.045, 0, 2.184).
TEST(ScopeAttributes, TheConvertExampleOfTheReference) {
    const double world_ry = 23.45978546142578, theta = world_ry - 70.0;
    const vec3 world_origin(1.0452611297369, 0, 2.183733612298965);
    const vec3 at = world_origin - ry(theta) * vec3(0.4, 0, -0.6);
    Probe p("extrude(3) t('0.2, 0, '0.7) s('0.5, '1, '0.5) r(-10, 70, 0)", turned_rectangle(2, 2, theta, at));
    ASSERT_TRUE(p.ok()) << p.messages();
    EXPECT_VEC(p.t(), vec3(0.4, 0, -0.6), 1e-9);
    EXPECT_VEC(p.r(), vec3(-10, 70, 0), 1e-9);
    EXPECT_VEC(vec3(p.s.size), vec3(1, 3, 1), 1e-9);
    EXPECT_VEC(p.s.origin, world_origin, 1e-9);
    EXPECT_VEC(geometry::euler_angles(p.s.rot), vec3(-10, world_ry, 0), 1e-9);
    EXPECT_VEC(p.pivot_p(), vec3(0.0), 1e-9);  // the initial pivot is the object frame
    EXPECT_VEC(p.pivot_o(), vec3(0.0), 1e-9);
}

// The t() example: t(2, 0, 0) r(0, 30, 0) t('2, 0, 0) on a unit cube.
TEST(Translate, AlongTheTurnedScopeAxes) {
    Probe p("extrude(1) t(2, 0, 0) r(0, 30, 0) t('2, 0, 0)", turned_rectangle(1, 1, 0, vec3(0.0)));
    ASSERT_TRUE(p.ok()) << p.messages();
    const double c = std::cos(M_PI / 6);
    EXPECT_VEC(p.t(), vec3(2 + 2 * c, 0, -1 - 1), 1e-9);  // the initial scope starts at z = -1
    EXPECT_VEC(p.r(), vec3(0, 30, 0), 1e-9);
    // The scope.ty example: t(0, 10, 0) adds 10.
    Probe q("extrude(1) t(0, 10, 0)", turned_rectangle(1, 1, 0, vec3(0.0)));
    EXPECT_NEAR(q.t().y, 10.0, 1e-12);
    EXPECT_NEAR(q.q(queries::scope_elevation), 10.0, 1e-12);
}

// r() turns about the pivot's axes in xyz order (CGA's Euler angles: about
// the fixed x axis, then y, then z), not about the scope's turned axes.
TEST(Rotate, RTurnsAboutThePivotAxesXFirst) {
    const Lot lot = turned_rectangle(1, 3, 0, vec3(0.0));
    Probe two("extrude(2) r(0, 90, 0) r(90, 0, 0)", lot);
    ASSERT_TRUE(two.ok()) << two.messages();
    expect_axes(two.s.rot, Y, Z, X);  // y by 90, then x by 90 about the pivot's x
    EXPECT_VEC(two.r(), vec3(90, 0, 90), 1e-9);
    Probe one("extrude(2) r(90, 90, 0)", lot);
    expect_axes(one.s.rot, -Z, X, -Y);  // x by 90 first, then y by 90
    EXPECT_VEC(one.r(), vec3(90, 90, 0), 1e-9);
    // r(scopeCenter, ...) keeps the centre (0.5, 1, -1.5) of the 1 x 2 x 3 scope.
    Probe c("extrude(2) r(scopeCenter, 0, 90, 0)", lot);
    EXPECT_VEC(c.s.origin, vec3(-1, 0, -1), 1e-9);
    EXPECT_VEC(c.s.origin + c.s.rot * (c.s.size * 0.5), vec3(0.5, 1, -1.5), 1e-9);
    Probe o("extrude(2) r(scopeOrigin, 0, 90, 0)", lot);
    EXPECT_VEC(o.s.origin, vec3(0, 0, -3), 1e-9);
    // rotateScope turns the scope about the pivot's axes and refits it; the geometry stays.
    Probe rs("extrude(2) r(0, 0, 30) rotateScope(0, 90, 0)", lot);
    Probe before("extrude(2) r(0, 0, 30)", lot);
    const mat3 expected = ry(90) * geometry::euler_rotation(vec3(0, 0, 30));
    for (int k = 0; k < 3; ++k) EXPECT_VEC(rs.s.rot[k], expected[k], 1e-9);
    EXPECT_VEC(rs.world_box().min, before.world_box().min, 1e-9);
    EXPECT_VEC(rs.world_box().max, before.world_box().max, 1e-9);
}

// translate and rotate in each frame, on a lot turned by 30 degrees at (10, 0, 5).
TEST(Rotate, TranslateAndRotateInEachFrame) {
    const vec3 at(10, 0, 5);
    const Lot lot = turned_rectangle(4, 2, 30, at);
    const double c = std::cos(M_PI / 6), s = 0.5;
    auto run = [&](const std::string& ops) {
        auto p = std::make_unique<Probe>(ops, lot);
        EXPECT_TRUE(p->ok()) << ops << "\n" << p->messages();
        return p;
    };
    // The initial scope starts 2 m before the first vertex along z.
    EXPECT_VEC(run("s('1, '1, '1)")->t(), vec3(0, 0, -2), 1e-9);
    EXPECT_VEC(run("translate(rel, world, 2, 0, 0)")->t(), vec3(2 * c, 0, -2 + 2 * s), 1e-9);
    EXPECT_VEC(run("translate(rel, object, 2, 0, 0)")->t(), vec3(2, 0, -2), 1e-9);
    EXPECT_VEC(run("translate(rel, pivot, 2, 0, 0)")->t(), vec3(2, 0, -2), 1e-9);
    EXPECT_VEC(run("translate(abs, world, 1, 2, 3)")->s.origin, vec3(1, 2, 3), 1e-9);
    EXPECT_VEC(run("translate(abs, pivot, 1, 2, 3)")->t(), vec3(1, 2, 3), 1e-9);
    EXPECT_VEC(run("translate(abs, object, 1, 2, 3)")->s.origin, at + ry(30) * vec3(1, 2, 3), 1e-9);
    EXPECT_VEC(run("translate(rel, scope, 1, 0, 0)")->t(), vec3(1, 0, -2), 1e-9);
    EXPECT_VEC(run("translate(abs, scope, 1, 0, 0)")->t(), vec3(1, 0, -2), 1e-9);
    // rotate turns about the scope's origin, whatever the frame of its axes.
    auto w = run("t(100, 0, 0) rotate(rel, world, 0, 90, 0)");
    EXPECT_VEC(w->t(), vec3(100, 0, -2), 1e-9);
    EXPECT_VEC(w->r(), vec3(0, 90, 0), 1e-9);
    for (int k = 0; k < 3; ++k) EXPECT_VEC(w->s.rot[k], ry(120)[k], 1e-9);  // 30 + 90 about the world's y
    // abs sets the orientation in the frame; rel adds to it.
    auto a = run("r(0, 10, 0) rotate(abs, world, 0, 90, 0)");
    EXPECT_VEC(geometry::euler_angles(a->s.rot), vec3(0, 90, 0), 1e-9);
    EXPECT_VEC(a->r(), vec3(0, 60, 0), 1e-9);
    EXPECT_VEC(run("r(0, 10, 0) rotate(abs, pivot, 10, 20, 30)")->r(), vec3(10, 20, 30), 1e-9);
    EXPECT_VEC(run("rotate(rel, object, 0, 45, 0) rotate(rel, object, 0, 45, 0)")->r(), vec3(0, 90, 0), 1e-9);
    EXPECT_VEC(run("rotate(rel, scope, 0, 0, 20) rotate(abs, scope, 0, 0, 20)")->r(), vec3(0, 0, 40), 1e-9);
    // The rotate() example: extrude, t, s, then rotate(abs, world, 0, 90, 0).
    auto e = run("extrude(10) t('0.2, 0, '0.3) s('0.5, '1, '0.5) rotate(abs, world, 0, 90, 0)");
    EXPECT_VEC(geometry::euler_angles(e->s.rot), vec3(0, 90, 0), 1e-9);
    EXPECT_VEC(e->s.origin, at + ry(30) * vec3(0.8, 0, -1.4), 1e-9);
    EXPECT_VEC(vec3(e->s.size), vec3(2, 10, 1), 1e-9);
    // initialShape.origin: the lot's first vertex, turned by 30 degrees.
    EXPECT_NEAR(e->q(queries::initial_shape_origin_px), 10.0, 1e-12);
    EXPECT_NEAR(e->q(queries::initial_shape_origin_pz), 5.0, 1e-12);
    EXPECT_NEAR(e->q(queries::initial_shape_origin_oy), 30.0, 1e-9);
    EXPECT_NEAR(e->q(queries::initial_shape_origin_ox), 0.0, 1e-12);
}

// setPivot on the 2 x 3 x 4 box at (0, 0, -4): the corners of the reference's
// guide, the axes it draws, zero scope.t and scope.r, the box kept.
TEST(SetPivot, CornersAndAxisMaps) {
    const Lot lot = turned_rectangle(2, 4, 0, vec3(0.0));
    struct Case {
        const char* map;
        int corner;
        vec3 origin, x, y, z, size;
    };
    const Case cases[] = {
        {"xyz", 0, {0, 0, -4}, X, Y, Z, {2, 3, 4}},    {"xyz", 1, {2, 0, -4}, Z, Y, -X, {4, 3, 2}},
        {"xyz", 2, {2, 0, 0}, -X, Y, -Z, {2, 3, 4}},   {"xyz", 3, {0, 0, 0}, -Z, Y, X, {4, 3, 2}},
        {"xyz", 4, {0, 3, -4}, Z, -Y, X, {4, 3, 2}},   {"xyz", 5, {2, 3, -4}, -X, -Y, Z, {2, 3, 4}},
        {"xyz", 6, {2, 3, 0}, -Z, -Y, -X, {4, 3, 2}},  {"xyz", 7, {0, 3, 0}, X, -Y, -Z, {2, 3, 4}},
        {"yzx", 0, {0, 0, -4}, Z, X, Y, {4, 2, 3}},    {"yzx", 1, {2, 0, -4}, -X, Z, Y, {2, 4, 3}},
        {"zxy", 0, {0, 0, -4}, Y, Z, X, {3, 4, 2}},    {"zxy", 4, {0, 3, -4}, -Y, X, Z, {3, 2, 4}},
        // An odd map: the third axis is the cross product (out of the box, negative size).
        {"xzy", 0, {0, 0, -4}, X, -Z, Y, {2, -4, 3}},  {"yxz", 0, {0, 0, -4}, Y, X, -Z, {3, 2, -4}},
        {"zyx", 0, {0, 0, -4}, -Z, Y, X, {-4, 3, 2}},
    };
    Probe before("extrude(3)", lot);
    for (const Case& c : cases) {
        const std::string ops = std::string("extrude(3) setPivot(") + c.map + ", " + std::to_string(c.corner) + ")";
        Probe p(ops, lot);
        ASSERT_TRUE(p.ok()) << ops << "\n" << p.messages();
        SCOPED_TRACE(ops);
        EXPECT_VEC(p.s.origin, c.origin, 1e-9);
        expect_axes(p.s.rot, c.x, c.y, c.z);
        EXPECT_VEC(vec3(p.s.size), c.size, 1e-9);
        EXPECT_VEC(p.t(), vec3(0.0), 1e-9);
        EXPECT_VEC(p.r(), vec3(0.0), 1e-9);
        EXPECT_VEC(p.pivot_p(), c.origin, 1e-9);  // the object frame is the world's here
        EXPECT_VEC(p.world_box().min, before.world_box().min, 1e-9);
        EXPECT_VEC(p.world_box().max, before.world_box().max, 1e-9);
    }
    Probe six("extrude(3) setPivot(xyz, 6)", lot);
    EXPECT_VEC(six.pivot_o(), vec3(180, 90, 0), 1e-9);
    // A later r() turns about the new pivot's axes.
    Probe r("extrude(3) setPivot(xyz, 1) r(0, 90, 0)", lot);
    EXPECT_VEC(r.r(), vec3(0, 90, 0), 1e-9);
    expect_axes(r.s.rot, X, Y, Z);  // the pivot's y is the world's: (Z, Y, -X) turned by y 90
}

TEST(SetPivot, BadCornerIsAnErrorAtTheArgument) {
    const Lot lot = turned_rectangle(2, 4, 0, vec3(0.0));
    Probe p("extrude(3) setPivot(xyz, 8)", lot);
    EXPECT_TRUE(p.diags.has_errors());
    EXPECT_NE(p.messages().find("probe.cga:1:34: error: setPivot corner index must be in 0..7, not 8"),
              std::string::npos)
        << p.messages();
    Probe m("extrude(3) setPivot(xyz, -1)", lot);
    EXPECT_TRUE(m.diags.has_errors());
}

// mirrorScope flips the scope within its box: the origin to the far face,
// the size negative; the geometry and the pivot stay.
TEST(MirrorScope, FlipsTheScopeNotTheGeometry) {
    const Lot lot = turned_rectangle(2, 4, 0, vec3(0.0));
    Probe before("extrude(3)", lot);
    Probe p("extrude(3) mirrorScope(true, false, true)", lot);
    ASSERT_TRUE(p.ok()) << p.messages();
    EXPECT_VEC(p.s.origin, vec3(2, 0, 0), 1e-9);
    EXPECT_VEC(vec3(p.s.size), vec3(-2, 3, -4), 1e-9);
    EXPECT_VEC(p.t(), vec3(2, 0, 0), 1e-9);
    EXPECT_VEC(p.world_box().min, before.world_box().min, 1e-9);
    EXPECT_VEC(p.world_box().max, before.world_box().max, 1e-9);
    Probe none("extrude(3) mirrorScope(false, false, false)", lot);
    EXPECT_VEC(none.s.origin, before.s.origin, 1e-12);
}

TEST(AlignScopeToAxes, AllAxesOrOne) {
    const Lot lot = turned_rectangle(1, 3, 0, vec3(0.0));
    // The 1 x 2 x 3 box turned by z 90 about (0, 0, -3) spans x -2..0, y 0..1, z -3..0.
    Probe all("extrude(2) r(0, 0, 90) alignScopeToAxes()", lot);
    ASSERT_TRUE(all.ok()) << all.messages();
    expect_axes(all.s.rot, X, Y, Z);
    EXPECT_VEC(all.s.origin, vec3(-2, 0, -3), 1e-9);
    EXPECT_VEC(vec3(all.s.size), vec3(2, 1, 3), 1e-9);
    EXPECT_VEC(all.t(), vec3(0.0), 1e-9);
    EXPECT_VEC(all.r(), vec3(0.0), 1e-9);
    EXPECT_VEC(all.pivot_p(), vec3(-2, 0, -3), 1e-9);
    EXPECT_VEC(all.pivot_o(), vec3(0.0), 1e-9);
    Probe wxyz("extrude(2) r(0, 0, 90) alignScopeToAxes(world.xyz)", lot);
    EXPECT_VEC(wxyz.s.origin, vec3(-2, 0, -3), 1e-9);
    // y: the scope's x projected onto the xz plane.
    Probe y("extrude(2) rotate(abs, world, 20, 30, 0) alignScopeToAxes(y)", lot);
    ASSERT_TRUE(y.ok()) << y.messages();
    EXPECT_VEC(y.pivot_o(), vec3(0, 30, 0), 1e-9);
    EXPECT_VEC(y.r(), vec3(0.0), 1e-9);
    EXPECT_VEC(y.t(), vec3(0.0), 1e-9);
    Probe wy("extrude(2) rotate(abs, world, 20, 30, 0) alignScopeToAxes(world.y)", lot);
    EXPECT_VEC(wy.pivot_o(), vec3(0, 30, 0), 1e-9);
    // x: the scope's z projected onto the yz plane.
    Probe x("extrude(2) rotate(abs, world, 0, 30, 20) alignScopeToAxes(world.x)", lot);
    ASSERT_TRUE(x.ok()) << x.messages();
    const double alpha = -glm::degrees(std::atan2(0.5 * std::sin(glm::radians(20.0)), std::cos(M_PI / 6)));
    EXPECT_VEC(x.pivot_o(), vec3(alpha, 0, 0), 1e-9);
    // z: the scope's x projected onto the xy plane.
    Probe z("extrude(2) rotate(abs, world, 20, 0, 30) alignScopeToAxes(z)", lot);
    EXPECT_VEC(z.pivot_o(), vec3(0, 0, 30), 1e-9);
    Probe o("extrude(2) r(0, 0, 90) alignScopeToAxes(object.xyz)", lot);
    EXPECT_TRUE(o.ok()) << o.messages();
    EXPECT_VEC(o.s.origin, vec3(-2, 0, -3), 1e-9);
}

// alignScopeToAxes relative to a turned object frame.
TEST(AlignScopeToAxes, ObjectAxesOfATurnedLot) {
    const Lot lot = turned_rectangle(4, 2, 30, vec3(10, 0, 5));
    Probe o("extrude(2) alignScopeToAxes() alignScopeToAxes(object.xyz)", lot);
    ASSERT_TRUE(o.ok()) << o.messages();
    EXPECT_VEC(o.pivot_o(), vec3(0.0), 1e-9);
    EXPECT_VEC(geometry::euler_angles(o.s.rot), vec3(0, 30, 0), 1e-9);
    EXPECT_VEC(vec3(o.s.size), vec3(4, 2, 2), 1e-9);
}

TEST(AlignScopeToGeometry, FaceAndEdgeIndicesAndSelectors) {
    const Lot lot = turned_rectangle(2, 4, 0, vec3(0.0));
    // Edge 1 of the lot runs from (2, 0, 0) to (2, 0, -4).
    Probe e1("alignScopeToGeometry(yUp, 0, 1)", lot);
    ASSERT_TRUE(e1.ok()) << e1.messages();
    expect_axes(e1.s.rot, -Z, Y, X);
    EXPECT_VEC(e1.s.origin, vec3(0.0), 1e-9);
    EXPECT_VEC(vec3(e1.s.size), vec3(4, 0, 2), 1e-9);
    EXPECT_VEC(e1.pivot_p(), vec3(2, 0, 0), 1e-9);  // the pivot at the edge's first vertex
    EXPECT_VEC(e1.pivot_o(), vec3(0, 90, 0), 1e-9);
    EXPECT_VEC(e1.t(), vec3(0, 0, -2), 1e-9);
    EXPECT_VEC(e1.r(), vec3(0.0), 1e-9);
    // Negative indices count from the end: face -1 is face 0, edge -1 is edge 3.
    Probe last("alignScopeToGeometry(yUp, -1, -1)", lot);
    ASSERT_TRUE(last.ok()) << last.messages();
    expect_axes(last.s.rot, Z, Y, -X);
    EXPECT_VEC(last.pivot_p(), vec3(0, 0, -4), 1e-9);
    EXPECT_VEC(last.s.origin, vec3(2, 0, -4), 1e-9);
    EXPECT_VEC(last.t(), vec3(0, 0, -2), 1e-9);
    EXPECT_VEC(last.pivot_o(), vec3(0, -90, 0), 1e-9);
    Probe wrap("alignScopeToGeometry(yUp, 5, 7)", lot);  // 5 mod 1 = 0, 7 mod 4 = 3
    expect_axes(wrap.s.rot, Z, Y, -X);
    // zUp: the face normal becomes z, y = z cross x.
    Probe zup("alignScopeToGeometry(zUp, 0, 0)", lot);
    expect_axes(zup.s.rot, X, -Z, Y);
    EXPECT_VEC(vec3(zup.s.size), vec3(2, 4, 0), 1e-9);
    EXPECT_VEC(zup.pivot_o(), vec3(-90, 0, 0), 1e-9);
    // longest: the first of the longest edges (edge 1); largest: the largest face.
    Probe longest("alignScopeToGeometry(yUp, largest, longest)", lot);
    ASSERT_TRUE(longest.ok()) << longest.messages();
    expect_axes(longest.s.rot, -Z, Y, X);
    // On a box: the largest faces are the 4 x 3 sides; their longest edges run along z.
    Probe box("extrude(3) alignScopeToGeometry(yUp, largest, longest)", lot);
    ASSERT_TRUE(box.ok()) << box.messages();
    EXPECT_NEAR(std::fabs(box.s.rot[0].z), 1.0, 1e-9);
    EXPECT_NEAR(std::fabs(box.s.rot[1].x), 1.0, 1e-9);
    EXPECT_VEC(vec3(box.s.size), vec3(4, 2, 3), 1e-9);
}

TEST(AlignScopeToGeometry, WorldLowestEdgeOfASlopedFace) {
    // A face rising along x: edge 3, from (0, 0, -4) to (0, 0, 0), is the lowest.
    const Lot slope = lot_of({{0, 0, 0}, {2, 1, 0}, {2, 1, -4}, {0, 0, -4}});
    for (const char* ops : {"alignScopeToGeometry(yUp, 0, world.lowest)",
                            "alignScopeToGeometry(yUp, any, world.lowest)",
                            "alignScopeToGeometry(yUp, world.lowest, world.lowest)"}) {
        Probe p(ops, slope);
        ASSERT_TRUE(p.ok()) << ops << "\n" << p.messages();
        SCOPED_TRACE(ops);
        EXPECT_VEC(p.s.rot[0], Z, 1e-9);
        EXPECT_VEC(p.s.pivot_origin, vec3(0, 0, -4), 1e-9);
        EXPECT_GT(p.s.rot[1].y, 0.8);  // y along the face's upward normal
    }
    // The reference's roof example: zUp with any and world.lowest puts y up the slope.
    Probe roof("alignScopeToGeometry(zUp, any, world.lowest)", slope);
    ASSERT_TRUE(roof.ok()) << roof.messages();
    EXPECT_VEC(roof.s.rot[0], Z, 1e-9);
    EXPECT_VEC(roof.s.rot[1], vec3(2, 1, 0) / std::sqrt(5.0), 1e-9);
    EXPECT_VEC(roof.s.rot[2], vec3(-1, 2, 0) / std::sqrt(5.0), 1e-9);
    EXPECT_VEC(vec3(roof.s.size), vec3(4, std::sqrt(5.0), 0), 1e-9);
    Probe any("alignScopeToGeometry(yUp, any, longest)", slope);
    EXPECT_VEC(any.s.pivot_origin, vec3(2, 1, 0), 1e-9);  // edge 1, the first 4 m edge
}

TEST(AlignScopeToGeometry, AnyWithAnEdgeIndexIsAnError) {
    Probe p("alignScopeToGeometry(yUp, any, 0)", turned_rectangle(2, 4, 0, vec3(0.0)));
    EXPECT_TRUE(p.diags.has_errors());
    EXPECT_NE(p.messages().find("'any' needs an edge selector"), std::string::npos) << p.messages();
}

TEST(AlignScopeToGeometryBBox, TurnsTwoAxesToTheSmallestRectangle) {
    // A 4 x 2 rectangle turned by 30 degrees whose first edge is a short side:
    // the initial scope's x runs along the 2 m side.
    const mat3 r = ry(30);
    const vec3 at(3, 0, 1);
    const Lot lot = lot_of({at + r * vec3(4, 0, 0), at + r * vec3(4, 0, -2), at + r * vec3(0, 0, -2), at});
    Probe before("s('1, '1, '1)", lot);
    EXPECT_VEC(vec3(before.s.size), vec3(2, 0, 4), 1e-9);
    Probe p("alignScopeToGeometryBBox(xz)", lot);
    ASSERT_TRUE(p.ok()) << p.messages();
    EXPECT_VEC(vec3(p.s.size), vec3(4, 0, 2), 1e-9);  // x along the longer side
    for (int k = 0; k < 3; ++k) EXPECT_VEC(p.s.rot[k], r[k], 1e-9);
    EXPECT_VEC(p.s.origin, at + r * vec3(0, 0, -2), 1e-9);
    EXPECT_VEC(p.t(), vec3(0.0), 1e-9);  // the pivot at the scope's origin
    EXPECT_VEC(p.r(), vec3(0.0), 1e-9);
    // zx: z along the longer side (x of the 4 x 2 lot), y fixed.
    Probe zx("alignScopeToGeometryBBox(zx)", turned_rectangle(4, 2, 0, vec3(0.0)));
    ASSERT_TRUE(zx.ok()) << zx.messages();
    expect_axes(zx.s.rot, -Z, Y, X);
    EXPECT_VEC(vec3(zx.s.size), vec3(2, 0, 4), 1e-9);
    EXPECT_VEC(zx.s.origin, vec3(0.0), 1e-9);
    // xy on the lot (all its points in the xz plane of the scope: the
    // rectangle seen along z is a segment): x stays along the long side.
    Probe xy("alignScopeToGeometryBBox(xy)", turned_rectangle(4, 2, 0, vec3(0.0)));
    ASSERT_TRUE(xy.ok()) << xy.messages();
    EXPECT_VEC(xy.s.rot[0], X, 1e-9);
    EXPECT_VEC(xy.s.rot[2], Z, 1e-9);
}

// Operations that never touch the pivot keep it: split pieces and extrusions
// read scope.t relative to the lot's pivot.
TEST(ScopeAttributes, OtherOperationsKeepThePivot) {
    const Lot lot = turned_rectangle(4, 2, 30, vec3(10, 0, 5));
    Probe p("extrude(5) s('0.5, '1, '1) center(x)", lot);
    ASSERT_TRUE(p.ok()) << p.messages();
    EXPECT_VEC(p.t(), vec3(1, 0, -2), 1e-9);
    EXPECT_VEC(p.pivot_p(), vec3(0.0), 1e-9);
    EXPECT_VEC(p.r(), vec3(0.0), 1e-9);
}

}  // namespace

namespace {

/// The value of `expr` on the shape after `ops` (read back as the x size
/// that s(expr, '1, '1) sets).
double value_after(const std::string& ops, const std::string& expr, const Lot& lot) {
    Probe p(ops + " s(" + expr + ", '1, '1)", lot);
    EXPECT_TRUE(p.ok()) << ops << " / " << expr << "\n" << p.messages();
    return p.s.size.x;
}

// The convert() example of the reference, printed values and all.
TEST(Convert, TheReferenceExample) {
    const double world_ry = 23.45978546142578, theta = world_ry - 70.0;
    const vec3 world_origin(1.0452611297369, 0, 2.183733612298965);
    const Lot lot = turned_rectangle(2, 2, theta, world_origin - ry(theta) * vec3(0.4, 0, -0.6));
    const std::string ops = "extrude(3) t('0.2, 0, '0.7) s('0.5, '1, '0.5) r(-10, 70, 0)";
    EXPECT_NEAR(value_after(ops, "convert(x, scope, world, pos, 0, 0, 0)", lot), 1.0452611297369, 1e-9);
    EXPECT_NEAR(value_after(ops, "convert(scope, world, pos, [0, 0, 0])[2]", lot), 2.183733612298965, 1e-9);
    EXPECT_NEAR(value_after(ops, "convert(scope, pivot, pos, [0, 0, 0])[0]", lot), 0.4, 1e-9);
    EXPECT_NEAR(value_after(ops, "convert(scope, pivot, pos, [0, 0, 0])[2]", lot), -0.6, 1e-9);
    EXPECT_NEAR(value_after(ops, "convert(scope, world, orient, [0, 0, 0])[0]", lot), -10.0, 1e-9);
    EXPECT_NEAR(value_after(ops, "convert(scope, world, orient, [0, 0, 0])[1]", lot), world_ry, 1e-9);
    EXPECT_NEAR(value_after(ops, "convert(y, scope, world, orient, 0, 0, 0)", lot), world_ry, 1e-9);
    // The scope centre: scope.s/2 in scope coordinates (the size does not scale them).
    const vec3 c = world_origin + ry(theta) * geometry::euler_rotation(vec3(-10, 70, 0)) * vec3(0.5, 1.5, 0.5);
    EXPECT_NEAR(value_after(ops, "convert(z, scope, world, pos, scope.sx/2, scope.sy/2, scope.sz/2)", lot), c.z, 1e-9);
}

TEST(Convert, RoundTripsAndArity) {
    const Lot lot = turned_rectangle(4, 2, 30, vec3(10, 0, 5));
    const std::string round_trip = "convert(object, world, pos, convert(world, object, pos, [3, 4, 5]))[0]";
    EXPECT_NEAR(value_after("r(0, 20, 0)", round_trip, lot), 3.0, 1e-9);
    EXPECT_NEAR(value_after("r(0, 20, 0)", "convert(y, world, pivot, orient, 0, 50, 0)", lot), 20.0, 1e-9);
    EXPECT_NEAR(value_after("r(0, 20, 0)", "convert(y, world, scope, orient, 0, 50, 0)", lot), 0.0, 1e-9);
    Probe bad("s(convert(scope, world, pos), '1, '1)", lot);
    EXPECT_TRUE(bad.diags.has_errors());
}

TEST(SetScope, WritesTRAndS) {
    const Lot lot = turned_rectangle(4, 2, 30, vec3(10, 0, 5));
    Probe rz("extrude(1) set(scope.rz, 87.3)", lot);  // the reference's example
    ASSERT_TRUE(rz.ok()) << rz.messages();
    EXPECT_VEC(rz.r(), vec3(0, 0, 87.3), 1e-9);
    Probe tx("extrude(1) set(scope.tx, 5) set(scope.ty, scope.ty + 1)", lot);
    EXPECT_VEC(tx.t(), vec3(5, 1, -2), 1e-9);
    Probe sx("extrude(10) set(scope.sx, 1)", lot);
    EXPECT_VEC(vec3(sx.s.size), vec3(1, 10, 2), 1e-9);
    EXPECT_NEAR(sx.world_box().size().y, 10.0, 1e-9);
    Probe el("set(scope.elevation, 3)", lot);
    EXPECT_TRUE(el.diags.has_errors());
}

}  // namespace

namespace {

// comp(f) puts each component's pivot at its face's first vertex with the
// face's axes: r() then turns a wall about its own normal.
TEST(CompPivot, RTurnsAComponentAboutItsFaceNormal) {
    const auto r = test::derive_text("Lot --> extrude(3) comp(f) { right : r(scopeCenter, 0, 0, 90) F. }",
                                     {rectangle_lot(2, 4)});
    ASSERT_EQ(r.errors, 0) << r.messages;
    ASSERT_EQ(r.model.leaves.size(), 1u);
    const Leaf& l = r.model.leaves[0];
    ASSERT_GE(l.mesh, 0);
    Box3 b;
    for (const glm::vec3& p : r.model.meshes[std::size_t(l.mesh)].positions)
        b.extend(vec3(l.transform * glm::vec4(p, 1.0f)));
    // The 4 x 3 wall at x = 2, turned in its plane about its centre (2, 1.5, -2).
    EXPECT_NEAR(b.size().x, 0.0, 1e-5);
    EXPECT_NEAR(b.size().y, 4.0, 1e-5);
    EXPECT_NEAR(b.size().z, 3.0, 1e-5);
    EXPECT_NEAR(b.min.x, 2.0, 1e-5);
    EXPECT_NEAR((b.min.y + b.max.y) / 2, 1.5, 1e-5);
    EXPECT_NEAR((b.min.z + b.max.z) / 2, -2.0, 1e-5);
}

}  // namespace

namespace {

// set(pivot.*) moves or turns the pivot in object coordinates; the scope,
// given relative to it, goes along (scope.t and scope.r keep their values).
TEST(SetScope, PivotCarriesTheScope) {
    const Lot lot = turned_rectangle(4, 2, 30, vec3(10, 0, 5));
    Probe p("extrude(1) r(0, 10, 0) set(pivot.px, 3) set(pivot.oy, 90)", lot);
    ASSERT_TRUE(p.ok()) << p.messages();
    EXPECT_VEC(p.pivot_p(), vec3(3, 0, 0), 1e-9);
    EXPECT_VEC(p.pivot_o(), vec3(0, 90, 0), 1e-9);
    EXPECT_VEC(p.t(), vec3(0, 0, -2), 1e-9);
    EXPECT_VEC(p.r(), vec3(0, 10, 0), 1e-9);
    EXPECT_VEC(p.s.pivot_origin, vec3(10, 0, 5) + ry(30) * vec3(3, 0, 0), 1e-9);
    for (int k = 0; k < 3; ++k) EXPECT_VEC(p.s.rot[k], ry(130)[k], 1e-9);  // 30 + 90 + 10
    Probe bad("set(pivot.sx, 1)", lot);
    EXPECT_TRUE(bad.diags.has_errors());
}

}  // namespace

namespace {

Box3 leaf_world_box(const Model& m, const Leaf& l) {
    Box3 b;
    if (l.mesh >= 0)
        for (const glm::vec3& p : m.meshes[std::size_t(l.mesh)].positions)
            b.extend(vec3(l.transform * glm::vec4(p, 1.0f)));
    return b;
}

// The r() examples of the reference: slices of an 18 m mass on the 20 x 30
// lot turned by 360 * split.index / split.total about y, around each slice's
// scope origin (0, 2i, -30) or its centre (10, 2i + 1, -15).
TEST(Rotate, TheReferenceSliceExamples) {
    for (const bool center : {false, true}) {
        const std::string r = center ? "r(scopeCenter, 0, 360 * split.index / split.total, 0)"
                                     : "r(0, 360 * split.index / split.total, 0)";
        const auto d = test::derive_text("Lot --> extrude(18) split(y) { 2 : " + r + " X. }*", {rectangle_lot(20, 30)});
        ASSERT_EQ(d.errors, 0) << d.messages;
        ASSERT_EQ(d.model.leaves.size(), 9u);
        for (std::size_t i = 0; i < 9; ++i) {
            SCOPED_TRACE(testing::Message() << (center ? "scopeCenter" : "scopeOrigin") << " slice " << i);
            const mat3 turn = ry(40.0 * double(i));
            const vec3 pivot = center ? vec3(10, 2.0 * double(i) + 1, -15) : vec3(0, 2.0 * double(i), -30);
            // The slice's corner relative to the point it turns about.
            const vec3 from = center ? vec3(-10, -1, -15) : vec3(0.0);
            Box3 expected;
            for (int c = 0; c < 8; ++c)
                expected.extend(pivot + turn * (from + vec3((c & 1) ? 20 : 0, (c & 2) ? 2 : 0, (c & 4) ? 30 : 0)));
            const Box3 b = leaf_world_box(d.model, d.model.leaves[i]);
            EXPECT_VEC(b.min, expected.min, 1e-4);
            EXPECT_VEC(b.max, expected.max, 1e-4);
        }
    }
}

}  // namespace
