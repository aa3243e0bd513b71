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

std::size_t count(const Result& r, const std::string& name) {
    std::size_t n = 0;
    for (const Leaf& l : r.model.leaves)
        if (r.model.names[l.rule] == name) ++n;
    return n;
}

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

TEST(TagOps, TagOnEdgesOrVerticesTagsNoFace) {
    Result r = run("Lot --> extrude(5) tag(\"E\", edges) tag(\"V\", vertices) tag(\"F\", faces) tag(\"A\", auto) Check\n"
                   "Check --> case geometry.hasTags(\"F\") && geometry.hasTags(\"A\") && !geometry.hasTags(\"E\") &&\n"
                   "         !geometry.hasTags(\"V\") : Ok. else : Bad.");
    EXPECT_EQ(r.errors, 0) << r.messages;
    EXPECT_EQ(count(r, "Ok"), 1u);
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
