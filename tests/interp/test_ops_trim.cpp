// Trim planes: comp(f) ':' makes them at shared edges, set(trim.*) switches
// them, trim(), i() and the primitives cut with them (the CGA reference's
// comp, trim and trim-attribute pages, hand computed).
#include "interp/ops.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace proclod;

namespace {

using Result = test::Derived;

Result run(const std::string& src, std::vector<Lot> lots = {rectangle_lot(20, 30)}) {
    return test::derive_text(src, lots);
}

Box3 box_named(const Result& r, const std::string& name, std::size_t* triangles = nullptr) {
    Box3 b;
    std::size_t n = 0, tris = 0;
    for (const Leaf& l : r.model.leaves) {
        if (r.model.names[l.rule] != name || l.mesh < 0) continue;
        ++n;
        const TriMesh& m = r.model.meshes[std::size_t(l.mesh)];
        tris += m.triangle_count();
        for (const glm::vec3& p : m.positions) b.extend(vec3(l.transform * glm::vec4(p, 1.0f)));
    }
    EXPECT_EQ(n, 1u) << "leaves named " << name << "\n" << r.messages;
    if (triangles) *triangles = tris;
    return b;
}

constexpr double kEps = 1e-4;

// The front face of the 20 x 30 x 10 box lies at z = 0, x in [0, 20], y in
// [0, 10], its frame the world's. A 30 x 14 x 2 cube centred on it spans
// x in [-5, 25], y in [-2, 12], z in [-1, 1]. The vertical trim planes at
// its side edges bisect the 90 degree corners: the kept part is
// -z <= x <= 20 + z, so x in [-1, 21].
const std::string kBox = "Lot --> extrude(10) comp(f) { front : X }\n";
const std::string kCube = "X --> s(30, 14, 2) center(xyz) primitiveCube() C.\n";

}  // namespace

TEST(TrimOps, PrimitivesAreMitredByVerticalPlanes) {
    std::size_t tris = 0;
    Result r = run(kBox + kCube);
    EXPECT_EQ(r.errors, 0) << r.messages;
    Box3 b = box_named(r, "C", &tris);
    EXPECT_NEAR(b.min.x, -1, kEps);
    EXPECT_NEAR(b.max.x, 21, kEps);
    EXPECT_NEAR(b.min.y, -2, kEps);  // horizontal planes are off by default
    EXPECT_NEAR(b.max.y, 12, kEps);
    EXPECT_NEAR(b.min.z, -1, kEps);
    EXPECT_NEAR(b.max.z, 1, kEps);
    EXPECT_EQ(tris, 12u);  // still six quads: the cut ends replace the old ends
}

TEST(TrimOps, HorizontalPlanesWhenSwitchedOn) {
    // set(trim.horizontal, true) before the comp: the top and bottom edges
    // mitre too: -z <= y <= 10 + z, so y in [-1, 11].
    Result r = run("Lot --> extrude(10) set(trim.horizontal, true) comp(f) { front : X }\n" + kCube);
    Box3 b = box_named(r, "C");
    EXPECT_NEAR(b.min.x, -1, kEps);
    EXPECT_NEAR(b.max.x, 21, kEps);
    EXPECT_NEAR(b.min.y, -1, kEps);
    EXPECT_NEAR(b.max.y, 11, kEps);
}

TEST(TrimOps, VerticalPlanesSwitchedOffBeforeTheInsert) {
    Result r = run(kBox + "X --> s(30, 14, 2) center(xyz) set(trim.vertical, false) primitiveCube() C.\n");
    Box3 b = box_named(r, "C");
    EXPECT_NEAR(b.min.x, -5, kEps);
    EXPECT_NEAR(b.max.x, 25, kEps);
}

TEST(TrimOps, OnlyTheSeparatingOperatorMakesPlanes) {
    Result r = run("Lot --> extrude(10) comp(f) { front = X }\n" + kCube);
    Box3 b = box_named(r, "C");
    EXPECT_NEAR(b.min.x, -5, kEps);
    EXPECT_NEAR(b.max.x, 25, kEps);
}

TEST(TrimOps, TrimCutsTheShapesOwnGeometry) {
    // The face widened to 30 and centred, extruded 2 out of the facade:
    // z in [0, 2]; trim() keeps -z <= x <= 20 + z, so x in [-2, 22].
    Result r = run(kBox + "X --> s(30, '1, '1) center(x) extrude(2) trim() T.\n");
    EXPECT_EQ(r.errors, 0) << r.messages;
    Box3 b = box_named(r, "T");
    EXPECT_NEAR(b.min.x, -2, kEps);
    EXPECT_NEAR(b.max.x, 22, kEps);
    EXPECT_NEAR(b.min.z, 0, kEps);
    EXPECT_NEAR(b.max.z, 2, kEps);
    // Without trim() nothing is cut.
    Result r2 = run(kBox + "X --> s(30, '1, '1) center(x) extrude(2) T.\n");
    Box3 b2 = box_named(r2, "T");
    EXPECT_NEAR(b2.min.x, -5, kEps);
    EXPECT_NEAR(b2.max.x, 25, kEps);
}

TEST(TrimOps, GeometryInsideThePlanesIsKeptAsIs) {
    // A window-sized cube within the face: no plane cuts it.
    std::size_t tris = 0;
    Result r = run(kBox + "X --> s(2, 2, 0.5) t(17, 4, 0) primitiveCube() C.\n");
    Box3 b = box_named(r, "C", &tris);
    EXPECT_NEAR(b.min.x, 17, kEps);
    EXPECT_NEAR(b.max.x, 19, kEps);
    EXPECT_EQ(tris, 12u);
}

TEST(TrimOps, ConcaveAndConvexCornersMitre) {
    // The L-shaped mass: face 3 is the side of lot edge 2, (10,4) -> (4,4),
    // at world z = -4 facing -z. Its frame: x along world -x from x = 10,
    // z = -z world, origin (10, 0, -4). It meets the outer right face
    // (world x = 10, behind it: a convex corner) at local x = 0 and the inner
    // right face (world x = 4, in front of it: a concave corner) at local x = 6.
    // A slab local x in [-2, 8], z in [0, 2] is cut to -z <= x <= 6 - z:
    // world x from 12 (at z = 2) down to 4 (at z = 0).
    Lot lot;
    for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}})
        lot.polygon.outer.push_back(vec3(x, 0, -y));
    lot.name = "L";
    Result r = run("Lot --> extrude(5) comp(f) { 3 : X }\nX --> s(10, '1, 2) t(-2, 0, 0) primitiveCube() C.\n", {lot});
    Box3 b = box_named(r, "C");
    EXPECT_NEAR(b.min.x, 4, kEps);
    EXPECT_NEAR(b.max.x, 12, kEps);
    EXPECT_NEAR(b.min.z, -6, kEps);
    EXPECT_NEAR(b.max.z, -4, kEps);
    // Without the planes the slab reaches world x = 2.
    Result r2 = run("Lot --> extrude(5) comp(f) { 3 : X }\nX --> s(10, '1, 2) t(-2, 0, 0) set(trim.vertical, false) primitiveCube() C.\n", {lot});
    EXPECT_NEAR(box_named(r2, "C").min.x, 2, kEps);
}

TEST(TrimOps, PlaneClassesFollowTheFacesPivot) {
    // A 45 degree hip roof on a 4 x 2 rectangle (ridge at height 1). The
    // front plane's pivot: x along its eave, y up the slope. Its hip edges
    // rise atan(sqrt 2) = 54.7 degrees from the pivot's xz-plane: vertical
    // planes; the ridge lies in it: a horizontal plane; the eave is shared
    // with no face: no plane.
    using interp::Shape;
    using interp::TrimSource;
    PolyMesh roof;
    roof.faces.push_back(Face{{vec3(0, 0, 0), vec3(4, 0, 0), vec3(3, 1, -1), vec3(1, 1, -1)}, {}, {}});
    roof.faces.push_back(Face{{vec3(4, 0, 0), vec3(4, 0, -2), vec3(3, 1, -1)}, {}, {}});
    roof.faces.push_back(Face{{vec3(4, 0, -2), vec3(0, 0, -2), vec3(1, 1, -1), vec3(3, 1, -1)}, {}, {}});
    roof.faces.push_back(Face{{vec3(0, 0, -2), vec3(0, 0, 0), vec3(1, 1, -1)}, {}, {}});
    auto src = std::make_shared<TrimSource>();
    src->geom = interp::make_poly(roof);
    Shape s;
    s.trim_source = src;
    s.trim_face = 0;
    const auto& planes = interp::trim_planes_of(s);
    ASSERT_EQ(planes.size(), 3u);
    int horizontal = 0;
    for (const auto& p : planes) {
        horizontal += p.horizontal;
        EXPECT_NEAR(glm::length(p.normal), 1.0, 1e-9);
        // The front plane's centre (2, 0.5, -0.5) is on the kept side of each.
        EXPECT_GT(glm::dot(p.normal, vec3(2, 0.5, -0.5) - p.point), 0.0);
    }
    EXPECT_EQ(horizontal, 1);
    // The triangle's planes: its two hip edges, both vertical in its own pivot
    // (x along its eave, the hips rise 54.7 degrees too).
    s.trim_face = 1;
    const auto& tri = interp::trim_planes_of(s);
    ASSERT_EQ(tri.size(), 2u);
    EXPECT_FALSE(tri[0].horizontal);
    EXPECT_FALSE(tri[1].horizontal);
}

TEST(TrimOps, TrimAttributeReadsBack) {
    Result r = run("Lot --> X\nX --> case trim.vertical && !trim.horizontal : set(trim.horizontal, true) set(trim.vertical, false) Y else : Bad.\n"
                   "Y --> case trim.horizontal && !trim.vertical : Ok. else : Bad.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    std::size_t ok = 0;
    for (const Leaf& l : r.model.leaves) ok += r.model.names[l.rule] == "Ok";
    EXPECT_EQ(ok, 1u) << r.messages;
}

// resetGeometry removes the trim planes with the geometry (CGA reference,
// resetGeometry): a cube put back on the lot's scope is not cut.
TEST(TrimOps, ResetGeometryRemovesThePlanes) {
    Result r = run(kBox + "X --> resetGeometry() s(30, 14, 2) center(xyz) primitiveCube() C.\n");
    EXPECT_EQ(r.errors, 0) << r.messages;
    Box3 b = box_named(r, "C");
    EXPECT_NEAR(b.min.x, -5, kEps);
    EXPECT_NEAR(b.max.x, 25, kEps);
    EXPECT_NEAR(b.size().z, 2, kEps);
}
