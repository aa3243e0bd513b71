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

/// The colour map: its name as written, and the image file it resolves to
/// like an asset path (confined to the allowed folders; the writers embed
/// it, and the CLI counts it among the run's inputs).
void set_colormap(Deriver& d, const Stmt& st, MaterialState& m, const std::string& path) {
    m.mat.texture = path;
    m.mat.texture_file = d.shared_.assets.texture_file(path, st.loc, d.shared_.diags);
}

/// The image file of a texture channel that glTF has a slot for, by its
/// material attribute (null for any other name).
std::string* channel_file(Material& m, const std::string& name) {
    if (name == "material.normalmap") return &m.normal_file;
    if (name == "material.emissivemap") return &m.emissive_file;
    if (name == "material.occlusionmap") return &m.occlusion_file;
    if (name == "material.metallicmap") return &m.metallic_file;
    if (name == "material.roughnessmap") return &m.roughness_file;
    return nullptr;
}

/// The TextureMap of "material.<map>" (-1 for a map glTF has no place for,
/// and for any other name).
int texture_map_index(std::string_view map) {
    static constexpr std::pair<std::string_view, int> maps[] = {
        {"material.colormap", kColorMap},       {"material.opacitymap", kOpacityMap},
        {"material.normalmap", kNormalMap},     {"material.emissivemap", kEmissiveMap},
        {"material.occlusionmap", kOcclusionMap}, {"material.metallicmap", kMetallicMap},
        {"material.roughnessmap", kRoughnessMap}};
    for (const auto& [name, index] : maps)
        if (map == name) return index;
    return -1;
}

/// set(material.<map>.su|sv|tu|tv|rw, v): the map's placement. True when
/// `name` is one of these (maps without a glTF place are left alone: the
/// resolver warns that they are not written).
bool set_map_transform(Deriver& d, const Stmt& st, Shape& cur, const std::string& name, const Value& v) {
    const std::size_t dot = name.rfind('.');
    if (dot == std::string::npos || dot < 9) return false;
    const std::string_view field = std::string_view(name).substr(dot + 1);
    if (field != "su" && field != "sv" && field != "tu" && field != "tv" && field != "rw") return false;
    const int map = texture_map_index(std::string_view(name).substr(0, dot));
    if (map < 0) return true;
    const double x = v.as_float();
    if (!std::isfinite(x)) {
        d.shared_.diags.error(st.loc, name + " is not a finite number; nothing set");
        return true;
    }
    TextureTransform& t = edit_material(cur).mat.transforms[std::size_t(map)];
    (field == "su" ? t.su : field == "sv" ? t.sv : field == "tu" ? t.tu : field == "tv" ? t.tv : t.rw) = float(x);
    return true;
}

}  // namespace

bool ops::color(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    glm::dvec3 rgb(1.0);
    if (st.args.size() == 1) {
        std::string hex = d.eval(*st.args[0], cur, f).as_string();
        const std::optional<glm::dvec4> parsed = geometry::parse_hex_color_opacity(hex);
        if (!parsed) {
            d.shared_.diags.warning(st.loc, "color '" + hex + "' is not of the form \"#rrggbb\" or \"#rrggbboo\"");
            return false;
        }
        MaterialState& m = edit_material(cur);
        m.set_color(glm::dvec3(*parsed));
        // "#rrggbb" sets the colour only; "#rrggbboo" the opacity as well.
        if (hex.size() == 9) m.mat.color.a = float(parsed->a);
        return false;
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
    if (name.rfind("scope.", 0) == 0 || name.rfind("pivot.", 0) == 0) {
        set_scope_attribute(d, st, cur, name, v);
        return false;
    }
    if (name.rfind("material.", 0) != 0) return false;
    if (set_map_transform(d, st, cur, name, v)) return false;
    const bool numeric = name == "material.color.r" || name == "material.color.g" || name == "material.color.b" ||
                         name == "material.opacity" || name == "material.metallic" || name == "material.roughness" ||
                         name == "material.emissive.r" || name == "material.emissive.g" ||
                         name == "material.emissive.b" || name == "material.opacitymap.cutoff";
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
    else if (name == "material.colormap" || name == "material.map") set_colormap(d, st, m, v.as_string());
    else if (name == "material.name") m.name = v.as_string();
    else if (name == "material.metallic") m.mat.metallic = float(unit);
    else if (name == "material.emissive.r" || name == "material.emissive.g" || name == "material.emissive.b")
        m.mat.emissive[name.back() == 'r' ? 0 : name.back() == 'g' ? 1 : 2] = srgb_to_linear(float(unit));
    else if (name == "material.opacitymap.mode") {
        // "mask": alpha-tested at the default cutoff 0.5 (glTF alphaMode
        // MASK); "blend" and "opaque" (not representable apart: glTF's
        // OPAQUE would also drop material.opacity) blend by the opacity.
        const std::string mode = v.as_string();
        if (mode != "mask" && mode != "blend" && mode != "opaque")
            d.shared_.diags.warning(st.args[1]->loc, "material.opacitymap.mode is \"blend\", \"mask\" or \"opaque\", got '" +
                                                          mode + "'; left as it was");
        else
            m.mat.alpha_mask = mode == "mask";
    } else if (name == "material.opacitymap.cutoff") {
        m.mat.alpha_cutoff = float(unit);
    } else if (name == "material.opacitymap") {
        m.mat.opacity_file = v.as_string().empty() ? std::string()
                                                   : d.shared_.assets.texture_file(v.as_string(), st.loc, d.shared_.diags);
    } else if (std::string* file = channel_file(m.mat, name))
        *file = d.shared_.assets.texture_file(v.as_string(), st.loc, d.shared_.diags);
    else if (name == "material.roughness") m.mat.roughness = float(unit);
    return false;
}

bool ops::texture(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const std::string path = d.eval(*st.args[0], cur, f).as_string();
    set_colormap(d, st, edit_material(cur), path);
    return false;
}

}  // namespace proclod::interp
