// scatter (ops_scatter.cpp): point counts, where the points lie in each
// domain, the children's scopes, gaussian means, and determinism.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace proclod;

namespace {

test::Derived run(const std::string& rules, std::uint64_t seed = 0, int threads = 0) {
    DeriveOptions o;
    o.seed = seed;
    o.threads = threads;
    return test::derive_text(rules, {rectangle_lot(20, 30)}, o, "scatter.cga");
}

/// The world boxes of the leaves, in derivation order.
std::vector<Box3> leaf_boxes(const Model& m) {
    std::vector<Box3> out;
    for (const Leaf& l : m.leaves) {
        Box3 b;
        if (l.mesh >= 0)
            for (const glm::vec3& p : m.meshes[std::size_t(l.mesh)].positions)
                b.extend(vec3(l.transform * glm::vec4(p, 1.0f)));
        out.push_back(b);
    }
    return out;
}

/// The points the children printed as "x y z" (their scope origins).
std::vector<vec3> printed_points(const Model& m) {
    std::vector<vec3> out;
    for (const PrintRecord& p : m.stats.prints) {
        vec3 v;
        if (std::sscanf(p.text.c_str(), "%lf %lf %lf", &v.x, &v.y, &v.z) == 3) out.push_back(v);
    }
    return out;
}

const char* kPrintPoint = "print(scope.tx + \" \" + scope.ty + \" \" + scope.tz)";

TEST(Scatter, SurfacePointsLieOnTheLotWithZeroSizeScopes) {
    auto r = run(std::string("Lot --> scatter(surface, 50, uniform) { P }\nP --> report(\"s\", scope.sx + scope.sy + scope.sz) ") +
                 kPrintPoint + " X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(r.model.leaves.size(), 50u);
    const auto points = printed_points(r.model);
    ASSERT_EQ(points.size(), 50u);
    for (const vec3& p : points) {
        EXPECT_NEAR(p.y, 0.0, 1e-4);
        EXPECT_GE(p.x, -1e-4);
        EXPECT_LE(p.x, 20 + 1e-4);
        EXPECT_GE(p.z, -30 - 1e-4);
        EXPECT_LE(p.z, 1e-4);
    }
    EXPECT_EQ(r.model.stats.reports.at("s").max, 0.0);
    // Spread over the lot, not in one spot: both halves get points.
    int left = 0;
    for (const vec3& p : points) left += p.x < 10;
    EXPECT_GT(left, 5);
    EXPECT_LT(left, 45);
}

TEST(Scatter, TheSameSeedGivesTheSamePointsAndAnotherSeedOthers) {
    const std::string rules = std::string("Lot --> scatter(surface, 20, uniform) { P }\nP --> ") + kPrintPoint + " X.";
    const auto a = printed_points(run(rules, 1).model), b = printed_points(run(rules, 1, 1).model),
               c = printed_points(run(rules, 2).model);
    ASSERT_EQ(a.size(), 20u);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
}

TEST(Scatter, SurfaceChildrenFaceOutOfEachFace) {
    // On a 20 x 10 x 30 box each child's y is its face's normal: a unit cube
    // inserted at the point lies outside the box.
    auto r = run("Lot --> extrude(10) scatter(surface, 60, uniform) { primitiveCube() X }");
    ASSERT_EQ(r.errors, 0) << r.messages;
    const auto boxes = leaf_boxes(r.model);
    ASSERT_EQ(boxes.size(), 60u);
    const double e = 1e-4;
    for (const Box3& b : boxes) {
        EXPECT_NEAR(b.size().x * b.size().y * b.size().z, 1.0, 1e-3);
        const bool outside = b.min.x >= 20 - e || b.max.x <= e || b.min.y >= 10 - e || b.max.y <= e ||
                             b.min.z >= -e || b.max.z <= -30 + e;
        EXPECT_TRUE(outside) << b.min.x << " " << b.min.y << " " << b.min.z;
    }
}

TEST(Scatter, VolumeAndScopePointsLieInside) {
    for (const char* domain : {"volume", "scope"}) {
        auto r = run(std::string("Lot --> extrude(10) scatter(") + domain + ", 40, uniform) { P }\nP --> " +
                     kPrintPoint + " X.");
        ASSERT_EQ(r.errors, 0) << r.messages;
        const auto points = printed_points(r.model);
        ASSERT_EQ(points.size(), 40u) << domain;
        int upper = 0;
        for (const vec3& p : points) {
            EXPECT_TRUE(p.x >= 0 && p.x <= 20 && p.y >= 0 && p.y <= 10 && p.z >= -30 && p.z <= 0) << domain;
            upper += p.y > 5;
        }
        EXPECT_GT(upper, 5) << domain;  // spread through the height
        EXPECT_LT(upper, 35) << domain;
    }
    // The lot is not closed: volume falls back to its surface.
    auto r = run(std::string("Lot --> scatter(volume, 10, uniform) { P }\nP --> ") + kPrintPoint + " X.");
    for (const vec3& p : printed_points(r.model)) EXPECT_NEAR(p.y, 0.0, 1e-4);
}

TEST(Scatter, GaussianPointsGatherAboutTheMean) {
    // Mean at the scope's left (x = 0) with '0.1 (2 m along x): points near x = 0.
    auto r = run("Lot --> scatter(surface, 200, gaussian, left, '0.1) { P }\nP --> report(\"x\", scope.tx) X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    const ReportStats& left = r.model.stats.reports.at("x");
    EXPECT_EQ(left.n, 200u);
    EXPECT_GE(left.min, -1e-4);
    EXPECT_LT(left.sum / double(left.n), 3.0);
    // The default: the centre (x = 10) with '0.16.
    r = run("Lot --> scatter(scope, 200, gaussian) { P }\nP --> report(\"x\", scope.tx) X.");
    ASSERT_EQ(r.errors, 0) << r.messages;
    const ReportStats& centre = r.model.stats.reports.at("x");
    EXPECT_NEAR(centre.sum / double(centre.n), 10.0, 1.0);
    EXPECT_GT(centre.max - centre.min, 4.0);
}

TEST(Scatter, BadArgumentsAreErrorsAtTheirPosition) {
    auto r = run("Lot --> scatter(surface, -1, uniform) { X }");
    EXPECT_NE(r.messages.find("scatter.cga:1:26: error: scatter of -1 points"), std::string::npos) << r.messages;
    r = run("Lot --> scatter(surface, 3, uniform, left) { X }");
    EXPECT_NE(r.messages.find("error: a mean and a standard deviation are for a gaussian scatter only"),
              std::string::npos)
        << r.messages;
    r = run("Lot --> scatter(surface, 3, gaussian, center, -2) { X }");
    EXPECT_NE(r.messages.find("error: scatter standard deviation -2 is not a finite number of at least 0"),
              std::string::npos)
        << r.messages;
    r = run("Lot --> scatter(surface, 3, uniform) { A | B }");
    EXPECT_NE(r.messages.find("error: the block of 'scatter' is one sequence"), std::string::npos) << r.messages;
    r = run("Lot --> scatter(surface, 0, uniform) { X }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(r.model.leaves.size(), 0u);
}

}  // namespace
