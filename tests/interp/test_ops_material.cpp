// Materials: setMaterial (the same as set() per attribute) and resetMaterial
// for the shape, the geometry or both (the CGA reference's pages).
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <fstream>

using namespace proclod;

namespace {

using Result = test::Derived;

Result run(const std::string& src, const std::string& path = "test.cga") {
    return test::derive_text(src, {rectangle_lot(20, 30)}, {}, path);
}

std::vector<const Material*> materials_of(const Result& r, const std::string& name) {
    std::vector<const Material*> out;
    for (const Leaf& l : r.model.leaves)
        if (r.model.names[l.rule] == name) out.push_back(&r.model.materials[l.material]);
    return out;
}

std::size_t count(const Result& r, const std::string& name) { return test::count_named(r.model, name); }

}  // namespace

TEST(MaterialOps, SetMaterialSetsEachAttributeAsSetDoes) {
    // The reference's first example: red, with an opacity map (a built-in
    // image proclod does not have: a warning, its name kept).
    Result r = run("myMaterial = [ \"color.r\", \"1.0\", \"color.g\", \"0.0\", \"color.b\", \"0.0\", \"opacity\", \"0.5\",\n"
                   "               \"name\", \"Brick\", \"metallic\", \"0.25\" ]\n"
                   "Lot --> primitiveCube() setMaterial(myMaterial) Check\n"
                   "Check --> case material.color.rgb == \"#ff0000\" && material.name == \"Brick\" &&\n"
                   "               material.opacity == 0.5 && material.metallic == 0.25 : Ok.\n"
                   "          else : Bad.");
    EXPECT_EQ(r.errors + r.warnings, 0) << r.messages;
    ASSERT_EQ(count(r, "Ok"), 1u);
    Result s = run("Lot --> primitiveCube() set(material.color.r, 1) set(material.color.g, 0) set(material.color.b, 0)\n"
                   "    set(material.opacity, 0.5) set(material.name, \"Brick\") set(material.metallic, 0.25) Ok.");
    const Material& a = *materials_of(r, "Ok")[0];
    const Material& b = *materials_of(s, "Ok")[0];
    EXPECT_EQ(a.color, b.color);
    EXPECT_EQ(a.color, glm::vec4(1.0f, 0.0f, 0.0f, 0.5f));
    EXPECT_EQ(a.metallic, b.metallic);
    // Keys without a modelled effect (shininess, specular, the maps' tu ...) are accepted as set() accepts them.
    Result ignored = run("Lot --> setMaterial([\"shininess\", \"4\", \"specular.r\", \"1\", \"colormap.tu\", \"0.5\"]) X.");
    EXPECT_EQ(ignored.errors, 0) << ignored.messages;
}

TEST(MaterialOps, SetMaterialColormapResolvesItsImage) {
    const auto dir = test::fresh_temp_dir("MaterialOps", "Colormap");
    std::ofstream(dir / "wall.png") << "png";
    Result r = run("Lot --> setMaterial([\"colormap\", \"wall.png\"]) X.", (dir / "r.cga").string());
    EXPECT_EQ(r.errors, 0) << r.messages;
    ASSERT_EQ(materials_of(r, "X").size(), 1u);
    EXPECT_EQ(materials_of(r, "X")[0]->texture, "wall.png");
    EXPECT_NE(materials_of(r, "X")[0]->texture_file.find("wall.png"), std::string::npos);
    std::filesystem::remove_all(dir);
}

TEST(MaterialOps, SetMaterialErrors) {
    Result key = run("Lot -->\n    setMaterial([\"colour.r\", \"1\"]) X.");
    EXPECT_EQ(key.errors, 1) << key.messages;
    EXPECT_NE(key.messages.find("test.cga:2:17: error: setMaterial: element 0 ('colour.r') is not a material attribute"),
              std::string::npos)
        << key.messages;
    Result odd = run("Lot -->\n    setMaterial([\"color.r\", \"1\", \"color.g\"]) X.");
    EXPECT_EQ(odd.errors, 1) << odd.messages;
    EXPECT_NE(odd.messages.find("test.cga:2:17: error: setMaterial: the material has 3 elements"), std::string::npos)
        << odd.messages;
    Result not_array = run("Lot -->\n    setMaterial(\"color.r\") X.");
    EXPECT_EQ(not_array.errors, 1) << not_array.messages;
    EXPECT_NE(not_array.messages.find("test.cga:2:17: error: setMaterial: the material is a string"), std::string::npos)
        << not_array.messages;
    // A bad value is set()'s error; with a bad key nothing is set.
    Result value = run("Lot -->\n    setMaterial([\"color.r\", \"red\"]) X.");
    EXPECT_EQ(value.errors, 1) << value.messages;
    Result none = run("Lot --> setMaterial([\"color.g\", \"0\", \"nope\", \"1\"]) Check\n"
                      "Check --> case material.color.g == 1 : Ok. else : Bad.");
    EXPECT_EQ(count(none, "Ok"), 1u) << none.messages;
}

TEST(MaterialOps, ResetMaterialRestoresTheDefault) {
    Result r = run("Lot --> color(\"#ff0000\") set(material.opacity, 0.5) set(material.name, \"x\") resetMaterial() Check\n"
                   "Check --> case material.color.rgb == \"#ffffff\" && material.opacity == 1 && material.name == \"\" : Ok.\n"
                   "          else : Bad.");
    EXPECT_EQ(r.errors + r.warnings, 0) << r.messages;
    ASSERT_EQ(count(r, "Ok"), 1u);
    EXPECT_EQ(materials_of(r, "Ok")[0]->color, glm::vec4(1.0f));
    // shape and all reset the shape's; geometry leaves it.
    Result shape = run("Lot --> color(\"#ff0000\") resetMaterial(shape) X.");
    EXPECT_EQ(materials_of(shape, "X")[0]->color, glm::vec4(1.0f)) << shape.messages;
    Result all = run("Lot --> color(\"#ff0000\") resetMaterial(all) X.");
    EXPECT_EQ(materials_of(all, "X")[0]->color, glm::vec4(1.0f)) << all.messages;
    Result geometry = run("Lot --> color(\"#ff0000\") resetMaterial(geometry) X.");
    EXPECT_EQ(materials_of(geometry, "X")[0]->color, glm::vec4(1.0f, 0.0f, 0.0f, 1.0f)) << geometry.messages;
    Result bad = run("attr what = \"everything\"\nLot -->\n    resetMaterial(what) X.");
    EXPECT_EQ(bad.errors, 1) << bad.messages;
    EXPECT_NE(bad.messages.find("test.cga:3:19: error: resetMaterial: unknown target 'everything'"), std::string::npos)
        << bad.messages;
}

TEST(MaterialOps, ResetMaterialOfTheGeometryDropsTheAssetsMaterials) {
    // A red asset: as inserted its part is red; resetMaterial(geometry) gives
    // it the shape's material (CGA's default here), and the shape's own
    // colour after a reset of the geometry.
    const auto dir = test::fresh_temp_dir("MaterialOps", "Geometry");
    std::ofstream(dir / "a.mtl") << "newmtl red\nKd 1 0 0\n";
    std::ofstream(dir / "a.obj") << "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nusemtl red\nf 1 2 3\n";
    const std::string path = (dir / "r.cga").string();
    Result kept = run("Lot --> i(\"a.obj\") X.", path);
    ASSERT_EQ(kept.errors, 0) << kept.messages;
    EXPECT_EQ(materials_of(kept, "X")[0]->color, glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
    Result reset = run("Lot --> i(\"a.obj\") t(1, 0, 0) resetMaterial(geometry) X.", path);
    EXPECT_EQ(materials_of(reset, "X")[0]->color, glm::vec4(1.0f)) << reset.messages;
    Result shape_only = run("Lot --> i(\"a.obj\") resetMaterial() X.", path);
    EXPECT_EQ(materials_of(shape_only, "X")[0]->color, glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
    Result recolored = run("Lot --> i(\"a.obj\") resetMaterial(all) color(\"#0000ff\") X.", path);
    EXPECT_EQ(materials_of(recolored, "X")[0]->color, glm::vec4(0.0f, 0.0f, 1.0f, 1.0f));
    std::filesystem::remove_all(dir);
}

TEST(MaterialOps, AColourSharedBetweenShapesKeepsEachShapesOtherAttributes) {
    // Shapes that colour the same material alike share the result; a shape
    // whose material differs otherwise (its name, its opacity) keeps that.
    Result r = run("Lot --> split(x) { 5 : set(material.name, \"a\") color(\"#ff0000\") A\n"
                   "                 | 5 : color(\"#ff0000\") B\n"
                   "                 | 5 : set(material.opacity, 0.5) color(\"#ff0000\") C\n"
                   "                 | 5 : color(\"#ff000080\") D }");
    ASSERT_EQ(r.errors, 0) << r.messages;
    const auto a = materials_of(r, "A"), b = materials_of(r, "B"), c = materials_of(r, "C"), d = materials_of(r, "D");
    ASSERT_EQ(a.size(), 1u);
    ASSERT_EQ(b.size(), 1u);
    ASSERT_EQ(c.size(), 1u);
    ASSERT_EQ(d.size(), 1u);
    EXPECT_EQ(a[0]->color, b[0]->color);
    EXPECT_FLOAT_EQ(b[0]->color.a, 1.0f);
    EXPECT_FLOAT_EQ(c[0]->color.a, 0.5f);            // color("#rrggbb") leaves the opacity alone
    EXPECT_NEAR(d[0]->color.a, 128.0 / 255.0, 1e-6);  // "#rrggbboo" sets it
    EXPECT_EQ(d[0]->color.r, b[0]->color.r);
    // And many shapes coloured alike: one material in the model.
    Result many = run("Lot --> split(x) { 1 : color(\"#336699\") W }*");
    EXPECT_EQ(count(many, "W"), 20u);
    EXPECT_EQ(many.model.materials.size(), 1u);
}
