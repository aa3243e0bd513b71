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

namespace {

/// Gives the shape's material the colour `srgb` (and the opacity `alpha`
/// when `sets_alpha`). Materials are immutable once shapes hold them, so a
/// result is shared by every shape that colours the same material alike.
void set_shape_color(Deriver& d, Shape& cur, const glm::dvec3& srgb, bool sets_alpha, float alpha) {
    for (const ColorMemo& m : d.color_memo_)
        if (m.result && m.base == cur.material && m.srgb == srgb && m.sets_alpha == sets_alpha &&
            (!sets_alpha || m.alpha == alpha)) {
            cur.material = m.result;
            return;
        }
    ColorMemo memo{cur.material, srgb, alpha, sets_alpha, nullptr};
    MaterialState& m = edit_material(cur);
    m.set_color(srgb);
    if (sets_alpha) m.mat.color.a = alpha;
    memo.result = cur.material;
    d.color_memo_[d.color_memo_next_] = std::move(memo);
    d.color_memo_next_ = std::uint8_t((d.color_memo_next_ + 1) % d.color_memo_.size());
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
        // "#rrggbb" sets the colour only; "#rrggbboo" the opacity as well.
        set_shape_color(d, cur, glm::dvec3(*parsed), hex.size() == 9, float(parsed->a));
        return false;
    } else {
        for (std::size_t i = 0; i < 3 && i < st.args.size(); ++i)
            if (!unit_value(d, st, d.eval_float(*st.args[i], cur, f), "color component", rgb[int(i)])) return false;
    }
    double alpha = 1.0;
    if (st.args.size() > 3 && !unit_value(d, st, d.eval_float(*st.args[3], cur, f), "color opacity", alpha))
        return false;
    set_shape_color(d, cur, rgb, st.args.size() > 3, float(alpha));
    return false;
}

namespace {

/// set(material.NAME, v) (and setMaterial's pairs): `value_at` is where the
/// value is written, for its diagnostics.
void set_material_attribute(Deriver& d, const Stmt& st, Shape& cur, const std::string& name, const Value& v,
                            SourceLoc value_at) {
    if (set_map_transform(d, st, cur, name, v)) return;
    const bool numeric = name == "material.color.r" || name == "material.color.g" || name == "material.color.b" ||
                         name == "material.opacity" || name == "material.metallic" || name == "material.roughness" ||
                         name == "material.emissive.r" || name == "material.emissive.g" ||
                         name == "material.emissive.b" || name == "material.opacitymap.cutoff";
    double unit = 0.0;
    if (numeric && !unit_value(d, st, v.as_float(), name, unit)) return;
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
            d.shared_.diags.warning(value_at, "material.opacitymap.mode is \"blend\", \"mask\" or \"opaque\", got '" +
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
}

}  // namespace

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
    set_material_attribute(d, st, cur, name, v, st.args[1]->loc);
    return false;
}

bool ops::texture(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const std::string path = d.eval(*st.args[0], cur, f).as_string();
    set_colormap(d, st, edit_material(cur), path);
    return false;
}

// ---- resetMaterial, setMaterial ----------------------------------------------

namespace {

/// Is "material." + `key` one of CGA's material attributes (the reference's
/// list of material shape attributes)? setMaterial's keys must be.
bool is_material_key(const std::string& key) {
    static const char* const kPlain[] = {
        "name", "shader", "color.r", "color.g", "color.b", "color.rgb", "ambient.r", "ambient.g", "ambient.b",
        "specular.r", "specular.g", "specular.b", "emissive.r", "emissive.g", "emissive.b", "opacity",
        "reflectivity", "shininess", "bumpValue", "metallic", "roughness", "doubleSided", "opacitymap.mode",
        "opacitymap.cutoff", "color", "map"};
    for (const char* k : kPlain)
        if (key == k) return true;
    static const char* const kMaps[] = {"colormap", "bumpmap", "dirtmap", "specularmap", "opacitymap",
                                        "normalmap", "emissivemap", "occlusionmap", "roughnessmap", "metallicmap"};
    for (const char* m : kMaps) {
        const std::string map = m;
        if (key == map) return true;
        if (key.size() == map.size() + 3 && key.compare(0, map.size() + 1, map + ".") == 0) {
            const std::string t = key.substr(map.size() + 1);
            if (t == "su" || t == "sv" || t == "tu" || t == "tv" || t == "rw") return true;
        }
    }
    return false;
}

}  // namespace

bool ops::reset_material(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const std::string target = st.args.empty() ? "shape" : d.eval(*st.args[0], cur, f).as_string();
    if (target != "shape" && target != "geometry" && target != "all") {
        d.shared_.diags.error(st.args[0]->loc, "resetMaterial: unknown target '" + target +
                                                   "' (shape, geometry or all); nothing reset");
        return false;
    }
    // The shape's material: back to CGA's default (white, opaque, no maps).
    if (target != "geometry") cur.material.reset();
    // The geometry's: only an inserted asset has materials of its own; its
    // parts then take the shape's material, as parts without one do.
    if (target != "shape" && cur.geom && cur.geom->asset && !cur.geom->default_materials) {
        auto g = std::make_shared<Geometry>(*cur.geom);
        g->default_materials = true;
        cur.geom = std::move(g);
    }
    return false;
}

bool ops::set_material(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const Value v = d.eval(*st.args[0], cur, f);
    const SourceLoc at = st.args[0]->loc;
    if (!v.is_array()) {
        const std::string type = v.type_name();
        d.shared_.diags.error(at, "setMaterial: the material is " + std::string(type == "array" ? "an " : "a ") + type +
                                      ", not an array of names and values; nothing set");
        return false;
    }
    const Array& a = v.as_array();
    if (a.size() % 2 != 0) {
        d.shared_.diags.error(at, "setMaterial: the material has " + std::to_string(a.size()) +
                                      " elements, not pairs of a name and a value; nothing set");
        return false;
    }
    // Every key is checked before anything is set, so a bad array sets nothing.
    for (std::size_t i = 0; i < a.size(); i += 2) {
        const std::string key = a[i].as_string();
        if (!a[i].is_string() || !is_material_key(key)) {
            d.shared_.diags.error(at, "setMaterial: element " + std::to_string(i) + " ('" + key +
                                          "') is not a material attribute (names are written without "
                                          "\"material.\", as \"color.r\" or \"colormap\"); nothing set");
            return false;
        }
    }
    for (std::size_t i = 0; i < a.size() && !d.aborted_; i += 2)
        set_material_attribute(d, st, cur, "material." + a[i].as_string(), a[i + 1], at);
    return false;
}

// ---- normals -----------------------------------------------------------------

bool ops::set_normals(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    const std::string mode = d.eval(*st.args[0], cur, f).as_string();
    // The reference's equivalences: hard = softenNormals(0), soft = 180,
    // auto = 30. conform is hard here (its consistent re-orientation of the
    // faces is not made; the row says so).
    if (mode == "hard" || mode == "conform") cur.soften_angle = 0.0f;
    else if (mode == "soft") cur.soften_angle = 180.0f;
    else if (mode == "auto") cur.soften_angle = 30.0f;
    else
        d.shared_.diags.error(st.args[0]->loc, "setNormals: unknown mode '" + mode +
                                                   "' (hard, conform, soft or auto); the normals are left as they were");
    return false;
}

bool ops::soften_normals(Deriver& d, const Stmt& st, Shape& cur, const Frame& f, int) {
    double angle = 0.0;
    if (!finite_arg(d, st, 0, cur, f, angle)) return false;
    // Angles outside 0..180 degrees mean the same as the nearest end.
    cur.soften_angle = float(std::clamp(angle, 0.0, 180.0));
    return false;
}

}  // namespace proclod::interp
