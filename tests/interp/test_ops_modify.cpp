// modify: comp's components edited and recomposed into the shape (the
// reference's examples, hand-computed): moved faces, edges and vertices
// take their neighbours along, replaced and deleted faces, edges split
// into pieces, and no successors added.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace proclod;

namespace {

using Result = test::Derived;

Result run(const std::string& src, std::vector<Lot> lots = {rectangle_lot(20, 30)}) {
    return test::derive_text(src, lots, {}, "modify.cga");
}

std::size_t count(const Model& m, const std::string& name) { return test::count_named(m, name); }

/// The mesh of the one leaf named `name`.
const TriMesh& mesh_of(const Result& r, const std::string& name) {
    static const TriMesh none;
    for (const Leaf& l : r.model.leaves)
        if (r.model.names[l.rule] == name && l.mesh >= 0) return r.model.meshes[std::size_t(l.mesh)];
    ADD_FAILURE() << "no leaf " << name;
    return none;
}

std::string check(const std::string& cond) { return "Check --> case " + cond + " : Yes. else : No.\n"; }

}  // namespace

TEST(OpsModify, TaperedMass) {
    // extrude(5) modify(f) { top: s('0.5, '0.5, '0.5) X. }: the top face
    // shrinks to 10 x 15 towards its first corner, and the four facades
    // follow it (slanted); the shape stays one shape with its 6 faces, and X
    // is not a successor.
    Result r = run("Lot --> extrude(5) modify(f) { top: s('0.5, '0.5, '0.5) X. }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r.model, "X"), 0u);
    ASSERT_EQ(count(r.model, "Lot"), 1u);
    const TriMesh& m = mesh_of(r, "Lot");
    EXPECT_EQ(m.polygons, 6u);
    glm::vec3 lo(1e9f), hi(-1e9f);
    for (const glm::vec3& p : m.positions)
        if (std::abs(p.y - 5.0f) < 1e-4f) lo = glm::min(lo, p), hi = glm::max(hi, p);
    EXPECT_NEAR(hi.x - lo.x, 10.0, 1e-4);
    EXPECT_NEAR(hi.z - lo.z, 15.0, 1e-4);
    // The bottom keeps the lot's 20 x 30.
    EXPECT_NEAR(r.model.bounds().max.x - r.model.bounds().min.x, 20.0, 1e-4);
    EXPECT_NEAR(r.model.bounds().max.z - r.model.bounds().min.z, 30.0, 1e-4);
    // Every facade vertex at the top is a top corner: the mass stays closed.
    for (const glm::vec3& p : m.positions)
        if (p.y > 1e-4f) {
            EXPECT_NEAR(p.y, 5.0, 1e-4);
            EXPECT_TRUE(p.x >= lo.x - 1e-4f && p.x <= hi.x + 1e-4f && p.z >= lo.z - 1e-4f && p.z <= hi.z + 1e-4f);
        }
}

TEST(OpsModify, ModifiedRoofRidge) {
    // roofHip(45) on the 20 x 30 top: the ridge at x = 10, 10 m above the
    // top (y = 15). modify(e) { ridge: t(0, 2, 0) X. } moves it 2 m across
    // (the edge scope's y is horizontal, across the ridge); the roof planes follow.
    Result r = run("Lot --> extrude(5) comp(f) { top: Roof | side: F. }\n"
                   "Roof --> roofHip(45) modify(e) { ridge: t(0, 2, 0) X. }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r.model, "X"), 0u);
    ASSERT_EQ(count(r.model, "Roof"), 1u);
    const TriMesh& m = mesh_of(r, "Roof");
    EXPECT_EQ(m.polygons, 5u);  // the bottom and the four planes
    std::size_t top = 0;
    for (const glm::vec3& p : m.positions)
        if (std::abs(p.y - 15.0f) < 1e-3f) {
            ++top;
            EXPECT_NEAR(std::abs(p.x - 10.0f), 2.0, 1e-3);
        }
    EXPECT_GT(top, 0u);
    float x0 = 0;
    bool first = true, same = true;
    for (const glm::vec3& p : m.positions)
        if (std::abs(p.y - 15.0f) < 1e-3f) {
            if (first) x0 = p.x, first = false;
            same = same && std::abs(p.x - x0) < 1e-3f;
        }
    EXPECT_TRUE(same);  // both ends moved the same way
}

TEST(OpsModify, VertexMovesAlongItsNormal) {
    // The lot's vertex scope: z along the face normal (up). Vertex 0 raised 3 m.
    Result r = run("Lot --> modify(v) { 0 : t(0, 0, 3) X. }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(r.model.bounds().max.y, 3.0, 1e-6);
    EXPECT_NEAR(r.model.bounds().min.y, 0.0, 1e-6);
    // The scope fits the new geometry (orientation kept): 3 m high.
    Result s = run("Lot --> modify(v) { 0 : t(0, 0, 3) X. } Check\n" + check("abs(scope.sy - 3) < 1e-6"));
    EXPECT_EQ(count(s.model, "Yes"), 1u) << s.messages;
}

TEST(OpsModify, DeletedAndReplacedFaces) {
    // NIL deletes the top: 5 faces left.
    Result d = run("Lot --> extrude(5) modify(f) { top: NIL }");
    EXPECT_EQ(d.errors, 0) << d.messages;
    EXPECT_EQ(mesh_of(d, "Lot").polygons, 5u);
    // A top split in two comes back as two faces: 7; A and B are no successors.
    Result s = run("Lot --> extrude(5) modify(f) { top: split(x) { '0.5 : A. | '0.5 : B. } }");
    EXPECT_EQ(s.errors, 0) << s.messages;
    EXPECT_EQ(count(s.model, "A") + count(s.model, "B"), 0u);
    EXPECT_EQ(mesh_of(s, "Lot").polygons, 7u);
    // Unselected components and a part without a successor change nothing.
    Result k = run("Lot --> extrude(5) modify(f) { top: X. }");
    EXPECT_EQ(mesh_of(k, "Lot").polygons, 6u);
    EXPECT_NEAR(k.model.bounds().max.y, 5.0, 1e-6);
    // comp(f) after modify sees the recomposed faces.
    Result c = run("Lot --> extrude(5) modify(f) { top: NIL } comp(f) { all : F. }");
    EXPECT_EQ(count(c.model, "F"), 5u);
}

TEST(OpsModify, EdgesSplitIntoPieces) {
    // A face edge split in two puts its midpoint into the face: 5 corners.
    Result r = run("Lot --> modify(fe) { 0 : split(x) { '0.5 : A. | '0.5 : B. } } comp(v) { all : V. }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r.model, "V"), 5u);
    // Chaikin's corner cutting, one step: every edge cut in three (12
    // corners), then the last quarter of each edge (face edges 2, 5, 8 and
    // 11 now) collapsed onto its start, which pulls the corner after it
    // there: 8 corners once the repeated points are merged. (The
    // reference's version selects the quarters by an edge tag.)
    Result k = run("Lot --> modify(fe) { all : split(x) { '0.25 : A. | ~1 : B. | '0.25 : C. } } Cut\n"
                   "Cut --> comp(v) { all : V. }\n"
                   "        modify(fe) { 2 : s(0, 0, 0) X. | 5 : s(0, 0, 0) X. | 8 : s(0, 0, 0) X. | 11 : s(0, 0, 0) X. }\n"
                   "        cleanupGeometry(vertices, 0) comp(v) { all : W. }");
    EXPECT_EQ(k.errors, 0) << k.messages;
    EXPECT_EQ(count(k.model, "V"), 12u) << k.messages;
    EXPECT_EQ(count(k.model, "W"), 8u) << k.messages;
}

TEST(OpsModify, WrongComponentIsAnError) {
    Result r = run("Lot --> modify(g) { all : X. }");
    EXPECT_GT(r.errors, 0);
    EXPECT_NE(r.messages.find("modify: unknown component 'g'"), std::string::npos) << r.messages;
}

TEST(OpsModify, MergedEdgesMoveTogether) {
    // modify(e) { all = t(0, 0, 2) X. }: the lot's four edges as one shape,
    // lifted 2 m along their scope z (the face normal, up): the whole lot.
    Result r = run("Lot --> modify(e) { all = t(0, 0, 2) X. }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(r.model.bounds().min.y, 2.0, 1e-6);
    EXPECT_NEAR(r.model.bounds().max.y, 2.0, 1e-6);
    EXPECT_NEAR(r.model.bounds().max.x - r.model.bounds().min.x, 20.0, 1e-6);
}
