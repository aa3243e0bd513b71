// The LoD commands of the rewritten rules (paper §5.1): Focus tags the
// shapes its selection matches, ConditionalLoD starts a LoD group, InsertLoD
// inserts an asset whose level is picked per frame.
#include "interp/ops.hpp"

namespace proclod::interp {

using namespace ast;

bool ops::focus(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const Program& p = d.shared_.program;
    std::string label = d.eval(*st.args[1], cur, f).as_string();
    int label_id = p.find_name(label);
    if (label_id < 0) {
        // Only labels written as string literals are known before derivation.
        d.shared_.diags.error(st.args[1]->loc, "Focus label must be a string literal");
        return false;
    }
    bool hit = false;
    auto known = d.shared_.focus_exprs.find(&st);
    if (known != d.shared_.focus_exprs.end()) {
        hit = known->second.eval(d.tag_set(cur.tags));
    } else if (st.args[0]->kind == ExprKind::String) {
        return false;  // a literal that did not parse: reported once before derivation
    } else {
        std::string text = d.eval(*st.args[0], cur, f).as_string(), error;
        std::size_t at = 0;
        auto e = TagExpr::parse(text, error, at);
        if (!e) {
            d.shared_.diags.error(st.args[0]->loc, "Focus selection: " + error);
            return false;
        }
        e->bind([&](std::string_view n) { return std::int64_t(p.find_name(std::string(n))); });
        hit = e->eval(d.tag_set(cur.tags));
    }
    if (!hit) return false;
    cur.tags = d.add_tag(cur.tags, std::uint32_t(label_id));
    FocusHit h;
    h.tag = std::uint32_t(label_id);
    for (int c = 0; c < 8; ++c) {
        vec3 corner((c & 1) ? cur.size.x : 0.0, (c & 2) ? cur.size.y : 0.0, (c & 4) ? cur.size.z : 0.0);
        h.box.extend(cur.origin + cur.rot * corner);
    }
    d.out_.focus_hits.push_back(h);
    return false;
}

bool ops::conditional_lod(Deriver& d, const Stmt&, Shape& cur, const Frame&, int) {
    cur.lod_group = d.add_lod_group(cur);
    return false;
}

bool ops::insert_lod(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    // The product's level is picked per frame from its group's keep; a
    // product with no ConditionalLoD above is a group of its own.
    if (cur.lod_group < 0) cur.lod_group = d.add_lod_group(cur);
    insert_call(d, st, cur, f, true);  // (the arguments of the i() it replaced)
    return false;
}

}  // namespace proclod::interp
