// extrude of edge shapes (comp(e), comp(fe)): each edge becomes a face, along
// its own direction, vertex normals or the world's up; envelope's sides by
// the lot's street edges (streetWidth) and its slopes on concave lots, each
// over its own edge's side. Hand-computed bounds, areas and volumes.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace proclod;

namespace {

using Result = test::Derived;

Result run(const std::string& src, std::vector<Lot> lots = {rectangle_lot(20, 30)}) {
    return test::derive_text(src, lots, {}, "extrude_edges.cga");
}

std::size_t count(const Model& m, const std::string& name) { return test::count_named(m, name); }

double area(const Model& m, const std::string& name) {
    double a = 0.0;
    for (const Leaf& l : m.leaves) {
        if (m.names[l.rule] != name || l.mesh < 0) continue;
        const TriMesh& t = m.meshes[std::size_t(l.mesh)];
        for (std::size_t k = 0; k + 2 < t.indices.size(); k += 3) {
            const glm::dvec3 p0 = t.positions[t.indices[k]], p1 = t.positions[t.indices[k + 1]], p2 = t.positions[t.indices[k + 2]];
            a += 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0));
        }
    }
    return a;
}

/// The volume the leaves named `name` enclose (their triangles, outward).
double volume(const Model& m, const std::string& name) {
    double v = 0.0;
    for (const Leaf& l : m.leaves) {
        if (m.names[l.rule] != name || l.mesh < 0) continue;
        const TriMesh& t = m.meshes[std::size_t(l.mesh)];
        for (std::size_t k = 0; k + 2 < t.indices.size(); k += 3) {
            const glm::dvec3 p0 = t.positions[t.indices[k]], p1 = t.positions[t.indices[k + 1]], p2 = t.positions[t.indices[k + 2]];
            v += glm::dot(p0, glm::cross(p1, p2)) / 6.0;
        }
    }
    return v;
}

std::string check(const std::string& cond) { return "Check --> case " + cond + " : Yes. else : No.\n"; }

Lot l_lot() {
    Lot lot;
    for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}})
        lot.polygon.outer.push_back(vec3(x, 0, -y));
    return lot;
}

}  // namespace

TEST(ExtrudeEdges, CompEdgesGoAlongTheirFacesNormals) {
    // comp(e) of the lot: each edge's direction is its face's normal (up):
    // four walls 10 m high around the 20 x 30 lot, facing outwards.
    Result r = run("Lot --> comp(e) { all = E }\nE --> extrude(10) W.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r.model, "W"), 1u);
    EXPECT_NEAR(area(r.model, "W"), 2.0 * (20 + 30) * 10, 1e-6);
    const Box3 b = r.model.bounds();
    EXPECT_NEAR(b.max.y, 10.0, 1e-9);
    EXPECT_NEAR(b.min.x, 0.0, 1e-9);
    EXPECT_NEAR(b.max.x, 20.0, 1e-9);
    // The scope: y along the extrusion, 10 high; and comp(f) finds 4 faces, the front one facing +z.
    Result s = run("Lot --> comp(e) { all = E }\nE --> extrude(10) Check\n" + check("abs(scope.sy - 10) < 1e-9"));
    EXPECT_EQ(count(s.model, "Yes"), 1u) << s.messages;
    Result f = run("Lot --> comp(e) { 0 : extrude(10) comp(f) { front : F. | all : O. } }");
    EXPECT_EQ(count(f.model, "F"), 1u) << f.messages;
    EXPECT_EQ(count(f.model, "O"), 0u);
}

TEST(ExtrudeEdges, FaceEdgesGoOutOfTheirFace) {
    // comp(fe): each edge goes out of the lot in its plane: four 2 m strips
    // outside it (the corners open).
    Result r = run("Lot --> comp(fe) { all = E }\nE --> extrude(2) S.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(area(r.model, "S"), 2.0 * (20 + 30) * 2, 1e-6);
    const Box3 b = r.model.bounds();
    EXPECT_NEAR(b.min.x, -2.0, 1e-9);
    EXPECT_NEAR(b.max.x, 22.0, 1e-9);
    EXPECT_NEAR(b.min.z, -32.0, 1e-9);
    EXPECT_NEAR(b.max.z, 2.0, 1e-9);
    EXPECT_NEAR(b.max.y, 0.0, 1e-9);
    // vertex.normal: the corners go out along the diagonals and the strips
    // meet there: trapezoids sqrt(2) wide, sqrt(2) L + 2 each.
    Result v = run("Lot --> comp(fe) { all = E }\nE --> extrude(vertex.normal, 2) S.");
    EXPECT_EQ(v.errors, 0) << v.messages;
    EXPECT_NEAR(area(v.model, "S"), std::sqrt(2.0) * 100.0 + 8.0, 1e-4);  // (float meshes)
    EXPECT_NEAR(v.model.bounds().min.x, -std::sqrt(2.0), 1e-6);
    // world.up: walls 3 m high.
    Result w = run("Lot --> comp(fe) { all = E }\nE --> extrude(world.up, 3) S.");
    EXPECT_NEAR(area(w.model, "S"), 2.0 * (20 + 30) * 3, 1e-6);
    EXPECT_NEAR(w.model.bounds().max.y, 3.0, 1e-9);
}

TEST(ExtrudeEdges, EnvelopeSidesFollowTheStreet) {
    // envelope(normal, 20, 10, 45): the front side slopes from 10 m, so the
    // top (20 m) starts 10 m behind the front edge. Without street widths
    // the front is the object's +z side (edge 0, z = 0): the top spans
    // z = -10 .. -30. With edge 2 (z = -30) on a street, it is the front:
    // the top spans z = 0 .. -20.
    auto top_z = [](const Result& r) {
        double lo = 1e9, hi = -1e9;
        for (const Leaf& l : r.model.leaves) {
            if (l.mesh < 0) continue;
            for (const glm::vec3& p : r.model.meshes[std::size_t(l.mesh)].positions)
                if (std::abs(p.y - 20.0f) < 1e-4f) lo = std::min(lo, double(p.z)), hi = std::max(hi, double(p.z));
        }
        return std::make_pair(lo, hi);
    };
    Result plain = run("Lot --> envelope(normal, 20, 10, 45) X.");
    EXPECT_EQ(plain.errors, 0) << plain.messages;
    EXPECT_NEAR(top_z(plain).first, -30.0, 1e-4);
    EXPECT_NEAR(top_z(plain).second, -10.0, 1e-4);
    Lot street = rectangle_lot(20, 30);
    street.attributes["streetWidth"] = "0 0 5 0";
    Result s = run("Lot --> envelope(normal, 20, 10, 45) X.", {street});
    EXPECT_EQ(s.errors, 0) << s.messages;
    EXPECT_NEAR(top_z(s).first, -20.0, 1e-4);
    EXPECT_NEAR(top_z(s).second, 0.0, 1e-4);
}

TEST(ExtrudeEdges, EnvelopeOnAConcaveLot) {
    // The L (a 10 x 4 bar and a 4 x 10 wing), front (edge 0, y = 0) and back
    // sides (edge 2 at y = 4 over x = 4..10, edge 4 at y = 10 over x = 0..4)
    // sloped at 45 degrees from 2 m, the others vertical, capped at 6 m.
    // Each slope over its own edge: the bar rises to 4 m (halfway between
    // y = 0 and 4), the wing reaches the cap between y = 4 and 6. (Cut
    // along its whole line, edge 2 would flatten the wing to 4 m as well.)
    // Volume: bar 6 x (6 + 6) = 72, wing 4 x (16 + 12 + 16) = 176.
    Result r = run("Lot --> envelope(normal, 6, 2, 45, 2, 45) X.", {l_lot()});
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_NEAR(r.model.bounds().max.y, 6.0, 1e-6);
    EXPECT_NEAR(volume(r.model, "X"), 248.0, 1e-3);
    // The top at 6 m is one face (the cells' pieces merged): 4 x 2.
    Result t = run("Lot --> envelope(normal, 6, 2, 45, 2, 45) comp(f) { isTagged(\"envelope.top\") : T. }", {l_lot()});
    EXPECT_NEAR(area(t.model, "T"), 8.0, 1e-4);
}
