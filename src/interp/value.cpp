// CGA value conversions.
#include "interp/value.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace proclod {

double Value::as_float() const {
    if (auto d = std::get_if<double>(&v_)) return *d;
    if (auto b = std::get_if<bool>(&v_)) return *b ? 1.0 : 0.0;
    if (auto s = std::get_if<std::string>(&v_)) {
        const char* begin = s->c_str();
        char* end = nullptr;
        double d = std::strtod(begin, &end);
        return end == begin ? std::nan("") : d;
    }
    const Array& a = as_array();
    return a.empty() ? 0.0 : a.front().as_float();
}

bool Value::as_bool() const {
    if (auto b = std::get_if<bool>(&v_)) return *b;
    if (auto d = std::get_if<double>(&v_)) return *d != 0.0;
    if (auto s = std::get_if<std::string>(&v_)) return *s == "true" || *s == "1";
    return !as_array().empty();
}

std::string Value::as_string() const {
    if (auto s = std::get_if<std::string>(&v_)) return *s;
    if (auto b = std::get_if<bool>(&v_)) return *b ? "true" : "false";
    if (auto d = std::get_if<double>(&v_)) {
        if (std::isnan(*d)) return "nan";
        if (std::isinf(*d)) return *d > 0 ? "inf" : "-inf";
        char buf[40];
        if (*d == std::floor(*d) && std::fabs(*d) < 1e15) {
            std::snprintf(buf, sizeof buf, "%.0f", *d);
        } else {
            std::snprintf(buf, sizeof buf, "%.6g", *d);
        }
        return buf;
    }
    std::string out = "[";
    const Array& a = as_array();
    for (std::size_t i = 0; i < a.size(); ++i) out += (i ? "," : "") + a[i].as_string();
    return out + "]";
}

const Array& Value::as_array() const {
    static const Array empty;
    if (auto a = std::get_if<std::shared_ptr<const Array>>(&v_)) return **a;
    return empty;
}

const char* Value::type_name() const {
    if (is_float()) return "float";
    if (is_bool()) return "bool";
    if (is_string()) return "string";
    return "array";
}

bool Value::operator==(const Value& o) const {
    if (is_array() || o.is_array()) {
        if (!is_array() || !o.is_array()) return false;
        return as_array() == o.as_array();
    }
    if (is_string() || o.is_string()) return as_string() == o.as_string();
    if (is_bool() && o.is_bool()) return as_bool() == o.as_bool();
    return as_float() == o.as_float();
}

}  // namespace proclod
