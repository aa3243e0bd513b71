// Readers and writers: lots in, models out. Every writer is atomic: it writes
// a temporary file beside the target and renames it over the target, so the
// target path either holds a complete file or is untouched.
#pragma once

#include "proclod/diagnostics.hpp"
#include "proclod/geometry.hpp"
#include "proclod/model.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace proclod {

/// A lot: a planar polygon (outer loop CCW seen from above, +y) with optional
/// holes, plus per-lot attribute overrides and start rule.
struct Lot {
    Face polygon;
    std::map<std::string, std::string> attributes;  ///< name -> value text (as given to --attr)
    std::string start_rule;                          ///< empty = default start rule
    std::string name;                                ///< for diagnostics, e.g. "lots.geojson:feature 3"
};

/// A W x D rectangle in the xz-plane, first edge from the origin along +x,
/// the lot lying on the -z side so that its normal points up.
Lot rectangle_lot(double width, double depth);

/// A longitude and latitude in degrees (WGS84).
struct GeoOrigin {
    double lon = 0.0;
    double lat = 0.0;
};

/// How read_lots placed a file's coordinates.
struct LotSource {
    /// The positions were WGS84 longitude/latitude (RFC 7946) and are now
    /// metres on the plane tangent to the WGS84 ellipsoid at `origin`.
    bool geographic = false;
    GeoOrigin origin;  ///< world (0, 0, 0) when geographic: the centre of the data's lon/lat bounding box
    std::string crs;   ///< the name in the file's "crs" member, if it has one
    /// Street centre lines, world coordinates (y = 0): the LineString and
    /// MultiLineString features with a "highway" property (as OSM exports
    /// have). They are not lots; lot maps use them to find street fronts.
    std::vector<std::vector<vec3>> streets;
};

/// Local east/north metres of (lon, lat) on the plane tangent to the WGS84
/// ellipsoid at `origin` (ENU with the up component dropped): exact at the
/// origin, lengths off by about (d / 6371 km)^2 / 2 at distance d (1.2e-8 at
/// 1 km), so fine for a city district. lon/lat in degrees.
vec2 geo_to_local(double lon, double lat, const GeoOrigin& origin);

/// Reads lots from a GeoJSON FeatureCollection (Polygon / MultiPolygon, holes
/// kept, optional z ignored) or from the faces of an OBJ file. Metric GeoJSON
/// coordinates [x, y] map to world (x, 0, -y); longitude/latitude files (a
/// "crs" naming CRS84 / EPSG:4326, or, with no "crs", lon/lat-range numbers
/// on polygons under 0.05 wide) are first projected with geo_to_local about
/// the centre of their bounding box, and Web Mercator (EPSG:3857) unprojected
/// to lon/lat and projected the same way. Every feature property becomes an
/// attribute override, as text (start_rule / startRule: the start rule); see
/// lot_map.hpp to map other names (OpenStreetMap tags) onto a grammar's.
/// Problems are reported to `diags`; returns the lots read. `source`, when
/// given, tells how the coordinates were placed.
std::vector<Lot> read_lots(const std::string& path, Diagnostics& diags, LotSource* source = nullptr);

/// Writes `bytes` to `path` atomically. Returns false (and reports) on failure.
bool write_file_atomic(const std::string& path, std::string_view bytes, Diagnostics& diags);

/// Files written in full (and fsynced) under temporary names beside their
/// targets, the names of write_file_atomic ("NAME.tmp.PID.N"), then renamed
/// over their targets together by commit(): the files of one output (an OBJ
/// and its MTL) or of a whole run appear only once all of them are written.
/// What is not committed is removed by discard() or the destructor.
class StagedFiles {
public:
    StagedFiles() = default;
    StagedFiles(const StagedFiles&) = delete;
    StagedFiles& operator=(const StagedFiles&) = delete;
    ~StagedFiles();

    /// Writes `parts`, one after the other, to a temporary file for `target`.
    /// False (reported) on failure; nothing is left behind then.
    bool add(const std::string& target, const std::vector<std::string_view>& parts, Diagnostics& diags);
    /// Renames every staged file over its target, in the order they were
    /// added. Stops at the first failure (reported; the files not renamed
    /// stay staged) and returns false.
    bool commit(Diagnostics& diags);
    /// Removes the staged files.
    void discard();
    bool empty() const { return files_.empty(); }

private:
    struct Staged {
        std::string temp, target;
    };
    std::vector<Staged> files_;
};

/// A temporary file of write_file_atomic ("NAME.tmp.PID.N") that has not been
/// modified for this long has no live writer: writers write without pause.
inline constexpr int kStaleTempSeconds = 600;

/// Removes the temporary files of write_file_atomic directly in `dir` that
/// were left by writers killed mid-write (not modified for `min_age_seconds`;
/// live writers elsewhere, even on other hosts, are never touched). Returns
/// how many were removed; a missing or unreadable folder removes nothing.
int remove_stale_temp_files(const std::string& dir, int min_age_seconds = kStaleTempSeconds);

/// glTF 2.0: binary GLB when `path` ends in .glb, JSON + embedded buffer for .gltf.
bool write_gltf(const Model& model, const std::string& path, Diagnostics& diags);
/// Wavefront OBJ with a MTL file beside it (same stem), the MTL first.
bool write_obj(const Model& model, const std::string& path, Diagnostics& diags);
/// write_gltf and write_obj, staged in `out` instead of written: every file
/// refers to the others by their target names (an OBJ's mtllib names the
/// MTL it is staged with), so they are right once `out` is committed.
bool stage_gltf(const Model& model, const std::string& path, StagedFiles& out, Diagnostics& diags);
bool stage_obj(const Model& model, const std::string& path, StagedFiles& out, Diagnostics& diags);

/// Stats JSON: triangles, shapes, leaves, inserts, tags, bbox, warnings, errors, seconds.
std::string stats_json(const Model& model, const Diagnostics& diags);
bool write_stats(const Model& model, const Diagnostics& diags, const std::string& path);

/// Dispatches on the extension: .glb/.gltf -> glTF, .obj -> OBJ. Reports an
/// unknown extension as an error.
bool write_model(const Model& model, const std::string& path, Diagnostics& diags);
/// write_model, staged in `out` (see stage_obj).
bool stage_model(const Model& model, const std::string& path, StagedFiles& out, Diagnostics& diags);

/// Reads a glTF 2.0 file (.glb or .gltf) into a Model: one leaf per mesh
/// primitive of every node (node transforms composed), materials from
/// baseColorFactor/alphaMode, extras {rule, tags, asset, keep, level} where
/// present (as proclod writes them). Problems go to `diags`; false on failure.
bool read_gltf(const std::string& path, Model& out, Diagnostics& diags);

}  // namespace proclod
