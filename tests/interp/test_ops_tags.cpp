// Component tags: tag, deleteTags, geometry.hasTags, geometry.tags and how
// comp's isTagged and the other operations read and keep them (the CGA
// reference's tag, deleteTags and "Geometry Tagging: Essential Knowledge"
// pages, hand computed).
#include "test_support.hpp"

#include <gtest/gtest.h>

using namespace proclod;

namespace {

using Result = test::Derived;

Result run(const std::string& src, std::vector<Lot> lots = {rectangle_lot(20, 30)}) {
    return test::derive_text(src, lots);
}

std::size_t count(const Result& r, const std::string& name) { return test::count_named(r.model, name); }

}  // namespace

TEST(TagOps, TagMarksEveryFaceForIsTagged) {
    // A box's six faces all carry the tag; a query matches its subtags' parents.
    Result r = run("Lot --> extrude(5) tag(\"Facade.Front\")\n"
                   "    comp(f) { isTagged(\"Facade\") : T | all : U }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "T"), 6u);
    EXPECT_EQ(count(r, "U"), 0u);
    Result side = run("Lot --> extrude(5) tag(\"Facade.Front\") comp(f) { isTagged(\"Facade.Side\") : T | all : U }");
    EXPECT_EQ(count(side, "T"), 0u) << side.messages;
    EXPECT_EQ(count(side, "U"), 6u);
    Result wild = run("Lot --> extrude(5) tag(\"Facade.Front\") comp(f) { isTagged(\"?.Front\") : T | all : U }");
    EXPECT_EQ(count(wild, "T"), 6u) << wild.messages;
}

TEST(TagOps, TagOnAPlainLotAndTheAutoTagsKept) {
    Result r = run("Lot --> tag(\"Ground\") comp(f) { isTagged(\"Ground\") : T | all : U }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "T"), 1u);
    // After extrude, a user tag joins the auto-tags: the top is still "extrude.top".
    Result both = run("Lot --> extrude(5) tag(\"Mine\")\n"
                      "    comp(f) { isTagged(\"extrude.top\") : Top | isTagged(\"Mine\") : Other }");
    EXPECT_EQ(count(both, "Top"), 1u) << both.messages;
    EXPECT_EQ(count(both, "Other"), 5u);
}

TEST(TagOps, GeometryTagsAreSortedAndFiltered) {
    // extrude(5) tags bottom, outer sides and top; "Z" joins them; sorted alphabetically.
    Result r = run("Lot --> extrude(5) tag(\"Z\") Check\n"
                   "Check --> case size(geometry.tags()) == 4 && geometry.tags()[0] == \"Z\" &&\n"
                   "         geometry.tags()[1] == \"extrude.bottom\" && geometry.tags()[3] == \"extrude.top\" : Ok.\n"
                   "    else : Bad.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "Ok"), 1u);
    // With a query, only matching tags; the components argument faces keeps them, edges has none.
    Result q = run("Lot --> extrude(5) tag(\"Z\") Check\n"
                   "Check --> case size(geometry.tags(\"extrude\")) == 3 && size(geometry.tags(\"extrude.side\", faces)) == 1 &&\n"
                   "         size(geometry.tags(\"\", edges)) == 0 : Ok.\n"
                   "    else : Bad.");
    EXPECT_EQ(count(q, "Ok"), 1u) << q.messages;
}

TEST(TagOps, WildcardsAreFilteredOutOfTheName) {
    Result r = run("Lot --> tag(\"a*b?\") Check\nCheck --> case size(geometry.tags()) == 1 && geometry.tags()[0] == \"ab\" : Ok. else : Bad.");
    EXPECT_EQ(count(r, "Ok"), 1u) << r.messages;
    // A name of wildcards only tags nothing.
    Result none = run("Lot --> tag(\"*?\") Check\nCheck --> case geometry.hasTags() : Bad. else : Ok.");
    EXPECT_EQ(count(none, "Ok"), 1u) << none.messages;
}

TEST(TagOps, HasTags) {
    Result r = run("Lot --> roofGable(byHeight, 4) Check\n"
                   "Check --> case geometry.hasTags() && geometry.hasTags(\"roof\") && geometry.hasTags(\"roof.side\", faces) &&\n"
                   "         !geometry.hasTags(\"extrude\") && !geometry.hasTags(\"roof\", edges) &&\n"
                   "         !geometry.hasTags(\"roof\", vertices) && geometry.hasTags(\"roof\", all) : Ok.\n"
                   "    else : Bad.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "Ok"), 1u);
    Result plain = run("Lot --> Check\nCheck --> case geometry.hasTags() : Bad. else : Ok.");
    EXPECT_EQ(count(plain, "Ok"), 1u) << plain.messages;
}

TEST(TagOps, DeleteTags) {
    // A query deletes what it matches; other tags stay.
    Result r = run("Lot --> extrude(5) tag(\"Keep.Me\") deleteTags(\"extrude\")\n"
                   "    comp(f) { isTagged(\"extrude\") : Auto | isTagged(\"Keep\") : Mine | all : None }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "Auto"), 0u);
    EXPECT_EQ(count(r, "Mine"), 6u);
    // No query: every tag; faces: the face tags; edges and vertices: none to delete.
    Result all = run("Lot --> extrude(5) tag(\"Keep\") deleteTags() Check\nCheck --> case geometry.hasTags() : Bad. else : Ok.");
    EXPECT_EQ(count(all, "Ok"), 1u) << all.messages;
    Result faces = run("Lot --> extrude(5) deleteTags(\"\", faces) Check\nCheck --> case geometry.hasTags() : Bad. else : Ok.");
    EXPECT_EQ(count(faces, "Ok"), 1u) << faces.messages;
    Result edges = run("Lot --> extrude(5) deleteTags(\"extrude\", edges) Check\nCheck --> case geometry.hasTags(\"extrude.top\") : Ok. else : Bad.");
    EXPECT_EQ(count(edges, "Ok"), 1u) << edges.messages;
    // A subtag query leaves its parent's other children.
    Result sub = run("Lot --> extrude(5) deleteTags(\"extrude.top\") Check\n"
                     "Check --> case !geometry.hasTags(\"extrude.top\") && geometry.hasTags(\"extrude.bottom\") : Ok. else : Bad.");
    EXPECT_EQ(count(sub, "Ok"), 1u) << sub.messages;
}

TEST(TagOps, ComponentsAndTransformsKeepUserTags) {
    // comp gives each face component its face's tags; t, r, s keep them.
    Result r = run("Lot --> extrude(5) tag(\"House\") t(1, 2, 3) r(0, 30, 0) s(10, 5, 10)\n"
                   "    comp(f) { top : Top | side : Side }\n"
                   "Top --> case geometry.hasTags(\"House\") && geometry.hasTags(\"extrude.top\") : Ok. else : Bad.\n"
                   "Side --> case geometry.hasTags(\"House\") && !geometry.hasTags(\"extrude.top\") : Ok. else : Bad.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "Ok"), 5u);
    EXPECT_EQ(count(r, "Bad"), 0u);
    // A tag on one component only: the others have none.
    Result one = run("Lot --> extrude(5) comp(f) { top : tag(\"Roof\") X | all : X }\n"
                     "X --> case geometry.hasTags(\"Roof\") : T. else : U.");
    EXPECT_EQ(count(one, "T"), 1u) << one.messages;
    EXPECT_EQ(count(one, "U"), 5u);
}

TEST(TagOps, OperationsThatReplaceTheGeometryClearTags) {
    // The reference: primitives, i() and resetGeometry replace the geometry asset.
    for (const char* op : {"primitiveCube()", "i(\"builtin:cube\")", "resetGeometry()"}) {
        Result r = run(std::string("Lot --> extrude(5) tag(\"A\") ") + op + " Check\nCheck --> case geometry.hasTags(\"A\") : Bad. else : Ok.");
        EXPECT_EQ(r.errors, 0) << op << "\n" << r.messages;
        EXPECT_EQ(count(r, "Ok"), 1u) << op;
    }
}

TEST(TagOps, EdgeTagsAreTheEdgesOwnAndVerticesHaveNone) {
    Result r = run("Lot --> extrude(5) tag(\"E\", edges) tag(\"V\", vertices) tag(\"F\", faces) tag(\"A\", auto) Check\n"
                   "Check --> case geometry.hasTags(\"F\", faces) && geometry.hasTags(\"A\") && !geometry.hasTags(\"E\", faces) &&\n"
                   "         geometry.hasTags(\"E\", edges) && geometry.hasTags(\"E\") && !geometry.hasTags(\"F\", edges) &&\n"
                   "         !geometry.hasTags(\"V\") : Ok. else : Bad.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "Ok"), 1u);
    // comp(e) selects the tagged edges; comp(f)'s faces keep their edges' tags.
    Result e = run("Lot --> extrude(5) comp(f) { top : tag(\"Rim\", edges) X | all : X }\n"
                   "X --> comp(e) { isTagged(\"Rim\") : T | all : U }");
    EXPECT_EQ(count(e, "T"), 4u) << e.messages;
    EXPECT_EQ(count(e, "U"), 20u);
    Result f = run("Lot --> tag(\"Rim\", edges) extrude(5) comp(f) { top : X }\n"
                   "X --> case geometry.hasTags(\"Rim\", edges) : Bad. else : Ok.");
    EXPECT_EQ(count(f, "Ok"), 1u) << f.messages;  // extrude makes new edges (not carried: the row says so)
    Result del = run("Lot --> tag(\"Rim\", edges) tag(\"Rim\") deleteTags(\"Rim\", edges) Check\n"
                     "Check --> case geometry.hasTags(\"Rim\", faces) && !geometry.hasTags(\"Rim\", edges) : Ok. else : Bad.");
    EXPECT_EQ(count(del, "Ok"), 1u) << del.messages;
}

TEST(TagOps, SetbackTagsItsPiecesEdges) {
    // The reference's example: the front strip's edge on the lot edge is
    // setback.front, its inner edge setback.back, its two ends setback.side.
    Result r = run("Lot --> setback(4) { front : comp(e) { isTagged(\"setback.front\") : Fr | isTagged(\"setback.back\") : Ba |\n"
                   "                                       isTagged(\"setback.side\") : Si | all : No } }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "Fr"), 1u);
    EXPECT_EQ(count(r, "Ba"), 1u);
    EXPECT_EQ(count(r, "Si"), 2u);
    EXPECT_EQ(count(r, "No"), 0u);
    // The remainder: its edge along the strip setback.back, the lot's edges setback.remainder.
    Result rem = run("Lot --> setback(4) { front : NIL | remainder : comp(e) { isTagged(\"setback.remainder\") : Re |\n"
                     "    isTagged(\"setback.back\") : Ba | isTagged(\"setback.side\") : Si | all : No } }");
    EXPECT_EQ(count(rem, "Re"), 3u) << rem.messages;
    EXPECT_EQ(count(rem, "Ba"), 1u);
    EXPECT_EQ(count(rem, "Si"), 0u);
    EXPECT_EQ(count(rem, "No"), 0u);
    // Two strips that meet at a corner: the mitre between them is neither
    // (the reference's picture draws it untagged); each strip keeps its
    // front, back and outer end.
    Result two = run("Lot --> setback(4) { front : comp(e) { isTagged(\"setback\") : T | all : No } |\n"
                     "                      left : comp(e) { isTagged(\"setback\") : T | all : No } }");
    EXPECT_EQ(count(two, "No"), 2u) << two.messages;
    EXPECT_EQ(count(two, "T"), 6u);
}

TEST(TagOps, BadArgumentsAreErrorsAtTheArgument) {
    Result r = run("Lot -->\n    tag(3) X.");
    EXPECT_EQ(r.errors, 1) << r.messages;
    EXPECT_NE(r.messages.find("test.cga:2:9: error: tag: the tag name is a float (3), not a string"), std::string::npos)
        << r.messages;
    Result c = run("attr where = \"sides\"\nLot -->\n    tag(\"a\", where) X.");
    EXPECT_EQ(c.errors, 1) << c.messages;
    EXPECT_NE(c.messages.find("test.cga:3:14: error: tag: unknown components 'sides'"), std::string::npos) << c.messages;
    Result d = run("Lot -->\n    deleteTags(true) X.");
    EXPECT_EQ(d.errors, 1) << d.messages;
    EXPECT_NE(d.messages.find("test.cga:2:16: error: deleteTags: the tag query is a bool"), std::string::npos)
        << d.messages;
}

TEST(TagOps, TagIsNoLongerUnsupported) {
    Result r = run("Lot --> tag(\"a\") deleteTags(\"a\") X.");
    EXPECT_EQ(r.warnings, 0) << r.messages;
    EXPECT_EQ(r.errors, 0) << r.messages;
}

// ---- tags through the operations that make faces from faces ----------------------

TEST(TagPropagation, SplitKeepsTheCutFacesTagsAndTheCapsHaveNone) {
    // The reference: cut faces keep their tags; the faces that close a cut volume have none.
    // Each 3 m piece of the 6 m box: its bottom or top, 4 sides tagged, the cap not.
    Result r = run("Lot --> extrude(6) tag(\"B\") split(y) { 3 : comp(f) { isTagged(\"B\") : T | all : U } }*");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "T"), 10u);
    EXPECT_EQ(count(r, "U"), 2u);
    // The auto-tags too: the lower piece's cap is no "extrude.top".
    Result top = run("Lot --> extrude(6) split(y) { 3 : comp(f) { isTagged(\"extrude.top\") : T | all : U } }*");
    EXPECT_EQ(count(top, "T"), 1u) << top.messages;
    EXPECT_EQ(count(top, "U"), 11u);
    // A face split into pieces: every piece keeps its tags.
    Result flat = run("Lot --> tag(\"G\") split(x) { 5 : X }*\nX --> case geometry.hasTags(\"G\") : Ok. else : Bad.");
    EXPECT_EQ(count(flat, "Ok"), 4u) << flat.messages;
    EXPECT_EQ(count(flat, "Bad"), 0u);
}

TEST(TagPropagation, ExtrudedFacesGetTheirFacesTags) {
    // The reference's example: roofGable then extrude: every face has roof and extrude tags.
    Result r = run("Lot --> roofGable(byHeight, 4) extrude(1)\n"
                   "    comp(f) { isTagged(\"roof\") && isTagged(\"extrude\") : Both | all : One }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_GT(count(r, "Both"), 0u);
    EXPECT_EQ(count(r, "One"), 0u);
    // A user tag goes to the bottom, the sides and the top.
    Result user = run("Lot --> tag(\"L\") extrude(3) comp(f) { isTagged(\"L\") : T | all : U }");
    EXPECT_EQ(count(user, "T"), 6u) << user.messages;
    EXPECT_EQ(count(user, "U"), 0u);
    // A second extrude replaces the first one's tags: only the new top is extrude.top.
    Result again = run("Lot --> extrude(3) comp(f) { top : extrude(2) comp(f) { isTagged(\"extrude.top\") : T | all : U } }");
    EXPECT_EQ(count(again, "T"), 1u) << again.messages;
    EXPECT_EQ(count(again, "U"), 5u);
    // taper: the pyramid's faces all come from the base.
    Result taper = run("Lot --> tag(\"P\") taper(4) comp(f) { isTagged(\"P\") && isTagged(\"taper\") : T | all : U }");
    EXPECT_EQ(count(taper, "T"), 5u) << taper.messages;
    EXPECT_EQ(count(taper, "U"), 0u);
}

TEST(TagPropagation, RoofFacesGetTheirBaseFacesTags) {
    Result r = run("Lot --> tag(\"R\") roofHip(byAngle, 30) comp(f) { isTagged(\"R\") && isTagged(\"roof\") : T | all : U }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "T"), 5u);  // four roof planes and the bottom
    EXPECT_EQ(count(r, "U"), 0u);
}

TEST(TagPropagation, OffsetSetbackAndCleanUpPiecesKeepTheirFacesTags) {
    Result off = run("Lot --> extrude(3) tag(\"W\") comp(f) { front : offset(-1) comp(f) { inside : X | border : X } }\n"
                     "X --> case geometry.hasTags(\"W\") && geometry.hasTags(\"extrude.side\") : Ok. else : Bad.");
    EXPECT_EQ(off.errors, 0) << off.messages;
    EXPECT_EQ(count(off, "Ok"), 5u);  // the inset and four border quads
    EXPECT_EQ(count(off, "Bad"), 0u);
    Result sb = run("Lot --> tag(\"S\") setback(2) { front : X | remainder : X }\n"
                    "X --> case geometry.hasTags(\"S\") : Ok. else : Bad.");
    EXPECT_EQ(count(sb, "Ok"), 2u) << sb.messages;
    EXPECT_EQ(count(sb, "Bad"), 0u);
    Lot l;
    for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}})
        l.polygon.outer.push_back(vec3(x, 0, -y));
    l.name = "L";
    Result cvx = run("Lot --> tag(\"C\") convexify() comp(f) { isTagged(\"C\") : T | all : U }", {l});
    EXPECT_EQ(count(cvx, "T"), 2u) << cvx.messages;
    EXPECT_EQ(count(cvx, "U"), 0u);
    Result clean = run("Lot --> extrude(3) tag(\"K\") cleanupGeometry(all, 0) comp(f) { isTagged(\"K\") : T | all : U }");
    EXPECT_EQ(count(clean, "T"), 6u) << clean.messages;
    EXPECT_EQ(count(clean, "U"), 0u);
}

TEST(TagPropagation, ShapeLTagsItsShapesAndRemaindersEdges) {
    // shapeL(4, 3) on 20 x 30: the L's two outer edges on the lot are
    // setback.front, its two inner edges setback.back, its two ends
    // setback.side; the remainder's two inner edges setback.back, its two
    // lot edges setback.remainder.
    Result r = run("Lot --> shapeL(4, 3) { shape : comp(e) { isTagged(\"setback.front\") : Fr | isTagged(\"setback.back\") : Ba |\n"
                   "                                        isTagged(\"setback.side\") : Si | all : No }\n"
                   "                      | remainder : comp(e) { isTagged(\"setback.remainder\") : Re | isTagged(\"setback.back\") : RBa |\n"
                   "                                              all : RNo } }");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "Fr"), 2u);
    EXPECT_EQ(count(r, "Ba"), 2u);
    EXPECT_EQ(count(r, "Si"), 2u);
    EXPECT_EQ(count(r, "No"), 0u);
    EXPECT_EQ(count(r, "Re"), 2u);
    EXPECT_EQ(count(r, "RBa"), 2u);
    EXPECT_EQ(count(r, "RNo"), 0u);
    // Both keep their face's tags, and so do innerRectangle's.
    Result kept = run("Lot --> tag(\"Q\") shapeL(4, 3) { shape : X | remainder : X }\n"
                      "X --> case geometry.hasTags(\"Q\", faces) : Ok. else : Bad.");
    EXPECT_EQ(count(kept, "Ok"), 2u) << kept.messages;
    Result inner = run("Lot --> tag(\"Q\") innerRectangle(scope) { shape : X | remainder : X }\n"
                       "X --> case geometry.hasTags(\"Q\") : Ok. else : Bad.");
    EXPECT_GE(count(inner, "Ok"), 1u) << inner.messages;
    EXPECT_EQ(count(inner, "Bad"), 0u);
}
