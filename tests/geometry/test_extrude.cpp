// The extrusion kernel (extrude_mesh, taper_face), the start of clipped
// pieces and caps in clip_slab, and the roof mesh's parts and edge classes.
#include "geometry/extrude.hpp"
#include "geometry/polygon.hpp"
#include "geometry/roof.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace proclod::geometry {
namespace {

constexpr double kTol = 1e-9;

/// A w x d rectangle on the ground (y = 0), counter-clockwise seen from +y.
Face ground_rect(double x0, double z0, double w, double d) {
    return Face{{vec3(x0, 0, z0), vec3(x0 + w, 0, z0), vec3(x0 + w, 0, z0 - d), vec3(x0, 0, z0 - d)}, {}, {}};
}

std::size_t count_part(const Extruded& e, ExtrudedPart p) { return std::size_t(std::count(e.parts.begin(), e.parts.end(), p)); }

}  // namespace

TEST(ExtrudeMesh, CoplanarNeighboursMakeNoInternalWalls) {
    // Two 1 x 1 squares side by side: 2 bottoms, 2 tops and the 6 walls of
    // the outline; the shared edge's two walls are left out.
    PolyMesh m{{ground_rect(0, 0, 1, 1), ground_rect(1, 0, 1, 1)}};
    ExtrudeParams p;
    p.distance = 2.0;
    const Extruded e = extrude_mesh(m, p);
    ASSERT_EQ(e.mesh.faces.size(), e.parts.size());
    EXPECT_EQ(count_part(e, ExtrudedPart::Bottom), 2u);
    EXPECT_EQ(count_part(e, ExtrudedPart::Top), 2u);
    EXPECT_EQ(count_part(e, ExtrudedPart::SideOuter), 6u);
    // Per face: bottom, its sides, top.
    EXPECT_EQ(e.parts.front(), ExtrudedPart::Bottom);
    EXPECT_EQ(e.parts.back(), ExtrudedPart::Top);
    // Walls rise: first edge on the base, then up along +y.
    for (std::size_t i = 0; i < e.mesh.faces.size(); ++i) {
        if (e.parts[i] != ExtrudedPart::SideOuter) continue;
        const auto& q = e.mesh.faces[i].outer;
        ASSERT_EQ(q.size(), 4u);
        EXPECT_NEAR(q[0].y, 0.0, kTol);
        EXPECT_NEAR(q[1].y, 0.0, kTol);
        EXPECT_NEAR(q[2].y, 2.0, kTol);
    }
}

TEST(ExtrudeMesh, HolesMakeInnerWallsAndUvsFollowBottomAndTop) {
    Face f = ground_rect(0, 0, 4, 4);
    f.holes.push_back({vec3(1, 0, -1), vec3(1, 0, -3), vec3(3, 0, -3), vec3(3, 0, -1)});
    // Set 0: u = x, v = -z at every vertex.
    f.uvs.resize(1);
    for (const vec3& p : f.outer) f.uvs[0].emplace_back(p.x, -p.z);
    for (const vec3& p : f.holes[0]) f.uvs[0].emplace_back(p.x, -p.z);
    ExtrudeParams p;
    p.distance = 3.0;
    const Extruded e = extrude_mesh(PolyMesh{{f}}, p);
    EXPECT_EQ(count_part(e, ExtrudedPart::SideOuter), 4u);
    EXPECT_EQ(count_part(e, ExtrudedPart::SideInner), 4u);
    for (std::size_t i = 0; i < e.mesh.faces.size(); ++i) {
        const Face& g = e.mesh.faces[i];
        const bool cap = e.parts[i] == ExtrudedPart::Bottom || e.parts[i] == ExtrudedPart::Top;
        ASSERT_EQ(!g.uvs.empty() && !g.uvs[0].empty(), cap) << i;
        if (!cap) continue;
        // Each vertex keeps its own coordinates, in the (reordered) bottom too.
        std::size_t k = 0;
        for (const vec3& q : g.outer) EXPECT_EQ(g.uvs[0][k++], vec2(q.x, -q.z));
        for (const vec3& q : g.holes[0]) EXPECT_EQ(g.uvs[0][k++], vec2(q.x, -q.z));
    }
}

TEST(ExtrudeMesh, NegativeDistanceTurnsTheSolidOver) {
    ExtrudeParams p;
    p.distance = -2.0;
    const Extruded e = extrude_mesh(PolyMesh{{ground_rect(0, 0, 1, 1)}}, p);
    ASSERT_EQ(e.mesh.faces.size(), 6u);
    // The bottom is the face itself (facing up, the solid below it); the top faces down.
    EXPECT_NEAR(normal(e.mesh.faces[0].outer).y, 1.0, kTol);
    EXPECT_NEAR(normal(e.mesh.faces[5].outer).y, -1.0, kTol);
    EXPECT_NEAR(e.mesh.faces[5].outer[0].y, -2.0, kTol);
    // Walls face outwards: the wall on edge (0,0,0)-(1,0,0) faces +z.
    EXPECT_NEAR(normal(e.mesh.faces[1].outer).z, 1.0, kTol);
}

TEST(ExtrudeMesh, VertexNormalsAndFlatTop) {
    // Two walls meeting at a right angle: the shared corner moves along the diagonal.
    Face a{{vec3(0, 0, 0), vec3(1, 0, 0), vec3(1, 1, 0), vec3(0, 1, 0)}, {}, {}};   // faces +z
    Face b{{vec3(1, 0, 0), vec3(1, 0, -1), vec3(1, 1, -1), vec3(1, 1, 0)}, {}, {}};  // faces +x
    PolyMesh m{{a, b}};
    const vec3 vn = vertex_normal(m, 0, 1);
    EXPECT_NEAR(vn.x, 1.0 / std::sqrt(2.0), kTol);
    EXPECT_NEAR(vn.z, 1.0 / std::sqrt(2.0), kTol);
    ExtrudeParams p;
    p.along = ExtrudeAlong::VertexNormals;
    p.distance = 1.0;
    const Extruded e = extrude_mesh(m, p);
    // No wall on the shared edge: 2 bottoms, 2 tops, 6 walls.
    EXPECT_EQ(e.mesh.faces.size(), 10u);
    // Flat top: a sloped quad, its highest corner at y = 1.
    Face s{{vec3(0, 0, 0), vec3(1, 0, 0), vec3(1, 1, -1), vec3(0, 1, -1)}, {}, {}};
    ExtrudeParams f;
    f.along = ExtrudeAlong::Direction;
    f.direction = vec3(0, 1, 0);
    f.flat = true;
    f.distance = 0.5;  // lowest (0) + 0.5 is below the highest (1): the plane is at 1
    const Extruded t = extrude_mesh(PolyMesh{{s}}, f);
    for (const vec3& q : t.mesh.faces.back().outer) EXPECT_NEAR(q.y, 1.0, kTol);
    // bottom, a wall on the low edge, two triangles, top (the high edge stays).
    EXPECT_EQ(t.mesh.faces.size(), 5u);
}

TEST(TaperFace, PyramidOverTheCentroid) {
    const Tapered t = taper_face(ground_rect(0, 0, 4, 2), 3.0);
    ASSERT_EQ(t.mesh.faces.size(), 5u);
    EXPECT_EQ(t.parts[0], TaperedPart::Bottom);
    EXPECT_NEAR(normal(t.mesh.faces[0].outer).y, -1.0, kTol);
    for (std::size_t i = 1; i < 5; ++i) {
        EXPECT_EQ(t.parts[i], TaperedPart::Side);
        EXPECT_EQ(t.mesh.faces[i].outer[2], vec3(2, 3, -1));
        EXPECT_GT(normal(t.mesh.faces[i].outer).y, 0.0);
    }
    EXPECT_TRUE(taper_face(Face{{vec3(0), vec3(1, 0, 0), vec3(2, 0, 0)}, {}, {}}, 1.0).mesh.faces.empty());
}

TEST(ClipSlab, PiecesOfAWallStartAtTheirBottomEdge) {
    // A 3 m high wall (x along its first edge, up +y) cut at y = 1 and 2:
    // every piece starts at its lowest edge, running along +x.
    const Face wall{{vec3(0, 0, 0), vec3(4, 0, 0), vec3(4, 3, 0), vec3(0, 3, 0)}, {}, {}};
    for (double lo : {0.0, 1.0, 2.0}) {
        const PolyMesh piece = clip_slab(PolyMesh{{wall}}, 1, lo, lo + 1.0, false);
        ASSERT_EQ(piece.faces.size(), 1u);
        const auto& q = piece.faces[0].outer;
        EXPECT_NEAR(q[0].y, lo, kTol) << lo;
        EXPECT_NEAR(q[1].y, lo, kTol) << lo;
        EXPECT_GT(q[1].x, q[0].x) << lo;
    }
    // Cut along x, the pieces start at their bottom-left corner.
    const PolyMesh right = clip_slab(PolyMesh{{wall}}, 0, 2.0, 4.0, false);
    ASSERT_EQ(right.faces.size(), 1u);
    EXPECT_EQ(right.faces[0].outer[0], vec3(2, 0, 0));
}

TEST(ClipSlab, PiecesCarryTextureCoordinates) {
    Face wall{{vec3(0, 0, 0), vec3(4, 0, 0), vec3(4, 3, 0), vec3(0, 3, 0)}, {}, {}};
    wall.uvs.resize(1);
    for (const vec3& p : wall.outer) wall.uvs[0].emplace_back(p.x / 4.0, p.y / 3.0);
    const PolyMesh piece = clip_slab(PolyMesh{{wall}}, 1, 1.0, 2.0, false);
    ASSERT_EQ(piece.faces.size(), 1u);
    ASSERT_EQ(piece.faces[0].uvs.size(), 1u);
    for (std::size_t k = 0; k < piece.faces[0].outer.size(); ++k) {
        const vec3& p = piece.faces[0].outer[k];
        EXPECT_NEAR(piece.faces[0].uvs[0][k].x, p.x / 4.0, 1e-9);
        EXPECT_NEAR(piece.faces[0].uvs[0][k].y, p.y / 3.0, 1e-9);
    }
}

TEST(ClipSlab, CapsStartAlongX) {
    // The upper half of a 2 x 2 x 2 box cut at y = 1: its bottom cap (facing
    // -y) starts at an edge along +x.
    ExtrudeParams p;
    p.distance = 2.0;
    const PolyMesh box = extrude_mesh(PolyMesh{{ground_rect(0, 0, 2, 2)}}, p).mesh;
    const PolyMesh upper = clip_slab(box, 1, 1.0, 2.0, true);
    int caps = 0;
    for (const Face& f : upper.faces) {
        if (std::abs(normal(f.outer).y + 1.0) > 1e-9 || std::abs(f.outer[0].y - 1.0) > 1e-9) continue;
        ++caps;
        const vec3 e = f.outer[1] - f.outer[0];
        EXPECT_GT(e.x, 0.0);
        EXPECT_NEAR(e.z, 0.0, kTol);
    }
    EXPECT_EQ(caps, 1);
}

TEST(RoofMesh, HipEdgesOnARectangle) {
    // 20 x 10 hip roof: 4 eaves, 4 hips, 1 ridge (each counted once per plane side).
    RoofParams p;
    p.kind = RoofKind::Hip;
    p.angle_deg = 30.0;
    const RoofMesh m = build_roof_mesh({{0, 0}, {20, 0}, {20, 10}, {0, 10}}, {}, p);
    ASSERT_EQ(m.faces.size(), 5u);
    EXPECT_EQ(m.parts[0], RoofPart::Bottom);
    EXPECT_NEAR(normal(m.faces[0].outer).z, -1.0, kTol);
    EXPECT_EQ(m.faces[0].outer[0], vec3(0, 0, 0));
    int eave = 0, hip = 0, ridge = 0, valley = 0;
    for (std::size_t i = 1; i < m.faces.size(); ++i) {
        EXPECT_EQ(m.parts[i], RoofPart::Plane);
        ASSERT_EQ(m.edges[i].size(), m.faces[i].outer.size());
        for (RoofEdge e : m.edges[i]) {
            eave += e == RoofEdge::Eave;
            hip += e == RoofEdge::Hip;
            ridge += e == RoofEdge::Ridge;
            valley += e == RoofEdge::Valley;
        }
    }
    EXPECT_EQ(eave, 4);
    EXPECT_EQ(hip, 8);    // 4 hips, each on two planes
    EXPECT_EQ(ridge, 2);  // 1 ridge on two planes
    EXPECT_EQ(valley, 0);
    // The bottom shares the eaves.
    for (RoofEdge e : m.edges[0]) EXPECT_EQ(e, RoofEdge::Eave);
}

TEST(RoofMesh, AnLHasOneValley) {
    RoofParams p;
    p.kind = RoofKind::Hip;
    p.angle_deg = 30.0;
    const RoofMesh m = build_roof_mesh({{0, 0}, {20, 0}, {20, 10}, {10, 10}, {10, 20}, {0, 20}}, {}, p);
    int valley = 0;
    for (const auto& es : m.edges) valley += int(std::count(es.begin(), es.end(), RoofEdge::Valley));
    EXPECT_EQ(valley, 2);  // one valley edge, on two planes
}

TEST(RoofMesh, RidgeRoofWithAHole) {
    // 10 x 8 with a hole at the middle, ridge along x at y = 4.
    RoofParams p;
    p.kind = RoofKind::Ridge;
    p.use_height = true;
    p.height = 4.0;
    const RoofMesh m =
        build_roof_mesh({{0, 0}, {10, 0}, {10, 8}, {0, 8}}, {{{3, 1}, {3, 2}, {7, 2}, {7, 1}}}, p);
    ASSERT_FALSE(m.faces.empty());
    int planes = 0, walls = 0, inner = 0;
    for (RoofPart r : m.parts) {
        planes += r == RoofPart::Plane;
        walls += r == RoofPart::Wall;
        inner += r == RoofPart::WallInner;
    }
    EXPECT_EQ(planes, 2);
    EXPECT_EQ(walls, 2);  // the gable walls at x = 0 and 10
    EXPECT_EQ(inner, 4);
    double top = 0.0;
    for (const Face& f : m.faces)
        for (const vec3& q : f.outer) top = std::max(top, q.z);
    EXPECT_NEAR(top, 4.0, kTol);
    EXPECT_EQ(m.faces[0].holes.size(), 1u);  // the bottom keeps the hole
}

TEST(RoofMesh, GableOverhangsAlongAndAcross) {
    RoofParams p;
    p.kind = RoofKind::Gable;
    p.angle_deg = 45.0;
    p.overhang = 1.0;         // horizontal at the eaves
    p.overhang_gable = 0.5;   // past the gable walls
    const RoofMesh m = build_roof_mesh({{0, 0}, {20, 0}, {20, 10}, {0, 10}}, {}, p);
    Box3 b;
    for (const Face& f : m.faces)
        for (const vec3& q : f.outer) b.extend(q);
    EXPECT_NEAR(b.min.x, -0.5, 1e-9);
    EXPECT_NEAR(b.max.x, 20.5, 1e-9);
    EXPECT_NEAR(b.min.y, -1.0, 1e-9);
    EXPECT_NEAR(b.max.y, 11.0, 1e-9);
    EXPECT_NEAR(b.min.z, -1.0, 1e-9);  // tan(45) x 1 below the eave line
    EXPECT_NEAR(b.max.z, 5.0, 1e-9);
}

}  // namespace proclod::geometry
