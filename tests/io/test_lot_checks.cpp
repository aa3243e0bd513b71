// What the lot readers refuse or repair, the same way for GeoJSON and OBJ:
// spikes are removed (warned), self-intersecting polygons are warned and
// skipped with where they cross, and lon/lat lots across the antimeridian are
// detected without a "crs" and unwrapped. Lot files that are not regular
// files are refused without a wait.
#include "proclod/io.hpp"
#include "interp/derive.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace {

using namespace proclod;
namespace fs = std::filesystem;

class LotChecks : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = test::fresh_temp_dir("lotchecks", ::testing::UnitTest::GetInstance()->current_test_info()->name());
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string write(const std::string& name, const std::string& text) {
        std::ofstream(dir_ / name, std::ios::binary) << text;
        return (dir_ / name).string();
    }
    // A FeatureCollection of Polygons given by their rings' JSON, after `head`.
    std::string geojson(const std::string& name, const std::vector<std::string>& polygons,
                        const std::string& head = "") {
        std::string s = "{\"type\":\"FeatureCollection\"," + head + "\"features\":[";
        for (std::size_t i = 0; i < polygons.size(); ++i)
            s += std::string(i ? "," : "") +
                 "{\"type\":\"Feature\",\"properties\":{},\"geometry\":{\"type\":\"Polygon\",\"coordinates\":[" +
                 polygons[i] + "]}}";
        return write(name, s + "]}");
    }
    static std::string text(const Diagnostics& d) {
        std::ostringstream s;
        d.print(s);
        return s.str();
    }
    static double area(const std::vector<vec3>& loop) {  // seen from +y, x east, z = -north
        double twice = 0.0;
        for (std::size_t i = 0; i < loop.size(); ++i) {
            const vec3 &a = loop[i], &b = loop[(i + 1) % loop.size()];
            twice += a.x * (-b.z) - b.x * (-a.z);
        }
        return 0.5 * twice;
    }
    fs::path dir_;
};

TEST_F(LotChecks, SpikeIsRemovedNotCalledZeroArea) {
    // A 10 x 10 square with a spike 1,000 km long: the spike made the area look
    // negligible against the extent.
    Diagnostics d;
    const auto lots = read_lots(
        geojson("spike.geojson", {"[[0,0],[10,0],[10,10],[5,10],[5,1000000],[5,10],[0,10],[0,0]]"}), d);
    ASSERT_EQ(lots.size(), 1u) << text(d);
    EXPECT_EQ(lots[0].polygon.outer.size(), 5u);  // (5, 10) stays: a collinear point, not a spike
    EXPECT_NEAR(area(lots[0].polygon.outer), 100.0, 1e-9);
    EXPECT_EQ(d.warning_count(), 1);
    EXPECT_NE(text(d).find("feature 0: polygon has a spike (its boundary runs out and back along one line): 2 "
                           "vertices removed"),
              std::string::npos)
        << text(d);
    // Spikes at the seam of the ring, and a spike with a collinear run back.
    Diagnostics d2;
    const auto seam = read_lots(
        geojson("seam.geojson", {"[[5,10],[5,30],[5,20],[5,10],[0,10],[0,0],[10,0],[10,10],[5,10]]"}), d2);
    ASSERT_EQ(seam.size(), 1u) << text(d2);
    EXPECT_NEAR(area(seam[0].polygon.outer), 100.0, 1e-9);
    // Nothing but a spike: said so, not "zero area".
    Diagnostics d3;
    EXPECT_TRUE(read_lots(geojson("line.geojson", {"[[0,0],[10,0],[20,0],[10,0],[0,0]]"}), d3).empty());
    EXPECT_NE(text(d3).find("nothing but spikes"), std::string::npos) << text(d3);
    // The same in OBJ lots.
    Diagnostics d4;
    const auto obj = read_lots(write("spike.obj", "v 0 0 0\nv 10 0 0\nv 10 0 -10\nv 5 0 -10\nv 5 0 -1000000\n"
                                                  "v 0 0 -10\nf 1 2 3 4 5 4 6\n"),
                               d4);
    ASSERT_EQ(obj.size(), 1u) << text(d4);
    EXPECT_EQ(obj[0].polygon.outer.size(), 5u);
    EXPECT_NE(text(d4).find("face 0: face has a spike"), std::string::npos) << text(d4);
}

TEST_F(LotChecks, SelfIntersectingPolygonsAreWarnedAndSkipped) {
    Diagnostics d;
    const auto lots = read_lots(geojson("x.geojson", {
                                                         "[[0,0],[10,0],[10,10],[0,10],[0,0]]",  // fine
                                                         "[[0,0],[10,0],[10,10],[4,-3],[0,10],[0,0]]",
                                                         "[[0,0],[10,10],[10,0],[0,10],[0,0]]",  // bow tie
                                                         "[[0,0],[10,0],[10,10],[0,10],[0,0]],"
                                                         "[[2,2],[12,2],[12,4],[2,4],[2,2]]",  // hole pokes out
                                                     }),
                                d);
    ASSERT_EQ(lots.size(), 1u) << text(d);
    const std::string t = text(d);
    EXPECT_NE(t.find("feature 1: polygon is self-intersecting: the outer ring crosses itself near x = 3.076923077, "
                     "y = 0; skipped"),
              std::string::npos)
        << t;
    EXPECT_NE(t.find("feature 2: polygon is self-intersecting: its lobes' areas cancel (the ring crosses itself "
                     "near x = 5, y = 5); skipped"),
              std::string::npos)
        << t;
    EXPECT_NE(t.find("feature 3: polygon is self-intersecting: the outer ring and hole 1 cross near x = 10, y = "),
              std::string::npos)
        << t;
    EXPECT_EQ(d.warning_count(), 3) << t;
    // A ring that touches itself at a vertex (as OpenStreetMap rings may) is not a crossing.
    Diagnostics d2;
    EXPECT_EQ(read_lots(geojson("touch.geojson", {"[[0,0],[10,0],[10,10],[5,0],[0,10],[0,0]]"}), d2).size(), 1u)
        << text(d2);
    // OBJ lots the same way.
    Diagnostics d3;
    EXPECT_TRUE(read_lots(write("x.obj", "v 0 0 0\nv 10 0 0\nv 10 0 -10\nv 4 0 3\nv 0 0 -10\nf 1 2 3 4 5\n"
                                         "f 1 3 2 5\n"),
                          d3)
                    .empty());
    EXPECT_NE(text(d3).find("face 0: face is self-intersecting: the face crosses itself near x = 3.076923077, z = 0"),
              std::string::npos)
        << text(d3);
    EXPECT_NE(text(d3).find("face 1: face is self-intersecting: its lobes' areas cancel"), std::string::npos)
        << text(d3);
}

TEST_F(LotChecks, SelfIntersectionCheckTakesLargeRings) {
    // A circle of 200,000 vertices: the sweep compares only edges whose x
    // ranges overlap (a quadratic check would run into the test's timeout).
    std::ostringstream ring;
    ring.precision(12);
    ring << "[";
    const int n = 200000;
    for (int i = 0; i <= n; ++i) {
        const double a = 2 * 3.14159265358979 * (i % n) / n;
        ring << (i ? "," : "") << "[" << 1000 * std::cos(a) << "," << 1000 * std::sin(a) << "]";
    }
    ring << "]";
    Diagnostics d;
    const auto lots = read_lots(geojson("circle.geojson", {ring.str()}), d);
    ASSERT_EQ(lots.size(), 1u) << text(d);
    EXPECT_EQ(d.warning_count(), 0) << text(d);
}

TEST_F(LotChecks, LonLatAcrossTheAntimeridianWithoutCrsIsDetected) {
    // 0.0002 degrees of longitude across 180, 0.0001 of latitude at 16 S:
    // 21.4 x 11.1 m, not a 360 m x 1 cm sliver.
    const std::string ring = "[[179.9999,-16.0],[-179.9999,-16.0],[-179.9999,-15.9999],[179.9999,-15.9999],"
                             "[179.9999,-16.0]]";
    Diagnostics d;
    LotSource source;
    const auto lots = read_lots(geojson("a.geojson", {ring}), d, &source);
    ASSERT_EQ(lots.size(), 1u) << text(d);
    EXPECT_TRUE(source.geographic);
    EXPECT_NEAR(area(lots[0].polygon.outer), 21.41 * 11.07, 1.0);  // counter-clockwise too
    EXPECT_EQ(d.warning_count(), 1) << text(d);
    EXPECT_NE(text(d).find("a.geojson: warning: polygons cross the antimeridian"), std::string::npos) << text(d);
    EXPECT_NE(text(d).find("urn:ogc:def:crs:OGC:1.3:CRS84"), std::string::npos) << text(d);

    // With a declared CRS84: the same lot, and no guess to warn about.
    Diagnostics d2;
    const auto declared = read_lots(
        geojson("b.geojson", {ring}, R"("crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:OGC:1.3:CRS84"}},)"),
        d2);
    ASSERT_EQ(declared.size(), 1u);
    EXPECT_NEAR(area(declared[0].polygon.outer), area(lots[0].polygon.outer), 1e-6);
    EXPECT_EQ(d2.warning_count(), 0) << text(d2);

    // A hole across it too, and a second lot west of it: one frame for all.
    Diagnostics d3;
    const auto two = read_lots(
        geojson("c.geojson",
                {"[[179.999,-16.0],[-179.999,-16.0],[-179.999,-15.999],[179.999,-15.999],[179.999,-16.0]],"
                 "[[179.9995,-15.9995],[179.9995,-15.9992],[-179.9995,-15.9992],[-179.9995,-15.9995],"
                 "[179.9995,-15.9995]]",
                 "[[-179.998,-16.0],[-179.997,-16.0],[-179.997,-15.999],[-179.998,-15.999],[-179.998,-16.0]]"}),
        d3);
    ASSERT_EQ(two.size(), 2u) << text(d3);
    ASSERT_EQ(two[0].polygon.holes.size(), 1u);
    EXPECT_NEAR(area(two[0].polygon.outer), 214.1 * 110.7, 30.0);
    EXPECT_LT(area(two[0].polygon.holes[0]), 0.0);  // clockwise
    EXPECT_NEAR(-area(two[0].polygon.holes[0]), 107.0 * 33.2, 10.0);
    // The second lot lies east of the first, 107 m from its east side (0.001 degrees).
    double east0 = -1e9, west1 = 1e9;
    for (const vec3& p : two[0].polygon.outer) east0 = std::max(east0, p.x);
    for (const vec3& p : two[1].polygon.outer) west1 = std::min(west1, p.x);
    EXPECT_NEAR(west1 - east0, 107.0, 1.0);
}

// Lot properties reach the rules typed like the attribute's declaration, as
// --attr values do: a number attribute given "12 m" (or "0x10") keeps its
// default, with a warning naming the lot, instead of becoming 12 (or 16).
TEST_F(LotChecks, LotAttributesAreTypedByTheDeclaration) {
    Lot a = rectangle_lot(10, 10), b = a, c = a;
    a.name = "lots.geojson:feature 0";
    a.attributes["height"] = "12.5";
    b.name = "lots.geojson:feature 1";
    b.attributes["height"] = "12 m";
    c.name = "lots.geojson:feature 2";
    c.attributes["height"] = "0x10";
    c.attributes["label"] = "0x10";  // a string attribute takes any text
    const test::Derived r =
        test::derive_text("attr height = 3\nattr label = \"x\"\nLot --> extrude(height) Mass.\n", {a, b, c});
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(r.warnings, 2) << r.messages;
    EXPECT_NE(r.messages.find("lots.geojson:feature 1: warning: lot attribute 'height' expects a number (a decimal "
                              "such as 12 or -0.5e3), got '12 m'; the rule default is used"),
              std::string::npos)
        << r.messages;
    EXPECT_NE(r.messages.find("feature 2: warning: lot attribute 'height' expects a number"), std::string::npos)
        << r.messages;
    const auto height = [&](const Lot& lot) {
        return test::derive_text("attr height = 3\nLot --> extrude(height) Mass.\n", {lot}).model.bounds().size().y;
    };
    EXPECT_NEAR(height(a), 12.5, 1e-6);
    EXPECT_NEAR(height(b), 3.0, 1e-6);
    EXPECT_NEAR(height(c), 3.0, 1e-6);
}

TEST_F(LotChecks, LotFileThatIsAFifoIsRefusedAtOnce) {
    const std::string pipe = (dir_ / "lots.geojson").string();
    ASSERT_EQ(::mkfifo(pipe.c_str(), 0600), 0);
    Diagnostics d;
    auto result = std::async(std::launch::async, [&] { return read_lots(pipe, d); });
    if (result.wait_for(std::chrono::seconds(5)) != std::future_status::ready) {
        const int fd = ::open(pipe.c_str(), O_WRONLY | O_NONBLOCK);
        if (fd >= 0) ::close(fd);
        ADD_FAILURE() << "read_lots blocked on a FIFO";
    }
    EXPECT_TRUE(result.get().empty());
    EXPECT_NE(text(d).find("cannot read lot file: it is a named pipe (FIFO), not a regular file"), std::string::npos)
        << text(d);
}

}  // namespace
