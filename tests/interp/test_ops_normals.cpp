// Normals: setNormals and softenNormals (the CGA reference's pages, hand
// computed): the leaf's mesh carries flat normals unless the rules soften
// them, and then the average of the faces that meet at a vertex across
// edges flatter than the angle.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace proclod;

namespace {

using Result = test::Derived;

Result run(const std::string& src, std::vector<Lot> lots = {rectangle_lot(20, 30)}) {
    return test::derive_text(src, lots);
}

const TriMesh& mesh_of(const Result& r, const std::string& name) {
    for (const Leaf& l : r.model.leaves)
        if (r.model.names[l.rule] == name && l.mesh >= 0) return r.model.meshes[std::size_t(l.mesh)];
    static const TriMesh none;
    ADD_FAILURE() << "no leaf " << name;
    return none;
}

/// Every normal of a box's mesh is its face's: one axis, unit length.
bool all_flat(const TriMesh& m) {
    for (const glm::vec3& n : m.normals) {
        const glm::vec3 a = glm::abs(n);
        const float big = std::max({a.x, a.y, a.z});
        if (std::fabs(big - 1.0f) > 1e-5f || a.x + a.y + a.z - big > 1e-5f) return false;
    }
    return !m.normals.empty();
}

/// Every normal is a box corner's average: (+-1, +-1, +-1) / sqrt(3), pointing away from the centre.
bool all_corners(const TriMesh& m) {
    Box3 b;
    for (const glm::vec3& p : m.positions) b.extend(vec3(p));
    const glm::vec3 c = glm::vec3((b.min + b.max) * 0.5);
    const float k = 1.0f / std::sqrt(3.0f);
    for (std::size_t i = 0; i < m.normals.size(); ++i) {
        const glm::vec3 n = m.normals[i], out = m.positions[i] - c;
        for (int j = 0; j < 3; ++j)
            if (std::fabs(std::fabs(n[j]) - k) > 1e-5f || n[j] * out[j] <= 0.0f) return false;
    }
    return !m.normals.empty();
}

}  // namespace

TEST(NormalOps, FacesAreFlatUnlessSoftened) {
    Result r = run("Lot --> extrude(5) Box.");
    EXPECT_EQ(r.errors + r.warnings, 0) << r.messages;
    EXPECT_TRUE(all_flat(mesh_of(r, "Box")));
}

TEST(NormalOps, SoftBoxAveragesItsThreeFacesAtEachCorner) {
    Result r = run("Lot --> extrude(5) setNormals(soft) Box.");
    EXPECT_EQ(r.errors + r.warnings, 0) << r.messages;
    EXPECT_TRUE(all_corners(mesh_of(r, "Box")));
    // softenNormals(180) is soft; 91 degrees softens the box's right angles.
    EXPECT_TRUE(all_corners(mesh_of(run("Lot --> extrude(5) softenNormals(180) Box."), "Box")));
    EXPECT_TRUE(all_corners(mesh_of(run("Lot --> extrude(5) softenNormals(91) Box."), "Box")));
}

TEST(NormalOps, EdgesAtTheAngleOrMoreStayHard) {
    // The reference: edges whose faces meet at the angle or more are hard.
    for (const char* op : {"setNormals(hard)", "setNormals(auto)", "setNormals(conform)", "softenNormals(90)",
                           "softenNormals(30)", "softenNormals(0)"}) {
        Result r = run(std::string("Lot --> extrude(5) ") + op + " Box.");
        EXPECT_EQ(r.errors + r.warnings, 0) << op << "\n" << r.messages;
        EXPECT_TRUE(all_flat(mesh_of(r, "Box"))) << op;
    }
    // hard after soft: flat again.
    EXPECT_TRUE(all_flat(mesh_of(run("Lot --> extrude(5) setNormals(soft) setNormals(hard) Box."), "Box")));
}

TEST(NormalOps, AutoSmoothsACylinderSideAndKeepsItsCapsHard) {
    // 16 sides meet at 22.5 degrees (< 30: soft), the caps at 90 (hard): the
    // side's normals are radial, the caps' straight up and down.
    Result r = run("Lot --> s(4, 3, 4) primitiveCylinder(16) setNormals(auto) C.");
    EXPECT_EQ(r.errors + r.warnings, 0) << r.messages;
    const TriMesh& m = mesh_of(r, "C");
    Box3 b;
    for (const glm::vec3& p : m.positions) b.extend(vec3(p));
    const glm::vec3 c = glm::vec3((b.min + b.max) * 0.5);
    std::size_t radial = 0, caps = 0;
    for (std::size_t i = 0; i < m.normals.size(); ++i) {
        const glm::vec3 n = m.normals[i];
        ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f);
        if (std::fabs(std::fabs(n.y) - 1.0f) < 1e-5f) {
            ++caps;
            continue;
        }
        glm::vec3 out = m.positions[i] - c;
        out.y = 0.0f;
        out = glm::normalize(out);
        EXPECT_NEAR(n.y, 0.0f, 1e-5f);
        EXPECT_GT(glm::dot(n, out), 1.0f - 1e-4f) << i;
        ++radial;
    }
    EXPECT_EQ(radial, 16u * 4u);  // 16 quads
    EXPECT_GT(caps, 0u);
    // The same cylinder flat: its side normals are the quads', not radial at the corners.
    const Result plain = run("Lot --> s(4, 3, 4) primitiveCylinder(16) C.");
    const TriMesh& flat = mesh_of(plain, "C");
    ASSERT_EQ(flat.normals.size(), m.normals.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < m.normals.size(); ++i) differ += glm::length(flat.normals[i] - m.normals[i]) > 1e-3f;
    EXPECT_EQ(differ, 16u * 4u);
}

TEST(NormalOps, TheModeGoesWithTheShapeToItsLeaves) {
    // Set before split and comp: each piece and component is softened on its own geometry.
    Result r = run("Lot --> extrude(6) setNormals(soft) split(y) { 3 : Box. }*");
    EXPECT_EQ(r.errors, 0) << r.messages;
    std::size_t n = 0;
    for (const Leaf& l : r.model.leaves) {
        ASSERT_GE(l.mesh, 0);
        EXPECT_TRUE(all_corners(r.model.meshes[std::size_t(l.mesh)]));
        ++n;
    }
    EXPECT_EQ(n, 2u);
    // A single face component is flat whatever the mode (no neighbours).
    Result c = run("Lot --> extrude(6) setNormals(soft) comp(f) { top : Top. }");
    EXPECT_TRUE(all_flat(mesh_of(c, "Top")));
}

TEST(NormalOps, BadModesAndAnglesAreErrors) {
    Result r = run("attr mode = \"smooth\"\nLot -->\n    setNormals(mode) X.");
    EXPECT_EQ(r.errors, 1) << r.messages;
    EXPECT_NE(r.messages.find("test.cga:3:16: error: setNormals: unknown mode 'smooth'"), std::string::npos)
        << r.messages;
    Result a = run("Lot -->\n    softenNormals(nan) X.");
    EXPECT_EQ(a.errors, 1) << a.messages;
    EXPECT_NE(a.messages.find("test.cga:2:19: error: argument 1 of 'softenNormals'"), std::string::npos)
        << a.messages;
}
