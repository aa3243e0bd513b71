// Tests of the city example (examples/city/, paper §6): the lot generator
// tools/gen_city, the four building grammars, the camera path, and the committed
// lots, LoD configuration and assets.
//
// The generators are built next to the CLI (PROCLOD_CLI's folder) by the default
// build target; these tests run them on a small city (40 lots).
#include "interp/derive.hpp"
#include "proclod/io.hpp"
#include "grammar/lod_config.hpp"
#include "lod/lod_pipeline.hpp"
#include "resolve/program.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
using namespace proclod;
using glm::dvec2;

namespace {

const fs::path kCityDir = fs::path(PROCLOD_SOURCE_DIR) / "examples" / "city";
const std::vector<std::string> kGrammars{"RowHouse", "Apartment", "ShopBlock", "Office"};
constexpr int kSmallCity = 40;

/// Triangles one building of each type has at full detail, as designed (the city's
/// README lists the spread of the 1,436-lot city, which lies well inside these).
const std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> kTriangleRange{
    {"RowHouse", {4'000, 25'000}},
    {"Apartment", {5'000, 60'000}},
    {"ShopBlock", {3'000, 60'000}},
    {"Office", {10'000, 120'000}},
};

std::string text(const Diagnostics& diags) {
    std::ostringstream s;
    diags.print(s);
    return s.str();
}

fs::path tool(const std::string& name) { return fs::path(PROCLOD_CLI).parent_path() / name; }

using proclod::test::read_file;

fs::path temp_dir(const std::string& name) { return proclod::test::fresh_temp_dir("city", name); }

/// Runs gen_city with `args`; false when it is missing or fails.
bool gen_city(const std::string& args) {
    const fs::path exe = tool("gen_city");
    if (!fs::exists(exe)) {
        ADD_FAILURE() << exe << " not found: build the default target (it builds tools/gen_city.cpp)";
        return false;
    }
    const std::string cmd = "\"" + exe.string() + "\" " + args + " > /dev/null";
    return std::system(cmd.c_str()) == 0;
}

// ------------------------------------------------------------------ polygons on the map

using Ring = std::vector<dvec2>;

double cross(dvec2 a, dvec2 b) { return a.x * b.y - a.y * b.x; }

double signed_area(const Ring& r) {
    double a = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) a += cross(r[i], r[(i + 1) % r.size()]);
    return 0.5 * a;
}

/// Do segments ab and cd meet (touching counts)?
bool segments_meet(dvec2 a, dvec2 b, dvec2 c, dvec2 d) {
    const double eps = 1e-9;
    auto orient = [](dvec2 p, dvec2 q, dvec2 r) { return cross(q - p, r - p); };
    auto on = [&](dvec2 p, dvec2 q, dvec2 r) {  // r on pq, given collinear
        return std::min(p.x, q.x) - eps <= r.x && r.x <= std::max(p.x, q.x) + eps && std::min(p.y, q.y) - eps <= r.y &&
               r.y <= std::max(p.y, q.y) + eps;
    };
    const double d1 = orient(a, b, c), d2 = orient(a, b, d), d3 = orient(c, d, a), d4 = orient(c, d, b);
    if (((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps)))
        return true;
    return (std::abs(d1) <= eps && on(a, b, c)) || (std::abs(d2) <= eps && on(a, b, d)) ||
           (std::abs(d3) <= eps && on(c, d, a)) || (std::abs(d4) <= eps && on(c, d, b));
}

/// O(n^2): no two edges that are not neighbours meet.
bool is_simple(const Ring& r) {
    const std::size_t n = r.size();
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
            if (j == i + 1 || (i == 0 && j == n - 1)) continue;
            if (segments_meet(r[i], r[(i + 1) % n], r[j], r[(j + 1) % n])) return false;
        }
    return true;
}

/// Strictly inside (ray casting; points on the boundary may go either way).
bool inside(dvec2 p, const Ring& r) {
    bool in = false;
    for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++)
        if ((r[i].y > p.y) != (r[j].y > p.y) && p.x < r[j].x + (p.y - r[j].y) * (r[i].x - r[j].x) / (r[i].y - r[j].y))
            in = !in;
    return in;
}

double distance_to_boundary(dvec2 p, const Ring& r) {
    double best = 1e30;
    for (std::size_t i = 0; i < r.size(); ++i) {
        const dvec2 a = r[i], b = r[(i + 1) % r.size()];
        const double t = std::clamp(glm::dot(p - a, b - a) / std::max(1e-12, glm::dot(b - a, b - a)), 0.0, 1.0);
        best = std::min(best, glm::length(p - (a + t * (b - a))));
    }
    return best;
}

struct Feature {
    Ring ring;  ///< without the closing point
    std::string start_rule;
    nlohmann::json properties;
};

/// The features of a gen_city file; fails the test on anything malformed.
std::vector<Feature> read_features(const fs::path& path) {
    std::vector<Feature> out;
    const nlohmann::json root = nlohmann::json::parse(read_file(path), nullptr, false);
    EXPECT_FALSE(root.is_discarded()) << path << " is not JSON";
    if (root.is_discarded()) return out;
    EXPECT_EQ(root.value("type", ""), "FeatureCollection");
    for (const nlohmann::json& f : root["features"]) {
        Feature feature;
        EXPECT_EQ(f["geometry"]["type"], "Polygon");
        const nlohmann::json& rings = f["geometry"]["coordinates"];
        EXPECT_EQ(rings.size(), 1u) << "a lot has holes";
        for (const nlohmann::json& p : rings[0]) feature.ring.push_back({p[0].get<double>(), p[1].get<double>()});
        EXPECT_GE(feature.ring.size(), 4u);
        EXPECT_EQ(feature.ring.front(), feature.ring.back()) << "ring not closed";
        feature.ring.pop_back();
        feature.properties = f["properties"];
        feature.start_rule = feature.properties.value("startRule", "");
        out.push_back(std::move(feature));
    }
    return out;
}

/// A small city: lots and LoD config in a fresh folder.
struct SmallCity {
    fs::path dir, lots, config;
};

SmallCity small_city(const std::string& name, int seed, int buildings = kSmallCity) {
    SmallCity c{temp_dir(name), {}, {}};
    c.lots = c.dir / "lots.geojson";
    c.config = c.dir / "lod.toml";
    EXPECT_TRUE(gen_city("--buildings " + std::to_string(buildings) + " --seed " + std::to_string(seed) + " --out \"" +
                         c.lots.string() + "\" --camera-out \"" + c.config.string() + "\""));
    return c;
}

}  // namespace

// ======================================================================== generator

TEST(City, GeneratorMakesExactlyTheLotsAskedAllValidPolygons) {
    const SmallCity c = small_city("valid", 7);
    const std::vector<Feature> lots = read_features(c.lots);
    ASSERT_EQ(lots.size(), std::size_t(kSmallCity));
    for (std::size_t k = 0; k < lots.size(); ++k) {
        const Ring& r = lots[k].ring;
        EXPECT_GE(r.size(), 3u) << "lot " << k;
        EXPECT_GT(signed_area(r), 50.0) << "lot " << k << " is clockwise or tiny";
        EXPECT_TRUE(is_simple(r)) << "lot " << k << " intersects itself";
        EXPECT_GE(glm::length(r[1] - r[0]), 5.0) << "lot " << k << ": street front (first edge) too short";
    }
    // Also where the grid is the largest and smallest it gets.
    for (const int n : {5, 8, 250}) {
        const SmallCity other = small_city("valid_" + std::to_string(n), 3, n);
        const std::vector<Feature> f = read_features(other.lots);
        EXPECT_EQ(f.size(), std::size_t(n));
        for (const Feature& lot : f) EXPECT_TRUE(signed_area(lot.ring) > 50.0 && is_simple(lot.ring));
    }
}

TEST(City, GeneratorLotsDoNotOverlap) {
    const std::vector<Feature> lots = read_features(small_city("overlap", 7).lots);
    ASSERT_EQ(lots.size(), std::size_t(kSmallCity));
    for (std::size_t k = 0; k < lots.size(); ++k) {
        // Interior samples: the centroid and points toward every vertex.
        const Ring& r = lots[k].ring;
        dvec2 c(0.0);
        for (const dvec2& p : r) c += p / double(r.size());
        std::vector<dvec2> samples{c};
        for (const dvec2& p : r)
            for (const double t : {0.5, 0.9}) samples.push_back(c + t * (p - c));
        int tested = 0;
        for (const dvec2& s : samples) {
            if (!inside(s, r)) continue;
            ++tested;
            for (std::size_t m = 0; m < lots.size(); ++m)
                EXPECT_TRUE(m == k || !inside(s, lots[m].ring)) << "lots " << k << " and " << m << " overlap";
        }
        EXPECT_GT(tested, 0) << "lot " << k;
    }
}

TEST(City, GeneratorIsDeterministic) {
    const SmallCity a = small_city("det_a", 7), b = small_city("det_b", 7), c = small_city("det_c", 8);
    EXPECT_EQ(read_file(a.lots), read_file(b.lots));
    EXPECT_EQ(read_file(a.config), read_file(b.config));
    EXPECT_NE(read_file(a.lots), read_file(c.lots));
    EXPECT_NE(read_file(a.config), read_file(c.config));
}

TEST(City, GeneratorUsesEveryGrammar) {
    const std::vector<Feature> lots = read_features(small_city("grammars", 7).lots);
    const std::map<std::string, std::string> prefix{
        {"RowHouse", "row."}, {"Apartment", "apt."}, {"ShopBlock", "shop."}, {"Office", "off."}};
    std::set<std::string> used;
    for (const Feature& f : lots) {
        ASSERT_TRUE(prefix.count(f.start_rule)) << "unknown start rule '" << f.start_rule << "'";
        used.insert(f.start_rule);
        // Every attribute is the lot's own grammar's.
        for (const auto& [key, value] : f.properties.items())
            if (key != "startRule" && key != "id") {
                EXPECT_EQ(key.rfind(prefix.at(f.start_rule), 0), 0u) << key << " on a " << f.start_rule;
            }
    }
    EXPECT_EQ(used, std::set<std::string>(kGrammars.begin(), kGrammars.end()));
}

// ======================================================================== grammars

TEST(City, SmallCityDerivesEveryGrammarWithinItsTriangleRange) {
    const SmallCity c = small_city("derive", 7);
    Diagnostics diags;
    const std::vector<Lot> lots = read_lots(c.lots.string(), diags);
    ASSERT_EQ(lots.size(), std::size_t(kSmallCity));
    auto program = load_program((kCityDir / "city.cga").string(), diags);
    ASSERT_TRUE(program);
    ASSERT_EQ(diags.error_count(), 0) << text(diags);

    DeriveOptions options;
    const Model model = derive(*program, lots, options, diags);
    EXPECT_EQ(diags.error_count(), 0) << text(diags);
    EXPECT_EQ(diags.warning_count(), 0) << text(diags);
    // Every product carries its lot's start rule as a tag.
    for (const std::string& g : kGrammars) {
        const int tag = model.find_name_id(g);
        ASSERT_GE(tag, 0) << g;
        std::size_t leaves = 0, inserts = 0;
        for (const Leaf& l : model.leaves) {
            const auto& tags = model.tag_sets[l.tags];
            if (!std::binary_search(tags.begin(), tags.end(), std::uint32_t(tag))) continue;
            ++leaves;
            inserts += l.asset >= 0;
        }
        EXPECT_GT(leaves, 0u) << g << " made nothing";
        EXPECT_GT(inserts, 0u) << g << " inserted no asset";
    }

    // One building at a time: its triangles lie in the range designed for its type.
    // (Alone, a lot draws other random numbers than in the city, which seeds each lot
    // by its index; the ranges hold for any.)
    options.threads = 1;
    for (const Lot& lot : lots) {
        Diagnostics d;
        const std::uint64_t tris = derive(*program, {lot}, options, d).triangle_count();
        const auto [lo, hi] = kTriangleRange.at(lot.start_rule);
        EXPECT_GE(tris, lo) << lot.name << " (" << lot.start_rule << ")";
        EXPECT_LE(tris, hi) << lot.name << " (" << lot.start_rule << ")";
    }
}

TEST(City, EveryGrammarRunsOnItsOwn) {
    // Each grammar is a rule file of its own (with its own inserts, no LoD), given the
    // city's folder for its assets, on a rectangle and on a skewed pentagon.
    const fs::path dir = temp_dir("alone");
    const fs::path lots = dir / "lots.geojson";
    std::ofstream(lots) << R"({"type":"FeatureCollection","features":[
        {"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[[[0,0],[24,0],[24,16],[0,16],[0,0]]]}},
        {"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[[[40,0],[66,-2],[64,14],[52,17],[41,16],[40,0]]]}}]})";
    for (const char* file : {"rowhouse.cga", "apartment.cga", "shopblock.cga", "office.cga"}) {
        Diagnostics diags;
        auto program = load_program((kCityDir / "rules" / file).string(), diags);
        ASSERT_TRUE(program) << file;
        DeriveOptions options;
        options.asset_root = kCityDir.string();
        const Model model = derive(*program, read_lots(lots.string(), diags), options, diags);
        EXPECT_EQ(diags.error_count() + diags.warning_count(), 0) << file << "\n" << text(diags);
        EXPECT_GT(model.triangle_count(), 5000u) << file;
    }
}

// ======================================================================== camera path

/// Every frame of the path is 1.7 m above a street: not inside a lot and not close
/// to one, and the camera moves smoothly.
void expect_path_on_streets(const fs::path& lots_path, const fs::path& config_path) {
    const std::vector<Feature> lots = read_features(lots_path);
    Diagnostics diags;
    LodConfig config;
    ASSERT_TRUE(load_lod_config(config_path.string(), config, diags)) << text(diags);
    ASSERT_GE(config.keys.size(), 2u);
    ASSERT_GE(config.frame_count(), 300);
    vec3 previous(0.0);
    for (int i = 0; i < config.frame_count(); ++i) {
        const Camera cam = config.camera_at_frame(i);
        EXPECT_NEAR(cam.position.y, 1.7, 1e-9) << "frame " << i;
        EXPECT_GT(glm::length(cam.look_at - cam.position), 1.0) << "frame " << i;
        const dvec2 map{cam.position.x, -cam.position.z};  // world (x, y, z) = map (x, -z)
        for (std::size_t k = 0; k < lots.size(); ++k) {
            EXPECT_FALSE(inside(map, lots[k].ring)) << "frame " << i << " is inside lot " << k;
            EXPECT_GT(distance_to_boundary(map, lots[k].ring), 2.0) << "frame " << i << " grazes lot " << k;
        }
        if (i > 0) {
            EXPECT_LT(glm::length(cam.position - previous), 15.0) << "the camera jumps at frame " << i;
        }
        previous = cam.position;
    }
}

TEST(City, CameraPathDrivesAlongTheStreets) {
    const SmallCity c = small_city("camera", 7);
    expect_path_on_streets(c.lots, c.config);
    expect_path_on_streets(kCityDir / "lots.geojson", kCityDir / "lod.toml");
}

TEST(City, LodRewriteGivesEveryAssetInsertLoD) {
    const SmallCity c = small_city("lod", 7);
    Diagnostics diags;
    LodPipeline lp;
    ASSERT_TRUE(prepare_lod((kCityDir / "city.cga").string(), c.config.string(), "", lp, diags)) << text(diags);
    EXPECT_EQ(diags.warning_count(), 0) << text(diags);
    // city.cga holds every i() of the four grammars (14 asset rules); all become InsertLoD.
    EXPECT_EQ(lp.inserts_replaced, 14);
    EXPECT_TRUE(lp.keep && lp.keep->uses_camera());
}

// ======================================================================== committed files

TEST(City, CommittedLotsAndConfigAreWhatGenCityWrites) {
    const fs::path dir = temp_dir("committed");
    ASSERT_TRUE(gen_city("--out \"" + (dir / "lots.geojson").string() + "\" --camera-out \"" +
                         (dir / "lod.toml").string() + "\""));
    EXPECT_TRUE(read_file(dir / "lots.geojson") == read_file(kCityDir / "lots.geojson"))
        << "examples/city/lots.geojson is not gen_city's default output; regenerate it (README)";
    EXPECT_TRUE(read_file(dir / "lod.toml") == read_file(kCityDir / "lod.toml"))
        << "examples/city/lod.toml is not gen_city's default output; regenerate it (README)";
}

TEST(City, CommittedAssetsAreWhatGenCityAssetsWrites) {
    const fs::path exe = tool("gen_city_assets");
    ASSERT_TRUE(fs::exists(exe)) << exe << " not found: build the default target";
    const fs::path dir = temp_dir("assets");
    ASSERT_EQ(std::system(("\"" + exe.string() + "\" \"" + dir.string() + "\" > /dev/null").c_str()), 0);
    std::size_t files = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        ++files;
        const fs::path committed = kCityDir / "assets" / entry.path().filename();
        EXPECT_TRUE(read_file(entry.path()) == read_file(committed))
            << committed << " differs from gen_city_assets' output; regenerate the assets (README)";
    }
    EXPECT_EQ(files, 12u);  // 11 OBJ files and city.mtl
    std::size_t committed = 0;
    for (const auto& entry : fs::directory_iterator(kCityDir / "assets")) committed += entry.is_regular_file();
    EXPECT_EQ(committed, files) << "examples/city/assets holds files gen_city_assets does not write";
}

TEST(City, FullCityHasThePapersSize) {
    // Paper §6: 1,436 buildings, 17.0 million polygons; we aim within 10%.
    Diagnostics diags;
    const std::vector<Lot> lots = read_lots((kCityDir / "lots.geojson").string(), diags);
    ASSERT_EQ(lots.size(), 1436u);
    auto program = load_program((kCityDir / "city.cga").string(), diags);
    ASSERT_TRUE(program);
    const Model model = derive(*program, lots, DeriveOptions{}, diags);
    EXPECT_EQ(diags.error_count() + diags.warning_count(), 0) << text(diags);
    EXPECT_GE(model.triangle_count(), 15'300'000u);
    EXPECT_LE(model.triangle_count(), 18'700'000u);
}
