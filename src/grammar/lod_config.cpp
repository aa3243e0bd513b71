// Reader for the LoD configuration (docs/LOD_CONFIG.md). toml++ parses the file;
// this checks its structure and values, reporting every problem it finds with
// file:line:col, and records where the text of the keep expression and of the
// focus selects sits in the file so later compilers can point into it.
#include "grammar/tag_expr.hpp"
#include "core/files.hpp"
#include "core/names.hpp"
#include "core/text.hpp"
#include "grammar/lod_config.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>

namespace proclod {
namespace {

namespace fs = std::filesystem;
using KeyList = std::span<const std::string_view>;

constexpr std::array<std::string_view, 3> kTopKeys = {"camera", "focus", "lod"};
/// Largest camera coordinate (metres) and key time (seconds) accepted.
constexpr double kMaxCoordinate = 1e9;
constexpr std::array<std::string_view, 6> kCameraKeys = {"position", "look_at", "fov_y", "resolution", "frames", "keys"};
constexpr std::array<std::string_view, 3> kPathKeyKeys = {"t", "position", "look_at"};
constexpr std::array<std::string_view, 1> kFocusKeys = {"select"};
constexpr std::array<std::string_view, 5> kLodKeys = {"targets", "min_keep", "levels", "keep", "cache"};
constexpr int kMaxResolution = 100000;
constexpr int kMaxFrames = 1000000;

// ------------------------------------------------------------------ text

bool is_continuation(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

std::size_t codepoint_length(char lead) {
    const auto b = static_cast<unsigned char>(lead);
    if ((b & 0xE0) == 0xC0) return 2;
    if ((b & 0xF0) == 0xE0) return 3;
    if ((b & 0xF8) == 0xF0) return 4;
    return 1;  // ASCII (toml++ has rejected invalid UTF-8 already)
}

std::size_t codepoint_length(std::string_view s, std::size_t i) {
    return std::min(codepoint_length(s[i]), s.size() - i);
}

// Shortest text that reads back as `v` ("190", "0.5", "nan", "inf").
std::string number_text(double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string in_quotes(std::string_view s) { return "'" + std::string(s) + "'"; }

bool is_identifier(std::string_view s) {
    auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
    if (s.empty() || !alpha(s[0])) return false;
    return std::all_of(s.begin() + 1, s.end(), [&](char c) { return alpha(c) || (c >= '0' && c <= '9'); });
}

bool is_blank(std::string_view s) {
    return s.find_first_not_of(" \t\r\n") == std::string_view::npos;
}


// "; did you mean 'x'?" for a near miss (nearest_names), else the list of
// valid names. `open`/`close` decorate names: quotes for keys, brackets for tables.
std::string suggestion(std::string_view word, KeyList valid, std::string_view open = "'",
                       std::string_view close = "'") {
    if (std::string near = did_you_mean(nearest_names(word, valid, 1), open, close); !near.empty()) return near;
    std::string list;
    for (std::string_view v : valid) list.append(list.empty() ? "" : ", ").append(open).append(v).append(close);
    return "; expected one of " + list;
}

// TOML ends lines with LF or CRLF only: a file with old Mac line endings
// (a lone CR) fails at its first line break, which the message says.
std::string lone_cr_hint(std::string_view description) {
    return description.find("after '\\r'") != std::string_view::npos
               ? " (a line ending of a lone CR: TOML needs LF or CRLF line endings)"
               : "";
}

// ------------------------------------------------- string source mapping

// A read position in the config text that counts lines and columns the way
// toml++ does: only '\n' starts a line, every other code point is a column.
struct Cursor {
    std::string_view s;
    std::size_t i = 0;
    TextPos pos{1, 1};

    char peek(std::size_t k = 0) const { return i + k < s.size() ? s[i + k] : '\0'; }
    bool starts_with(std::string_view x) const { return s.substr(std::min(i, s.size())).starts_with(x); }
    bool at_line_break() const { return peek() == '\n' || starts_with("\r\n"); }
    void advance() {
        if (i >= s.size()) return;
        if (s[i] == '\n') pos = {pos.line + 1, 1};
        else ++pos.column;
        i += codepoint_length(s, i);
    }
    void advance(std::size_t n) {
        while (n-- > 0) advance();
    }
    void skip_line_break() { advance(peek() == '\r' ? 2 : 1); }
};

// Skips a line-ending backslash of a multi-line basic string: '\', spaces or
// tabs, a line break, then all whitespace and line breaks after it (TOML
// trims them). Leaves `c` alone and returns false when there is none.
bool skip_line_ending_backslash(Cursor& c) {
    Cursor k = c;
    k.advance();
    while (k.peek() == ' ' || k.peek() == '\t') k.advance();
    if (!k.at_line_break()) return false;
    while (k.peek() == ' ' || k.peek() == '\t' || k.at_line_break()) {
        if (k.at_line_break()) k.skip_line_break();
        else k.advance();
    }
    c = k;
    return true;
}

void append_utf8(std::uint32_t v, std::string& out) {
    if (v < 0x80) {
        out += char(v);
    } else if (v < 0x800) {
        out += char(0xC0 | (v >> 6));
        out += char(0x80 | (v & 0x3F));
    } else if (v < 0x10000) {
        out += char(0xE0 | (v >> 12));
        out += char(0x80 | ((v >> 6) & 0x3F));
        out += char(0x80 | (v & 0x3F));
    } else {
        out += char(0xF0 | (v >> 18));
        out += char(0x80 | ((v >> 12) & 0x3F));
        out += char(0x80 | ((v >> 6) & 0x3F));
        out += char(0x80 | (v & 0x3F));
    }
}

bool decode_unicode_escape(Cursor& c, int digits, std::string& out) {
    std::uint32_t v = 0;
    for (int d = 0; d < digits; ++d, c.advance()) {
        const char h = c.peek();
        const int x = hex_digit(h);
        if (x < 0) return false;
        v = v * 16 + std::uint32_t(x);
    }
    if (v > 0x10FFFF) return false;
    append_utf8(v, out);
    return true;
}

// Decodes the basic-string escape at `c` (a backslash) as TOML 1.0 defines
// it. Returns false for anything else.
bool decode_escape(Cursor& c, std::string& out) {
    c.advance();
    const char e = c.peek();
    c.advance();
    switch (e) {
    case 'b': out = "\b"; return true;
    case 'f': out = "\f"; return true;
    case 'n': out = "\n"; return true;
    case 'r': out = "\r"; return true;
    case 't': out = "\t"; return true;
    case '"': out = "\""; return true;
    case '\\': out = "\\"; return true;
    case 'u': return decode_unicode_escape(c, 4, out);
    case 'U': return decode_unicode_escape(c, 8, out);
    default: return false;
    }
}

// Decodes one source element of a string body at `c` (an escape, a line
// break, a character) into `out`; an empty `out` means trimmed text.
bool decode_step(Cursor& c, bool basic, bool multi, std::string& out) {
    out.clear();
    if (basic && c.peek() == '\\') {
        if (multi && skip_line_ending_backslash(c)) return true;
        return decode_escape(c, out);
    }
    if (multi && c.at_line_break()) {
        c.skip_line_break();  // TOML reads CRLF as "\n"
        out = "\n";
        return true;
    }
    out.assign(c.s.substr(c.i, codepoint_length(c.s, c.i)));
    c.advance();
    return true;
}

// Replays TOML's decoding of the string whose opening quote is at `c`,
// recording the file position of every byte of `decoded` plus its end in
// `map`. `start` is set to the first character of the body as soon as it is
// known. Returns false (leaving `map` incomplete) when the replay does not
// reproduce `decoded`, e.g. for exotic whitespace after a line-ending
// backslash; callers then map offsets as a verbatim copy from `start`.
bool map_string(Cursor c, std::string_view decoded, TextPos& start, std::vector<TextPos>& map) {
    const char q = c.peek();
    if (q != '"' && q != '\'') return false;
    const std::string delim(c.starts_with(std::string(3, q)) ? 3 : 1, q);
    const bool multi = delim.size() == 3, basic = q == '"';
    c.advance(delim.size());
    if (multi && c.at_line_break()) c.skip_line_break();  // TOML trims a newline right after """
    start = c.pos;
    std::string bytes;
    while (map.size() < decoded.size()) {
        const TextPos p = c.pos;
        if (c.i >= c.s.size() || !decode_step(c, basic, multi, bytes)) return false;
        for (char b : bytes) {
            if (map.size() == decoded.size() || decoded[map.size()] != b) return false;
            map.push_back(p);
        }
    }
    while (basic && multi && c.peek() == '\\' && skip_line_ending_backslash(c)) {
    }
    map.push_back(c.pos);
    return c.starts_with(delim);
}

// The position of byte `offset` of `text`: from `map` when known, else
// counting characters from `start` as if `text` were copied verbatim.
SourceLoc locate(const SourceLoc& start, const std::vector<TextPos>& map, std::string_view text,
                 std::size_t offset) {
    if (!map.empty()) {
        const TextPos& p = map[std::min(offset, map.size() - 1)];
        return {start.file, p.line, p.column};
    }
    if (start.line == 0) return start;
    offset = std::min(offset, text.size());
    while (offset > 0 && offset < text.size() && is_continuation(text[offset])) --offset;
    SourceLoc loc = start;
    for (std::size_t i = 0; i < offset; ++i) {
        if (text[i] == '\n') loc.line++, loc.column = 1;
        else if (!is_continuation(text[i])) loc.column++;
    }
    return loc;
}

// ------------------------------------------------------------- the reader

// Reads one config: collects errors (sorted by position at the end, so they
// print in file order whatever order the checks ran in).
class Reader {
public:
    Reader(std::string_view text, const std::string& path) : file_(intern_path(path)), path_(path), text_(text) {}

    bool run(LodConfig& out, Diagnostics& diags);

private:
    const std::string* file_;
    const std::string& path_;
    std::string_view text_;
    std::vector<std::size_t> line_starts_;
    std::vector<Diagnostic> errors_;

    void error(SourceLoc loc, std::string message) { errors_.push_back({Severity::Error, loc, std::move(message)}); }
    SourceLoc loc(const toml::source_region& r) const {
        return r.begin.line ? SourceLoc{file_, int(r.begin.line), int(r.begin.column)} : file_start();
    }
    SourceLoc loc(const toml::node& n) const { return loc(n.source()); }
    SourceLoc loc(const toml::key& k) const { return loc(k.source()); }
    SourceLoc file_start() const { return {file_, 1, 1}; }
    Cursor cursor_at(const toml::source_position& p);

    std::optional<toml::table> parse();
    void check_keys(const toml::table& t, KeyList valid, const std::string& section);
    void check_top_level(const toml::table& root);
    bool number(const toml::node& n, const std::string& what, const char* expected, double& out);
    bool integer(const toml::node& n, const std::string& what, std::int64_t lo, std::int64_t hi, int& out);
    bool vec3_value(const toml::node& n, const std::string& what, vec3& out);
    bool string_value(const toml::node& n, const std::string& what, std::string& text, SourceLoc& start,
                      std::vector<TextPos>& map);

    void read_camera(const toml::node* n, LodConfig& out);
    void read_view(const toml::table& t, Camera& camera);
    void read_single(const toml::table& t, LodConfig& out);
    void read_path(const toml::table& t, const toml::node& keys, LodConfig& out);
    bool read_key(const toml::node& n, CameraKey& key);
    void read_focus(const toml::node& n, LodConfig& out);
    void read_focus_entry(const toml::key& name, const toml::node& n, LodConfig& out);
    void read_lod(const toml::node* n, LodConfig& out);
    void read_targets(const toml::node& n, LodConfig& out);
    void read_cache(const toml::node& n, LodConfig& out);
};

std::optional<toml::table> Reader::parse() {
#if TOML_EXCEPTIONS
    try {
        return toml::parse(text_, std::string_view{});
    } catch (const toml::parse_error& e) {
        error(loc(e.source()), "invalid TOML: " + std::string(e.description()) + lone_cr_hint(e.description()));
        return std::nullopt;
    }
#else
    toml::parse_result r = toml::parse(text_, std::string_view{});
    if (!r) {
        error(loc(r.error().source()),
              "invalid TOML: " + std::string(r.error().description()) + lone_cr_hint(r.error().description()));
        return std::nullopt;
    }
    return std::move(r).table();
#endif
}

// A cursor on the character toml++ reported at `p` (line starts found once).
Cursor Reader::cursor_at(const toml::source_position& p) {
    if (line_starts_.empty()) {
        line_starts_.push_back(0);
        for (std::size_t i = 0; i < text_.size(); ++i)
            if (text_[i] == '\n') line_starts_.push_back(i + 1);
    }
    Cursor c{text_, text_.size(), {0, 0}};
    if (p.line == 0 || p.line > line_starts_.size()) return c;
    c.i = line_starts_[p.line - 1];
    c.pos = {int(p.line), 1};
    c.advance(p.column - 1);
    return c;
}

bool Reader::run(LodConfig& out, Diagnostics& diags) {
    if (std::optional<toml::table> root = parse()) {
        check_top_level(*root);
        read_camera(root->get("camera"), out);
        if (const toml::node* f = root->get("focus")) read_focus(*f, out);
        read_lod(root->get("lod"), out);
    }
    std::stable_sort(errors_.begin(), errors_.end(), [](const Diagnostic& a, const Diagnostic& b) {
        return std::pair(a.loc.line, a.loc.column) < std::pair(b.loc.line, b.loc.column);
    });
    for (Diagnostic& d : errors_) diags.error(d.loc, std::move(d.message));
    return errors_.empty();
}

void Reader::check_top_level(const toml::table& root) {
    for (auto&& [key, value] : root) {
        if (std::find(kTopKeys.begin(), kTopKeys.end(), key.str()) != kTopKeys.end()) continue;
        if (value.is_table())
            error(loc(key), "unknown table [" + std::string(key.str()) + "]" + suggestion(key.str(), kTopKeys, "[", "]"));
        else
            error(loc(key), "unknown top-level key " + in_quotes(key.str()) + suggestion(key.str(), kTopKeys));
    }
}

void Reader::check_keys(const toml::table& t, KeyList valid, const std::string& section) {
    for (auto&& [key, value] : t) {
        if (std::find(valid.begin(), valid.end(), key.str()) != valid.end()) continue;
        error(loc(key), "unknown key " + in_quotes(key.str()) + " in " + section + suggestion(key.str(), valid));
    }
}

// A finite number; TOML integers are accepted where floats are expected.
bool Reader::number(const toml::node& n, const std::string& what, const char* expected, double& out) {
    if (const auto* i = n.as_integer()) out = double(i->get());
    else if (const auto* f = n.as_floating_point()) out = f->get();
    else {
        error(loc(n), in_quotes(what) + " must be " + expected);
        return false;
    }
    if (std::isfinite(out)) return true;
    error(loc(n), in_quotes(what) + " must be finite, got " + number_text(out));
    return false;
}

bool Reader::integer(const toml::node& n, const std::string& what, std::int64_t lo, std::int64_t hi, int& out) {
    const auto* i = n.as_integer();
    const std::string range = std::to_string(lo) + " and " + std::to_string(hi);
    if (!i) {
        error(loc(n), in_quotes(what) + " must be an integer between " + range);
        return false;
    }
    if (i->get() < lo || i->get() > hi) {
        error(loc(n), in_quotes(what) + " must be between " + range + ", got " + std::to_string(i->get()));
        return false;
    }
    out = int(i->get());
    return true;
}

bool Reader::vec3_value(const toml::node& n, const std::string& what, vec3& out) {
    const char* expected = "an array of 3 numbers";
    const toml::array* a = n.as_array();
    if (!a || a->size() != 3) {
        error(loc(n), in_quotes(what) + " must be " + expected);
        return false;
    }
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
        const toml::node& c = *a->get(std::size_t(k));
        if (!number(c, what, expected, out[k])) {
            ok = false;
        } else if (std::fabs(out[k]) > kMaxCoordinate) {
            // Beyond this, path interpolation (squared distances) can overflow.
            error(loc(c), in_quotes(what) + " coordinates must lie within ±1e9 m, got " + number_text(out[k]));
            ok = false;
        }
    }
    return ok;
}

// A string value, with where its text starts and a byte -> position map.
bool Reader::string_value(const toml::node& n, const std::string& what, std::string& text, SourceLoc& start,
                          std::vector<TextPos>& map) {
    const auto* s = n.as_string();
    if (!s) {
        error(loc(n), in_quotes(what) + " must be a string");
        return false;
    }
    text = s->get();
    start = loc(n);
    TextPos body{start.line, start.column};
    map.clear();
    if (!map_string(cursor_at(n.source().begin), text, body, map)) map.clear();
    start = {file_, body.line, body.column};
    return true;
}

// ------------------------------------------------------------- [camera]

void Reader::read_camera(const toml::node* n, LodConfig& out) {
    if (!n) {
        error(file_start(), "missing [camera] table (a 'position' and 'look_at', or [[camera.keys]])");
        return;
    }
    const toml::table* t = n->as_table();
    if (!t) {
        error(loc(*n), "'camera' must be a table");
        return;
    }
    check_keys(*t, kCameraKeys, "[camera]");
    read_view(*t, out.camera);
    const toml::node* keys = t->get("keys");
    const toml::node* placed = t->contains("position") ? t->get("position") : t->get("look_at");
    if (keys && placed)
        error(loc(*placed), "[camera] has both 'position'/'look_at' and [[camera.keys]]; give one or the other");
    else if (keys)
        read_path(*t, *keys, out);
    else
        read_single(*t, out);
}

// What every frame shares: fov_y and resolution.
void Reader::read_view(const toml::table& t, Camera& camera) {
    if (const toml::node* f = t.get("fov_y")) {
        double fov = 0.0;
        if (number(*f, "fov_y", "a number of degrees", fov)) {
            if (fov > 0.0 && fov < 180.0) camera.fov_y = fov;
            else error(loc(*f), "'fov_y' must be between 0 and 180 degrees (exclusive), got " + number_text(fov));
        }
    }
    const toml::node* r = t.get("resolution");
    if (!r) return;
    const toml::array* a = r->as_array();
    const std::string expected =
        "'resolution' must be [width, height], 2 integers from 1 to " + std::to_string(kMaxResolution);
    int size[2] = {0, 0};
    for (std::size_t k = 0; a && a->size() == 2 && k < 2; ++k) {
        const auto* i = a->get(k)->as_integer();
        if (i && i->get() >= 1 && i->get() <= kMaxResolution) size[k] = int(i->get());
        else error(loc(*a->get(k)), expected);
    }
    if (!a || a->size() != 2) error(loc(*r), expected);
    if (size[0] && size[1]) camera.width = size[0], camera.height = size[1];
}

void Reader::read_single(const toml::table& t, LodConfig& out) {
    if (const toml::node* f = t.get("frames"))
        error(loc(*f), "'frames' needs a camera path ([[camera.keys]])");
    const toml::node* pos = t.get("position");
    const toml::node* look = t.get("look_at");
    if (!pos && !look) {
        error(loc(t), "[camera] needs either 'position' and 'look_at' or [[camera.keys]]");
        return;
    }
    if (!pos || !look) {
        error(loc(t), std::string("[camera] is missing ") + (pos ? "'look_at'" : "'position'"));
        return;
    }
    const bool pos_ok = vec3_value(*pos, "position", out.camera.position);
    const bool look_ok = vec3_value(*look, "look_at", out.camera.look_at);
    if (pos_ok && look_ok && out.camera.position == out.camera.look_at)
        error(loc(*look), "'look_at' equals 'position': the camera has no viewing direction");
}

void Reader::read_path(const toml::table& t, const toml::node& keys, LodConfig& out) {
    const toml::array* a = keys.as_array();
    if (!a) {
        error(loc(keys), "'keys' must be an array of tables ([[camera.keys]])");
        return;
    }
    if (a->size() < 2)
        error(loc(keys), "a camera path needs at least 2 [[camera.keys]], got " + std::to_string(a->size()));
    bool ok = a->size() >= 2;
    std::optional<double> prev_t;  // t of the previous key, when it was read without error
    for (const toml::node& n : *a) {
        CameraKey key;
        const bool read = read_key(n, key);
        if (read && prev_t && !(key.t > *prev_t))
            error(loc(*n.as_table()->get("t")), "[[camera.keys]] t must increase strictly: t = " +
                                                    number_text(key.t) + " follows t = " + number_text(*prev_t));
        ok = read && ok;
        prev_t = read ? std::optional<double>(key.t) : std::nullopt;
        out.keys.push_back(key);
    }
    out.frames = int(a->size());
    if (const toml::node* f = t.get("frames")) ok = integer(*f, "frames", 1, kMaxFrames, out.frames) && ok;
    if (!ok) return;
    out.camera.position = out.keys.front().position;
    out.camera.look_at = out.keys.front().look_at;
}

bool Reader::read_key(const toml::node& n, CameraKey& key) {
    const toml::table* t = n.as_table();
    if (!t) {
        error(loc(n), "'keys' must be an array of tables ([[camera.keys]])");
        return false;
    }
    check_keys(*t, kPathKeyKeys, "[[camera.keys]]");
    bool ok = true;
    for (std::string_view name : kPathKeyKeys) {
        if (t->contains(name)) continue;
        error(loc(*t), "[[camera.keys]] entry is missing " + in_quotes(name));
        ok = false;
    }
    if (!ok) return false;
    ok = number(*t->get("t"), "t", "a number", key.t);
    if (ok && std::fabs(key.t) > kMaxCoordinate) {
        error(loc(*t->get("t")), "'t' must lie within ±1e9 s, got " + number_text(key.t));
        ok = false;
    }
    ok = vec3_value(*t->get("position"), "position", key.position) && ok;
    ok = vec3_value(*t->get("look_at"), "look_at", key.look_at) && ok;
    if (ok && key.position == key.look_at) {
        error(loc(*t->get("look_at")), "'look_at' equals 'position': the camera has no viewing direction");
        ok = false;
    }
    return ok;
}

// -------------------------------------------------------------- [focus]

void Reader::read_focus(const toml::node& n, LodConfig& out) {
    const toml::table* t = n.as_table();
    if (!t) {
        error(loc(n), "'focus' must be a table of [focus.NAME] tables");
        return;
    }
    for (auto&& [name, value] : *t) read_focus_entry(name, value, out);
    // toml++ keeps keys sorted by name; focus bits follow the file instead.
    std::sort(out.focus.begin(), out.focus.end(), [](const FocusSpec& a, const FocusSpec& b) {
        return std::pair(a.name_loc.line, a.name_loc.column) < std::pair(b.name_loc.line, b.name_loc.column);
    });
    if (out.focus.size() > std::size_t(kMaxFocus))
        error(out.focus[kMaxFocus].name_loc, "too many focus entries: at most " + std::to_string(kMaxFocus) +
                                                 " (one bit each in a product's focus mask)");
}

void Reader::read_focus_entry(const toml::key& name, const toml::node& n, LodConfig& out) {
    const std::string section = "[focus." + std::string(name.str()) + "]";
    const bool named = is_identifier(name.str());
    if (!named)
        error(loc(name), "focus name " + in_quotes(name.str()) +
                             " must be an identifier ([A-Za-z_][A-Za-z0-9_]*): it becomes a tag name");
    const toml::table* t = n.as_table();
    if (!t) {
        error(loc(n), section + " must be a table with a 'select' tag expression");
        return;
    }
    check_keys(*t, kFocusKeys, section);
    const toml::node* select = t->get("select");
    if (!select) {
        error(loc(*t), section + " is missing 'select' (a tag expression, e.g. select = \"Door\")");
        return;
    }
    FocusSpec f;
    f.name = name.str();
    f.name_loc = loc(name);
    if (!string_value(*select, "select", f.select, f.loc, f.select_map)) return;
    if (is_blank(f.select)) error(loc(*select), section + " 'select' is empty");
    else if (named) out.focus.push_back(std::move(f));
}

// ---------------------------------------------------------------- [lod]

void Reader::read_lod(const toml::node* n, LodConfig& out) {
    if (!n) {
        error(file_start(), "missing [lod] table (it holds the 'keep' expression)");
        return;
    }
    const toml::table* t = n->as_table();
    if (!t) {
        error(loc(*n), "'lod' must be a table");
        return;
    }
    check_keys(*t, kLodKeys, "[lod]");
    out.targets_loc = loc(*t);
    if (const toml::node* v = t->get("targets")) read_targets(*v, out);
    if (const toml::node* v = t->get("min_keep")) {
        double keep = 0.0;
        if (number(*v, "min_keep", "a number from 0 to 100", keep)) {
            if (keep >= 0.0 && keep <= 100.0) out.min_keep = keep;
            else error(loc(*v), "'min_keep' must be between 0 and 100, got " + number_text(keep));
        }
    }
    if (const toml::node* v = t->get("levels")) integer(*v, "levels", 0, 1000, out.levels);
    if (const toml::node* v = t->get("cache")) read_cache(*v, out);
    const toml::node* keep = t->get("keep");
    if (!keep)
        error(loc(*t), "[lod] is missing 'keep' (the keep expression)");
    else if (string_value(*keep, "keep", out.keep, out.keep_loc, out.keep_map) && is_blank(out.keep))
        error(loc(*keep), "'keep' is empty");
}

void Reader::read_targets(const toml::node& n, LodConfig& out) {
    const char* expected = "'targets' must be an array of strings (globs over rule names)";
    const toml::array* a = n.as_array();
    if (!a) {
        error(loc(n), expected);
        return;
    }
    out.targets.clear();
    out.targets_loc = loc(n);
    for (const toml::node& e : *a) {
        const auto* s = e.as_string();
        if (!s) error(loc(e), expected);
        else if (s->get().empty()) error(loc(e), "empty pattern in 'targets'");
        else out.targets.push_back(s->get());
    }
}

void Reader::read_cache(const toml::node& n, LodConfig& out) {
    const auto* s = n.as_string();
    if (!s || s->get().empty()) {
        error(loc(n), "'cache' must be a non-empty string (a directory)");
        return;
    }
    fs::path dir(s->get());
    if (dir.is_relative()) dir = fs::path(path_).parent_path() / dir;
    out.cache_dir = dir.lexically_normal().string();
}

// Reads the regular file `path` of at most kMaxLodConfigBytes (read_input_file:
// a FIFO, device or huge file is refused without being read).
bool read_config_file(const std::string& path, std::string& text, Diagnostics& diags) {
    const SourceLoc at{intern_path(path), 0, 0};
    InputReadOptions read;
    read.max_bytes = kMaxLodConfigBytes;
    read.limit_name = "LoD config size limit";
    read.raise_with = nullptr;
    std::string why;
    switch (read_input_file(path, text, why, read)) {
    case InputStatus::Ok: return true;
    case InputStatus::TooLarge: diags.error(at, "LoD config is larger than 16 MiB; refusing to read it"); break;
    default: diags.error(at, "cannot read LoD config: it " + why); break;
    }
    return false;
}

// ------------------------------------------------------------ camera path

// Centripetal Catmull-Rom (alpha = 1/2) by the Barry-Goldman pyramid, at
// fraction u of the segment p1 -> p2. Unlike the uniform form it makes no
// cusps or loops within a segment when keys are unevenly spaced.
vec3 centripetal_catmull_rom(const vec3& p0, const vec3& p1, const vec3& p2, const vec3& p3, double u) {
    const double d12 = std::sqrt(glm::length(p2 - p1));
    if (d12 == 0.0) return p1;  // two equal keys: the camera holds still between them
    // A neighbour equal to its key would make a zero knot interval; a tiny
    // one keeps the divisions finite and the result the same.
    const double tiny = 1e-6 * d12;
    const double t1 = std::max(std::sqrt(glm::length(p1 - p0)), tiny);
    const double t2 = t1 + d12;
    const double t3 = t2 + std::max(std::sqrt(glm::length(p3 - p2)), tiny);
    const double t = t1 + u * d12;
    auto mix = [t](const vec3& a, const vec3& b, double ta, double tb) {
        return (a * (tb - t) + b * (t - ta)) / (tb - ta);
    };
    const vec3 a1 = mix(p0, p1, 0.0, t1), a2 = mix(p1, p2, t1, t2), a3 = mix(p2, p3, t2, t3);
    return mix(mix(a1, a2, 0.0, t2), mix(a2, a3, t1, t3), t1, t2);
}

// One coordinate curve of the path (position or look_at) at fraction u of
// segment k. Keys are returned exactly at u = 0 and 1.
vec3 path_point(const std::vector<CameraKey>& keys, std::size_t k, double u, vec3 CameraKey::*field) {
    const vec3& p1 = keys[k].*field;
    if (k + 1 >= keys.size() || u <= 0.0) return p1;
    const vec3& p2 = keys[k + 1].*field;
    if (u >= 1.0) return p2;
    if (keys.size() == 2) return p1 + (p2 - p1) * u;
    // At the ends, mirror the neighbour so the curve leaves the end key
    // heading straight for the next one.
    const vec3 p0 = k > 0 ? keys[k - 1].*field : 2.0 * p1 - p2;
    const vec3 p3 = k + 2 < keys.size() ? keys[k + 2].*field : 2.0 * p2 - p1;
    return centripetal_catmull_rom(p0, p1, p2, p3, u);
}

// The segment [keys[k].t, keys[k+1].t] holding t, and t's fraction along it.
std::pair<std::size_t, double> find_segment(const std::vector<CameraKey>& keys, double t) {
    if (keys.size() < 2 || !(t > keys.front().t)) return {0, 0.0};  // also NaN
    if (t >= keys.back().t) return {keys.size() - 2, 1.0};
    const auto it = std::upper_bound(keys.begin(), keys.end(), t,
                                     [](double v, const CameraKey& key) { return v < key.t; });
    const std::size_t k = std::size_t(it - keys.begin()) - 1;
    return {k, (t - keys[k].t) / (keys[k + 1].t - keys[k].t)};
}

}  // namespace

// ----------------------------------------------------------------- public

SourceLoc FocusSpec::select_location(std::size_t offset) const { return locate(loc, select_map, select, offset); }

SourceLoc LodConfig::keep_location(std::size_t offset) const { return locate(keep_loc, keep_map, keep, offset); }

int LodConfig::frame_count() const { return keys.empty() ? 1 : std::max(frames, 1); }

double LodConfig::time_at_frame(int i) const {
    if (keys.empty()) return 0.0;
    const int n = frame_count();
    i = std::clamp(i, 0, n - 1);
    if (i == 0) return keys.front().t;
    if (i == n - 1) return keys.back().t;  // exactly, whatever the rounding below
    const double t0 = keys.front().t, t1 = keys.back().t;
    return t0 + (t1 - t0) * i / (n - 1);
}

Camera LodConfig::camera_at(double t) const {
    Camera c = camera;
    if (keys.empty()) return c;
    const auto [k, u] = find_segment(keys, t);
    c.position = path_point(keys, k, u, &CameraKey::position);
    c.look_at = path_point(keys, k, u, &CameraKey::look_at);
    return c;
}

Camera LodConfig::camera_at_frame(int i) const { return camera_at(time_at_frame(i)); }

bool parse_lod_config(std::string_view text, const std::string& path, LodConfig& out, Diagnostics& diags) {
    out = LodConfig{};
    out.path = path;
    if (text.size() > kMaxLodConfigBytes) {
        diags.error({intern_path(path), 0, 0}, "LoD config is larger than 16 MiB; refusing to read it");
        return false;
    }
    // toml++ skips a byte order mark without counting it in columns; so do we.
    if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
    return Reader(text, path).run(out, diags);
}

bool load_lod_config(const std::string& path, LodConfig& out, Diagnostics& diags) {
    std::string text;
    if (!read_config_file(path, text, diags)) {
        out = LodConfig{};
        out.path = path;
        return false;
    }
    return parse_lod_config(text, path, out, diags);
}

bool glob_match(std::string_view pattern, std::string_view name) {
    constexpr std::size_t none = std::string_view::npos;
    std::size_t p = 0, n = 0;
    std::size_t star = none, resume = 0;  // the last '*' seen, and where its match in `name` ends
    while (n < name.size()) {
        const char c = p < pattern.size() ? pattern[p] : '\0';
        if (p < pattern.size() && c == '*') {
            star = p++;
            resume = n;
        } else if (p < pattern.size() && c == '?') {
            ++p;
            n += codepoint_length(name, n);
        } else if (p < pattern.size() && c == name[n]) {
            ++p;
            ++n;
        } else if (star != none) {
            // Let the last '*' swallow one more character and retry after it.
            p = star + 1;
            resume += codepoint_length(name, resume);
            n = resume;
        } else {
            return false;
        }
    }
    while (p < pattern.size() && pattern[p] == '*') ++p;
    return p == pattern.size();
}

}  // namespace proclod
