// The LoD configuration (DESIGN.md §4, the paper's "LoD user configuration
// script"): a TOML file beside the rules holding the camera (one view or a
// path), the Focus definitions, which Insert rules get LoD and the keep
// expression. This reader only checks the file's structure and values; the
// keep expression and the focus selects are held as text with their file
// positions and compiled elsewhere.
#pragma once

#include "proclod/diagnostics.hpp"
#include "proclod/geometry.hpp"
#include "proclod/lod.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace proclod {

/// Largest config file accepted, in bytes (16 MiB).
inline constexpr std::size_t kMaxLodConfigBytes = std::size_t(16) << 20;
/// Most focus entries: LodProduct::focus_mask has one bit per focus.
inline constexpr int kMaxFocus = int(kFocusBits);

/// A line and column (1-based, columns counted in characters) in the config.
struct TextPos {
    int line = 0;
    int column = 0;
};

/// [focus.NAME] select = "...": a named boolean tag expression.
struct FocusSpec {
    std::string name;    ///< an identifier; becomes a tag name
    std::string select;  ///< the tag expression text, e.g. "Bottom and Window"
    SourceLoc loc;       ///< the first character of `select` in the file
    SourceLoc name_loc;  ///< the NAME key
    /// File position of each byte of `select`, plus one for its end (empty
    /// when unknown; see select_location).
    std::vector<TextPos> select_map;

    /// Returns the file position of byte `offset` of `select` (the end of the
    /// string for offset >= select.size()).
    SourceLoc select_location(std::size_t offset) const;
};

/// One key of a camera path.
struct CameraKey {
    double t = 0.0;
    vec3 position{0.0};
    vec3 look_at{0.0};
};

/// A parsed LoD configuration. Defaults are the documented defaults of the file.
struct LodConfig {
    std::string path;  ///< the file it was read from

    Camera camera;                ///< the single camera, or the path's first frame (fov, resolution from [camera])
    std::vector<CameraKey> keys;  ///< empty for a single camera; else >= 2, strictly increasing t
    int frames = 1;               ///< frames to sample along the path (1 for a single camera)

    std::vector<FocusSpec> focus;  ///< in file order; at most kMaxFocus

    std::vector<std::string> targets{"*"};  ///< globs over rule names (see glob_match)
    SourceLoc targets_loc;                  ///< the targets array; the [lod] table when defaulted
    double min_keep = 10.0;                 ///< keep below this -> impostor; 0..100
    int levels = 20;                        ///< cache quantization steps; 0 = continuous; 0..1000

    std::string keep;  ///< the keep expression text
    SourceLoc keep_loc;  ///< where keep's first character is in the file
    /// File position of each byte of `keep`, plus one for its end. Filled by
    /// the reader so that escapes, a trimmed first newline, CRLF line ends and
    /// line-ending backslashes are accounted for; when empty (a hand-made
    /// config), `keep` is taken to be a verbatim copy of the file from keep_loc.
    std::vector<TextPos> keep_map;

    std::optional<std::string> cache_dir;  ///< [lod] cache, resolved against the config file's folder

    /// Returns the file position (line, column in characters) of byte
    /// `offset` of `keep`; offsets inside a multi-byte character or escape
    /// give that character's position, offsets >= keep.size() the end of the
    /// string (its closing quotes).
    SourceLoc keep_location(std::size_t offset) const;

    /// Returns the number of frames: `frames` for a path, 1 for a single camera.
    int frame_count() const;
    /// Returns the path time of frame i: frames are spaced evenly in t from
    /// the first key (frame 0) to the last (frame frame_count() - 1); 0 for a
    /// single camera. i is clamped to the valid range.
    double time_at_frame(int i) const;
    /// Returns the camera at path time t (clamped to the keys' range):
    /// position and look_at follow centripetal Catmull-Rom curves through the
    /// keys (a straight line for 2 keys), each key reached exactly at its t;
    /// the rest (fov, resolution, up, planes) is `camera`'s. Returns `camera`
    /// for a single camera.
    Camera camera_at(double t) const;
    /// Returns camera_at(time_at_frame(i)).
    Camera camera_at_frame(int i) const;
};

/// Reads and checks the config at `path`. Every problem is reported to
/// `diags` with its file:line:col (several per run where possible). Returns
/// false on any error; `out` is then partly filled and should not be used.
bool load_lod_config(const std::string& path, LodConfig& out, Diagnostics& diags);

/// As load_lod_config, for config text already in memory; `path` names it in
/// diagnostics and anchors a relative [lod] cache directory.
bool parse_lod_config(std::string_view text, const std::string& path, LodConfig& out, Diagnostics& diags);

/// Returns true when `name` matches the glob `pattern` in full: '*' matches
/// any run of characters (also none), '?' exactly one character (a UTF-8
/// code point), anything else itself, case-sensitively. No escapes or classes.
bool glob_match(std::string_view pattern, std::string_view name);

}  // namespace proclod
