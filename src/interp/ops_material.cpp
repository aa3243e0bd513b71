// The material and the attributes of a shape: color, set, texture.
#include "interp/ops.hpp"

#include "geometry/color.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace proclod::interp {

using namespace ast;

namespace {

MaterialState& edit_material(Shape& s) {
    auto m = std::make_shared<MaterialState>(s.material ? *s.material : MaterialState{});
    s.material = m;
    return *m;
}

/// A colour component, opacity, metallic or roughness: clamped to 0..1; not a
/// finite number is an error at the operation (nothing is set).
bool unit_value(Deriver& d, const Stmt& st, double x, const std::string& what, double& out) {
    if (!std::isfinite(x)) {
        d.shared_.diags.error(st.loc, what + " is not a finite number; nothing set");
        return false;
    }
    out = std::clamp(x, 0.0, 1.0);
    return true;
}

}  // namespace

bool ops::color(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    glm::dvec3 rgb(1.0);
    if (st.args.size() == 1) {
        std::string hex = d.eval(*st.args[0], cur, f).as_string();
        const std::optional<glm::dvec3> parsed = geometry::parse_hex_color(hex);
        if (!parsed) {
            d.shared_.diags.warning(st.loc, "color '" + hex + "' is not of the form \"#rrggbb\"");
            return false;
        }
        rgb = *parsed;
    } else {
        for (std::size_t i = 0; i < 3 && i < st.args.size(); ++i)
            if (!unit_value(d, st, d.eval_float(*st.args[i], cur, f), "color component", rgb[int(i)])) return false;
    }
    double alpha = 1.0;
    if (st.args.size() > 3 && !unit_value(d, st, d.eval_float(*st.args[3], cur, f), "color opacity", alpha))
        return false;
    MaterialState& m = edit_material(cur);
    m.set_color(rgb);
    if (st.args.size() > 3) m.mat.color.a = float(alpha);
    return false;
}

bool ops::set(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const Expr& target = *st.args[0];
    Value v = d.eval(*st.args[1], cur, f);
    if (target.kind == ExprKind::Ident && target.res_kind == RefKind::Attr) {
        auto o = std::make_shared<AttrOverrides>(cur.overrides ? *cur.overrides : AttrOverrides{});
        bool found = false;
        for (auto& [id, val] : *o)
            if (id == target.res_index) { val = v; found = true; }
        if (!found) o->emplace_back(target.res_index, v);
        cur.overrides = o;
        return false;
    }
    const std::string& name = target.text;
    if (set_trim_attribute(cur, name, v)) return false;
    if (name.rfind("material.", 0) != 0) return false;
    const bool numeric = name == "material.color.r" || name == "material.color.g" || name == "material.color.b" ||
                         name == "material.opacity" || name == "material.metallic" || name == "material.roughness";
    double unit = 0.0;
    if (numeric && !unit_value(d, st, v.as_float(), name, unit)) return false;
    MaterialState& m = edit_material(cur);
    auto component = [&](int k) {
        glm::dvec3 rgb = m.srgb;
        rgb[k] = unit;
        m.set_color(rgb);
    };
    if (name == "material.color.r") component(0);
    else if (name == "material.color.g") component(1);
    else if (name == "material.color.b") component(2);
    else if (name == "material.color.rgb" || name == "material.color") {
        if (const std::optional<glm::dvec3> parsed = geometry::parse_hex_color(v.as_string())) m.set_color(*parsed);
    } else if (name == "material.opacity") m.mat.color.a = float(unit);
    else if (name == "material.colormap" || name == "material.map") m.mat.texture = v.as_string();
    else if (name == "material.name") m.name = v.as_string();
    else if (name == "material.metallic") m.mat.metallic = float(unit);
    else if (name == "material.roughness") m.mat.roughness = float(unit);
    return false;
}

bool ops::texture(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    edit_material(cur).mat.texture = d.eval(*st.args[0], cur, f).as_string();
    return false;
}

}  // namespace proclod::interp
