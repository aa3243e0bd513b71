// Attribute values given as text (--attr name=value, lot properties): typed
// by the attribute's declaration and parsed strictly, so that "1_000",
// "5=6" or "0x10" are refused rather than read as 1, 5 or 16.
#pragma once

#include "resolve/program.hpp"

#include <string>
#include <string_view>

namespace proclod {

/// The type an attribute's declaration gives it, as far as its default value
/// says without running it: a literal, an operator, a built-in function of
/// known result, another attribute. Unknown when the value's type is decided
/// only at run time (a user function, a shape attribute).
enum class AttrType { Unknown, Number, Bool, String };

/// "number", "boolean", "string" or "value".
const char* attr_type_name(AttrType type);

/// The declared type of attribute `id` of `program`.
AttrType declared_attr_type(const Program& program, int id);

/// A value parsed from text.
struct AttrText {
    AttrType type = AttrType::String;  ///< Number, Bool or String
    double number = 0.0;
    bool boolean = false;
    std::string text;
};

/// A decimal number, the whole of `text`: [+-] digits [. digits] [e [+-] digits]
/// (or .digits), finite. No hex, no digit separators, no spaces, no inf/nan.
bool parse_decimal_number(std::string_view text, double& out);

/// Parses `text` as a value for an attribute of type `declared`: a number
/// must be a decimal number (parse_decimal_number), a boolean "true" or
/// "false", a string is any text (one pair of surrounding double quotes is
/// dropped). Unknown takes a decimal number, then true/false, else a string.
/// False with `error` ("expects a number, got 'abc'") when it does not fit.
bool parse_attr_text(std::string_view text, AttrType declared, AttrText& out, std::string& error);

}  // namespace proclod
