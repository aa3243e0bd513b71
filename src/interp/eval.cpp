// Expression evaluation: operators, attributes, user functions, built-in
// functions and shape queries.
#include "interp/interp.hpp"

#include "geometry/polygon.hpp"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace proclod::interp {

using namespace ast;
using builtins::Fn;
using builtins::Query;

namespace {

std::uint64_t splitmix(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

Value arith(BinaryOp op, const Value& a, const Value& b) {
    if (op == BinaryOp::Add) {
        if (a.is_string() || b.is_string()) return Value(a.as_string() + b.as_string());
        return Value(a.as_float() + b.as_float());
    }
    double x = a.as_float(), y = b.as_float();
    switch (op) {
    case BinaryOp::Sub: return Value(x - y);
    case BinaryOp::Mul: return Value(x * y);
    case BinaryOp::Div: return Value(x / y);
    case BinaryOp::Mod: return Value(std::fmod(x, y));
    default: return Value(0.0);
    }
}

bool is_comparison(BinaryOp op) {
    switch (op) {
    case BinaryOp::Eq: case BinaryOp::Ne: case BinaryOp::Lt: case BinaryOp::Gt: case BinaryOp::Le:
    case BinaryOp::Ge: return true;
    default: return false;
    }
}

/// `op` is a comparison (is_comparison).
Value compare(BinaryOp op, const Value& a, const Value& b) {
    if (op == BinaryOp::Eq) return Value(a == b);
    if (op == BinaryOp::Ne) return Value(!(a == b));
    if (a.is_string() && b.is_string()) {
        int c = a.as_string().compare(b.as_string());
        if (op == BinaryOp::Lt) return Value(c < 0);
        if (op == BinaryOp::Gt) return Value(c > 0);
        if (op == BinaryOp::Le) return Value(c <= 0);
        return Value(c >= 0);
    }
    double x = a.as_float(), y = b.as_float();
    if (op == BinaryOp::Lt) return Value(x < y);
    if (op == BinaryOp::Gt) return Value(x > y);
    if (op == BinaryOp::Le) return Value(x <= y);
    return Value(x >= y);
}

double geometry_area(const Geometry& g) {
    double a = 0.0;
    if (g.asset) {
        const TriMesh& m = g.asset->mesh;
        for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3) {
            vec3 p0 = vec3(g.asset_xform * glm::dvec4(vec3(m.positions[m.indices[i]]), 1.0));
            vec3 p1 = vec3(g.asset_xform * glm::dvec4(vec3(m.positions[m.indices[i + 1]]), 1.0));
            vec3 p2 = vec3(g.asset_xform * glm::dvec4(vec3(m.positions[m.indices[i + 2]]), 1.0));
            a += 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0));
        }
        return a;
    }
    for (const Face& f : g.poly.faces) a += poly::area(f);
    return a;
}

bool is_rectangular(const Geometry& g) {
    if (g.asset || g.poly.faces.size() != 1) return false;
    const Face& f = g.poly.faces[0];
    if (f.outer.size() != 4 || !f.holes.empty()) return false;
    for (int i = 0; i < 4; ++i) {
        vec3 a = f.outer[(i + 1) % 4] - f.outer[i], b = f.outer[(i + 2) % 4] - f.outer[(i + 1) % 4];
        double la = glm::length(a), lb = glm::length(b);
        if (la < 1e-12 || lb < 1e-12 || std::fabs(glm::dot(a, b)) > 1e-3 * la * lb) return false;
    }
    return true;
}

std::string file_part(const std::string& path, Fn which) {
    std::filesystem::path p(path);
    switch (which) {
    case Fn::FileBasename: return p.stem().string();
    case Fn::FileName: return p.filename().string();
    case Fn::FileDirectory: return p.parent_path().string();
    case Fn::FileExtension: return p.extension().string();
    default: return path;
    }
}

}  // namespace

double Deriver::rand01(Shape& s) {
    return double(splitmix(s.rng) >> 11) * (1.0 / 9007199254740992.0);
}

Value Deriver::attr_value(int id, Shape& s) {
    if (s.overrides)
        for (const auto& [aid, v] : *s.overrides)
            if (aid == id) return v;
    if (shared_.attr_overridden[id]) return shared_.attr_overrides[id];
    const AttrInfo& info = shared_.program.attrs[id];
    if (info.forward >= 0) return attr_value(info.forward, s);
    if (attr_state_[id] == 2) return attr_cache_[id];
    if (attr_state_[id] == 1) {
        shared_.diags.error(info.attr->loc, "attribute '" + info.qname + "' depends on itself");
        return Value(0.0);
    }
    // Lot attributes (from GeoJSON properties) override rule defaults.
    auto it = lot_.attributes.find(info.qname);
    attr_state_[id] = 1;
    Value v;
    if (it != lot_.attributes.end()) {
        char* end = nullptr;
        double d = std::strtod(it->second.c_str(), &end);
        if (end != it->second.c_str() && *end == '\0') v = Value(d);
        else if (it->second == "true" || it->second == "false") v = Value(it->second == "true");
        else v = Value(it->second);
    } else if (info.value) {
        v = eval(*info.value, initial_, Frame{});
    }
    attr_cache_[id] = v;
    attr_state_[id] = 2;
    return v;
}

Value Deriver::eval(const Expr& e, Shape& s, const Frame& f) {
    if (aborted_) return Value(0.0);
    if (++eval_steps_ > shared_.options.limits.max_eval_steps) {
        shared_.diags.error(e.loc, "expression evaluation limit of " + std::to_string(shared_.options.limits.max_eval_steps) +
                                       " steps reached for this lot (runaway recursion? raise it with "
                                       "--max-eval-steps); derivation of this lot stopped");
        aborted_ = true;
        return Value(0.0);
    }
    if (stack_exhausted(e.loc, false)) return Value(0.0);
    switch (e.kind) {
    case ExprKind::Number: return Value(e.number);
    case ExprKind::String: return Value(e.text);
    case ExprKind::Bool: return Value(e.boolean);
    case ExprKind::Relative:
    case ExprKind::Floating: return eval(*e.kids[0], s, f);  // the operation reads the marker
    case ExprKind::Unary: {
        Value v = eval(*e.kids[0], s, f);
        if (e.unary_op == UnaryOp::Not) return Value(!v.as_bool());
        if (e.unary_op == UnaryOp::Neg) return Value(-v.as_float());
        return Value(v.as_float());
    }
    case ExprKind::Binary: {
        const BinaryOp op = e.binary_op;
        if (!e.elementwise) {
            if (op == BinaryOp::And) return Value(eval(*e.kids[0], s, f).as_bool() && eval(*e.kids[1], s, f).as_bool());
            if (op == BinaryOp::Or) return Value(eval(*e.kids[0], s, f).as_bool() || eval(*e.kids[1], s, f).as_bool());
        }
        Value a = eval(*e.kids[0], s, f);
        Value b = eval(*e.kids[1], s, f);
        if (e.elementwise) {
            const Array& xs = a.as_array();
            Array r;
            r.reserve(xs.size());
            for (const Value& x : xs) r.push_back(is_comparison(op) ? compare(op, x, b) : arith(op, x, b));
            return Value(std::move(r));
        }
        if (is_comparison(op)) return compare(op, a, b);
        if (op == BinaryOp::Slice) return Value(Array{a, b});
        if (op == BinaryOp::Add && (a.is_string() || b.is_string())) {
            std::string x = a.as_string();
            if (!string_fits(x.size(), e.loc)) return Value(std::string());
            std::string y = b.as_string();
            if (!string_fits(x.size() + y.size(), e.loc)) return Value(std::string());
            return Value(x + y);
        }
        return arith(op, a, b);
    }
    case ExprKind::Array: {
        if (!array_fits(e.kids.size(), e.loc)) return Value(Array{});
        Array r;
        r.reserve(e.kids.size());
        for (const auto& k : e.kids) r.push_back(eval(*k, s, f));
        return Value(std::move(r));
    }
    case ExprKind::Index: {
        Value a = eval(*e.kids[0], s, f);
        Value i = eval(*e.kids[1], s, f);
        const Array& xs = a.as_array();
        if (i.is_array()) {  // slice or boolean mask: return the selected elements
            Array r;
            const Array& ix = i.as_array();
            bool mask = !ix.empty() && ix.front().is_bool();
            if (mask) {
                for (std::size_t k = 0; k < ix.size() && k < xs.size(); ++k)
                    if (ix[k].as_bool()) r.push_back(xs[k]);
            } else if (ix.size() == 2) {
                long lo = long(ix[0].as_float()), hi = long(ix[1].as_float());
                for (long k = std::max(0L, lo); k <= hi && k < long(xs.size()); ++k) r.push_back(xs[std::size_t(k)]);
            }
            return Value(std::move(r));
        }
        double d = i.as_float();
        if (!(d >= 0) || std::size_t(d) >= xs.size()) {
            shared_.diags.error(e.loc, "array index " + i.as_string() + " is out of range (size " +
                                           std::to_string(xs.size()) + ")");
            return Value(0.0);
        }
        return xs[std::size_t(d)];
    }
    case ExprKind::Case: {
        std::size_t pairs = (e.kids.size() - 1) / 2;
        for (std::size_t i = 0; i < pairs; ++i)
            if (eval(*e.kids[2 * i], s, f).as_bool()) return eval(*e.kids[2 * i + 1], s, f);
        return eval(*e.kids.back(), s, f);
    }
    case ExprKind::Stochastic: {
        double r = rand01(s) * 100.0, acc = 0.0;
        std::size_t pairs = (e.kids.size() - (e.has_else ? 1 : 0)) / 2;
        for (std::size_t i = 0; i < pairs; ++i) {
            acc += eval_float(*e.kids[2 * i], s, f);
            if (r < acc) return eval(*e.kids[2 * i + 1], s, f);
        }
        return e.has_else ? eval(*e.kids.back(), s, f) : Value(0.0);
    }
    case ExprKind::Ident:
        switch (e.res_kind) {
        case RefKind::Param:
            return e.res_index < f.count ? f.args[e.res_index] : Value(0.0);
        case RefKind::Attr: return attr_value(e.res_index, s);
        case RefKind::Function: {
            const FunctionInfo& fi = shared_.program.functions[e.res_index];
            if (++call_depth_ > 400) {
                --call_depth_;
                shared_.diags.error(e.loc, "function '" + fi.qname + "' recurses too deeply");
                aborted_ = true;
                return Value(0.0);
            }
            Value v = eval(*fi.fn->body, s, Frame{});
            --call_depth_;
            return v;
        }
        case RefKind::Builtin: break;
        case RefKind::Missing: return Value(0.0);
        default: return Value(e.text);  // a keyword symbol
        }
        switch (Query(e.res_index)) {
        case Query::ScopeSx: return Value(s.size.x);
        case Query::ScopeSy: return Value(s.size.y);
        case Query::ScopeSz: return Value(s.size.z);
        case Query::ScopeTx: return Value(s.origin.x);
        case Query::ScopeTy: return Value(s.origin.y);
        case Query::ScopeTz: return Value(s.origin.z);
        case Query::ScopeRx:
        case Query::ScopeRy:
        case Query::ScopeRz: {
            vec3 ang = glm::degrees(glm::eulerAngles(glm::quat_cast(s.rot)));
            return Value(Query(e.res_index) == Query::ScopeRx ? ang.x : Query(e.res_index) == Query::ScopeRy ? ang.y : ang.z);
        }
        case Query::ScopeElevation: return Value(s.origin.y);
        case Query::SplitIndex: return Value(double(s.split_index));
        case Query::SplitTotal: return Value(double(s.split_total));
        case Query::CompIndex: return Value(double(s.comp_index));
        case Query::CompTotal: return Value(double(s.comp_total));
        case Query::CompSel: return Value(s.comp_sel);
        case Query::InitialShapeOrigin: return Value(0.0);
        case Query::InitialShapeName: return Value(lot_.name);
        case Query::MaterialName: return Value(s.material ? s.material->name : std::string());
        // The colour as set (sRGB), not the linear one kept for rendering.
        case Query::MaterialColorR: return Value(s.material ? s.material->srgb.r : 1.0);
        case Query::MaterialColorG: return Value(s.material ? s.material->srgb.g : 1.0);
        case Query::MaterialColorB: return Value(s.material ? s.material->srgb.b : 1.0);
        case Query::MaterialColorRgb: {
            const glm::dvec3 c = s.material ? s.material->srgb : glm::dvec3(1.0);
            auto byte = [](double v) { return int(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
            char buf[16];
            std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
            return Value(std::string(buf));
        }
        case Query::MaterialOpacity: return Value(s.material ? double(s.material->mat.color.a) : 1.0);
        case Query::MaterialColormap: return Value(s.material ? s.material->mat.texture : std::string());
        case Query::MaterialMetallic: return Value(s.material ? double(s.material->mat.metallic) : 0.0);
        case Query::MaterialRoughness: return Value(s.material ? double(s.material->mat.roughness) : 0.8);
        case Query::GeometryArea: return Value(s.geom ? geometry_area(*s.geom) : 0.0);
        case Query::GeometryHeight: return Value(s.geom ? geometry_bounds(*s.geom).size().y : 0.0);
        case Query::GeometryNVertices: {
            std::size_t n = 0;
            if (s.geom) for (const Face& fc : s.geom->poly.faces) n += fc.outer.size();
            return Value(double(n));
        }
        case Query::GeometryNFaces: return Value(s.geom ? double(s.geom->poly.faces.size()) : 0.0);
        case Query::GeometryIsRectangular: return Value(s.geom && is_rectangular(*s.geom));
        case Query::GeometryIsPlanar: return Value(s.geom && s.geom->poly.faces.size() == 1);
        case Query::GeometryIsClosed: return Value(s.geom && s.geom->poly.faces.size() > 3);
        case Query::GeometryIsConcave: return Value(false);
        case Query::Seedian: return Value(rand01(s));
        case Query::Pi: return Value(M_PI);
        case Query::Nan: return Value(std::nan(""));
        case Query::Inf: return Value(HUGE_VAL);
        case Query::ShapeSymbol: return Value(shared_.program.names[s.symbol]);
        case Query::ShapeTags: {
            Array r;
            for (std::uint32_t t : tag_set(s.tags)) r.push_back(Value(shared_.program.names[t]));
            return Value(std::move(r));
        }
        default: return Value(0.0);
        }
    case ExprKind::Call: break;
    }

    // Calls.
    std::vector<Value> args;
    args.reserve(e.kids.size());
    if (e.res_kind == RefKind::Function) {
        for (const auto& k : e.kids) args.push_back(eval(*k, s, f));
        const FunctionInfo& fi = shared_.program.functions[e.res_index];
        if (++call_depth_ > 400) {
            --call_depth_;
            shared_.diags.error(e.loc, "function '" + fi.qname + "' recurses too deeply");
            aborted_ = true;
            return Value(0.0);
        }
        Value v = aborted_ ? Value(0.0) : eval(*fi.fn->body, s, Frame{args.data(), int(args.size())});
        --call_depth_;
        return v;
    }
    if (e.res_kind != RefKind::Builtin) return Value(0.0);
    Fn fn = builtins::fn_info(e.res_index).fn;
    for (const auto& k : e.kids) args.push_back(eval(*k, s, f));
    auto num = [&](std::size_t i) { return i < args.size() ? args[i].as_float() : 0.0; };
    auto str = [&](std::size_t i) { return i < args.size() ? args[i].as_string() : std::string(); };
    switch (fn) {
    case Fn::Rand: {
        double lo = args.size() >= 2 ? num(0) : 0.0;
        double hi = args.size() >= 2 ? num(1) : args.size() == 1 ? num(0) : 1.0;
        return Value(lo + (hi - lo) * rand01(s));
    }
    case Fn::P: return Value(rand01(s) < num(0));
    case Fn::Rint: return Value(std::nearbyint(num(0)));
    case Fn::Round: return Value(std::round(num(0)));
    case Fn::Floor: return Value(std::floor(num(0)));
    case Fn::Ceil: return Value(std::ceil(num(0)));
    case Fn::Min:
    case Fn::Max: {
        std::vector<double> xs;
        for (const Value& v : args) {
            if (v.is_array()) for (const Value& x : v.as_array()) xs.push_back(x.as_float());
            else xs.push_back(v.as_float());
        }
        if (xs.empty()) return Value(0.0);
        return Value(fn == Fn::Min ? *std::min_element(xs.begin(), xs.end()) : *std::max_element(xs.begin(), xs.end()));
    }
    case Fn::Abs: return Value(std::fabs(num(0)));
    case Fn::Sqrt: return Value(std::sqrt(num(0)));
    case Fn::Pow: return Value(std::pow(num(0), num(1)));
    case Fn::Exp: return Value(std::exp(num(0)));
    case Fn::Ln: return Value(std::log(num(0)));
    case Fn::Log10: return Value(std::log10(num(0)));
    case Fn::Sin: return Value(std::sin(glm::radians(num(0))));
    case Fn::Cos: return Value(std::cos(glm::radians(num(0))));
    case Fn::Tan: return Value(std::tan(glm::radians(num(0))));
    case Fn::Asin: return Value(glm::degrees(std::asin(num(0))));
    case Fn::Acos: return Value(glm::degrees(std::acos(num(0))));
    case Fn::Atan: return Value(glm::degrees(std::atan(num(0))));
    case Fn::Atan2: return Value(glm::degrees(std::atan2(num(0), num(1))));
    case Fn::Sign: return Value(double((num(0) > 0) - (num(0) < 0)));
    case Fn::Clamp: return Value(std::clamp(num(0), std::min(num(1), num(2)), std::max(num(1), num(2))));
    case Fn::Fract: return Value(num(0) - std::floor(num(0)));
    case Fn::IsNan: return Value(bool(std::isnan(num(0))));
    case Fn::IsInf: return Value(bool(std::isinf(num(0))));
    case Fn::Str: {
        std::string x = str(0);
        return string_fits(x.size(), e.loc) ? Value(std::move(x)) : Value(std::string());
    }
    case Fn::Float: return Value(num(0));
    case Fn::Bool: return Value(args.empty() ? false : args[0].as_bool());
    case Fn::Len: return Value(double(str(0).size()));
    case Fn::Find: {
        std::string hay = str(0), needle = str(1);
        int nth = args.size() > 2 ? int(num(2)) : 0;
        std::size_t pos = 0;
        for (int k = 0;; ++k) {
            pos = hay.find(needle, pos);
            if (pos == std::string::npos) return Value(-1.0);
            if (k == nth) return Value(double(pos));
            ++pos;
        }
    }
    case Fn::Count: {
        std::string hay = str(0), needle = str(1);
        if (needle.empty()) return Value(0.0);
        double n = 0;
        for (std::size_t pos = hay.find(needle); pos != std::string::npos; pos = hay.find(needle, pos + needle.size())) ++n;
        return Value(n);
    }
    case Fn::Substring: {
        std::string x = str(0);
        long a = std::max(0L, long(num(1))), b = std::min(long(x.size()), long(num(2)));
        return Value(a < b ? x.substr(std::size_t(a), std::size_t(b - a)) : std::string());
    }
    case Fn::Replace: {
        std::string x = str(0), from = str(1), to = str(2);
        if (from.empty()) return Value(x);
        for (std::size_t pos = x.find(from); pos != std::string::npos; pos = x.find(from, pos + to.size())) {
            if (to.size() > from.size() && !string_fits(x.size() + (to.size() - from.size()), e.loc))
                return Value(std::string());
            x.replace(pos, from.size(), to);
        }
        return Value(x);
    }
    case Fn::ToUpper:
    case Fn::ToLower: {
        std::string x = str(0);
        for (char& c : x) c = char(fn == Fn::ToUpper ? std::toupper(static_cast<unsigned char>(c)) : std::tolower(static_cast<unsigned char>(c)));
        return Value(x);
    }
    case Fn::StartsWith: return Value(str(0).rfind(str(1), 0) == 0);
    case Fn::EndsWith: {
        std::string x = str(0), y = str(1);
        return Value(x.size() >= y.size() && x.compare(x.size() - y.size(), y.size(), y) == 0);
    }
    case Fn::Trim: {
        std::string x = str(0);
        std::size_t a = x.find_first_not_of(" \t\n"), b = x.find_last_not_of(" \t\n");
        return Value(a == std::string::npos ? std::string() : x.substr(a, b - a + 1));
    }
    case Fn::GetRange: return Value(std::clamp(num(0), num(1), num(2)));
    case Fn::FileRandom:
    case Fn::FileSearch: return Value(str(0));  // patterns are kept; the insert reports a missing file
    case Fn::FileExists: {
        std::error_code ec;
        return Value(std::filesystem::exists(shared_.assets.resolve(str(0)), ec));
    }
    case Fn::FileBasename:
    case Fn::FileName:
    case Fn::FileDirectory:
    case Fn::FileExtension: return Value(file_part(str(0), fn));
    case Fn::AssetInfo: {
        auto a = shared_.assets.get(str(0), e.loc, shared_.diags);
        std::string what = str(1);
        if (!a) return Value(0.0);
        vec3 sz = a->bounds.size();
        if (what == "sx") return Value(sz.x);
        if (what == "sy") return Value(sz.y);
        if (what == "sz") return Value(sz.z);
        if (what == "tx") return Value(a->bounds.min.x);
        if (what == "ty") return Value(a->bounds.min.y);
        if (what == "tz") return Value(a->bounds.min.z);
        return Value(0.0);
    }
    case Fn::ListSize: {
        std::string x = str(0);
        if (x.empty()) return Value(0.0);
        return Value(double(std::count(x.begin(), x.end(), ';') + (x.back() == ';' ? 0 : 1)));
    }
    case Fn::ListItem:
    case Fn::ListRandom: {
        std::vector<std::string> items;
        std::string x = str(0), cur;
        for (char c : x) {
            if (c == ';') { items.push_back(cur); cur.clear(); } else cur += c;
        }
        if (!cur.empty()) items.push_back(cur);
        if (items.empty()) return Value(std::string());
        std::size_t k = fn == Fn::ListRandom ? std::size_t(rand01(s) * double(items.size())) % items.size()
                                             : std::size_t(std::max(0.0, num(1)));
        return Value(k < items.size() ? items[k] : std::string());
    }
    case Fn::ListIndex: {
        std::string x = str(0), y = str(1), cur;
        int i = 0;
        for (char c : x + ";") {
            if (c == ';') {
                if (cur == y) return Value(double(i));
                ++i;
                cur.clear();
            } else {
                cur += c;
            }
        }
        return Value(-1.0);
    }
    case Fn::ListAdd: {
        std::string x = str(0), y = str(1);
        if (!string_fits(x.size() + y.size() + 1, e.loc)) return Value(std::string());
        return Value(x + y + ";");
    }
    case Fn::ListFirst:
    case Fn::ListLast: {
        std::string x = str(0);
        if (!x.empty() && x.back() == ';') x.pop_back();
        std::size_t cut = fn == Fn::ListFirst ? x.find(';') : x.rfind(';');
        if (cut == std::string::npos) return Value(x);
        return Value(fn == Fn::ListFirst ? x.substr(0, cut) : x.substr(cut + 1));
    }
    case Fn::FindFirst: {
        const Array& xs = args.empty() ? Array{} : args[0].as_array();
        for (std::size_t k = 0; k < xs.size(); ++k)
            if (xs[k] == args[1]) return Value(double(k));
        return Value(-1.0);
    }
    case Fn::MinimumDistance: return Value(HUGE_VAL);
    case Fn::ListRange:
    case Fn::ListRemove: return Value(str(0));
    case Fn::Size: return Value(double(args.empty() ? 0 : args[0].is_array() ? args[0].as_array().size() : 1));
    case Fn::NRows: return Value(double(args.empty() ? 0 : args[0].as_array().size()));
    case Fn::NColumns: return Value(1.0);
    case Fn::Index: {
        if (args.empty()) return Value(-1.0);
        const Array& xs = args[0].as_array();
        for (std::size_t k = 0; k < xs.size(); ++k)
            if (xs[k] == args[1]) return Value(double(k));
        return Value(-1.0);
    }
    case Fn::Sum:
    case Fn::Avg: {
        double t = 0;
        const Array& xs = args.empty() ? Array{} : args[0].as_array();
        for (const Value& x : xs) t += x.as_float();
        return Value(fn == Fn::Sum ? t : xs.empty() ? 0.0 : t / double(xs.size()));
    }
    case Fn::GeometryArea: return Value(s.geom ? geometry_area(*s.geom) : 0.0);
    case Fn::GeometryHeight: return Value(s.geom ? geometry_bounds(*s.geom).size().y : 0.0);
    case Fn::GeometryDu: return Value(s.size.x);
    case Fn::GeometryDv: return Value(s.size.y > 0 ? s.size.y : s.size.z);
    case Fn::GeometryNVertices: {
        std::size_t n = 0;
        if (s.geom) for (const Face& fc : s.geom->poly.faces) n += fc.outer.size();
        return Value(double(n));
    }
    case Fn::GeometryNFaces: return Value(s.geom ? double(s.geom->poly.faces.size()) : 0.0);
    case Fn::GeometryIsRectangular: return Value(s.geom && is_rectangular(*s.geom));
    case Fn::GeometryIsPlanar: return Value(s.geom && s.geom->poly.faces.size() == 1);
    case Fn::GeometryIsClosed: return Value(s.geom && s.geom->poly.faces.size() > 3);
    case Fn::GeometryAngle: return Value(0.0);
    case Fn::InsideQuery:
    case Fn::OverlapsQuery:
    case Fn::TouchesQuery:
    case Fn::OcclusionQuery: return Value(false);
    case Fn::ContextCount: return Value(0.0);
    case Fn::ImageInfo: return Value(0.0);
    case Fn::PrintFn: return args.empty() ? Value(0.0) : args[0];
    case Fn::ConvertFn: return args.size() > 3 ? args[3] : Value(0.0);
    case Fn::ReadTextFile:
    case Fn::ReadStringTable:
    case Fn::ReadFloatTable: return Value(Array{});
    case Fn::Transpose: return args.empty() ? Value(0.0) : args[0];
    case Fn::ColorRamp:
    case Fn::ComputeColor: return Value(std::string("#ffffff"));
    case Fn::GetHue: return Value(0.0);
    default: return Value(0.0);
    }
}

}  // namespace proclod::interp
