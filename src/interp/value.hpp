// Runtime values of CGA expressions: float, bool, string and arrays.
#pragma once

#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace proclod {

class Value;
using Array = std::vector<Value>;

class Value {
public:
    Value() : v_(0.0) {}
    Value(double d) : v_(d) {}
    Value(int i) : v_(double(i)) {}
    Value(bool b) : v_(b) {}
    Value(std::string s) : v_(std::move(s)) {}
    Value(const char* s) : v_(std::string(s)) {}
    Value(Array a) : v_(std::make_shared<const Array>(std::move(a))) {}

    bool is_float() const { return std::holds_alternative<double>(v_); }
    bool is_bool() const { return std::holds_alternative<bool>(v_); }
    bool is_string() const { return std::holds_alternative<std::string>(v_); }
    bool is_array() const { return std::holds_alternative<std::shared_ptr<const Array>>(v_); }

    /// CGA conversions: bool -> 0/1, numeric strings parse, others 0 / false.
    double as_float() const;
    bool as_bool() const;
    std::string as_string() const;  ///< floats print like CGA's str()
    const Array& as_array() const;  ///< empty array for non-arrays

    const char* type_name() const;
    bool operator==(const Value& o) const;

private:
    std::variant<double, bool, std::string, std::shared_ptr<const Array>> v_;
};

}  // namespace proclod
