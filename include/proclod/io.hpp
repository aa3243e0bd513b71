// Readers and writers: lots in, models out. Every writer is atomic: it writes
// a temporary file beside the target and renames it over the target, so the
// target path either holds a complete file or is untouched; the files of one
// output (an OBJ and its MTL) appear together.
//
// Thread safety: every function here keeps no state between calls, so any
// number may run at once on different files. Problems are reported to the
// Diagnostics given (each is thread safe); none throws for bad input.
#pragma once

#include "proclod/diagnostics.hpp"
#include "proclod/geometry.hpp"
#include "proclod/limits.hpp"
#include "proclod/lot.hpp"
#include "proclod/model.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace proclod {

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
/// given, tells how the coordinates were placed. The file is read within
/// `limits` (max_input_bytes; an OBJ file's vertices within max_asset_vertices).
std::vector<Lot> read_lots(const std::string& path, Diagnostics& diags, LotSource* source = nullptr,
                           const Limits& limits = {});

/// What per-product data a glTF file carries (gltf_writer.cpp's header has
/// the layout): none; one row per (lot, rule, tags, asset, LoD form) of each
/// lot; or one row per leaf.
enum class GltfMetadata : std::uint8_t { None, Lots, Leaves };

/// "none", "lots", "leaves" -> the mode; false for anything else.
bool parse_gltf_metadata(const std::string& text, GltfMetadata& out);

struct GltfOptions {
    GltfMetadata metadata = GltfMetadata::Lots;
};

/// glTF 2.0: binary GLB when `path` ends in .glb, JSON + embedded buffer for
/// .gltf. Meshes shared by several leaves are GPU instanced
/// (EXT_mesh_gpu_instancing), the geometry used once is merged into one mesh
/// per lot, and the product data follows `options.metadata`.
bool write_gltf(const Model& model, const std::string& path, Diagnostics& diags, const GltfOptions& options = {});
/// Wavefront OBJ with a MTL file beside it (same stem), the MTL first.
bool write_obj(const Model& model, const std::string& path, Diagnostics& diags);

/// Stats JSON: triangles, faces (polygons as generated, before triangulation;
/// an OBJ asset's polygons, a glTF asset's triangles, per instance), vertices
/// (each leaf's mesh shares its vertices, nothing merged across leaves),
/// shapes, leaves, inserts, tags, levels, bbox, reports (report(key, value):
/// { key: { n, sum, avg, min, max[, strings] } }), prints (print(value), in
/// derivation order), warnings, errors, seconds.
std::string stats_json(const Model& model, const Diagnostics& diags);
bool write_stats(const Model& model, const Diagnostics& diags, const std::string& path);

/// Dispatches on the extension: .glb/.gltf -> glTF, .obj -> OBJ. Reports an
/// unknown extension as an error. `gltf` applies to glTF output only.
bool write_model(const Model& model, const std::string& path, Diagnostics& diags, const GltfOptions& gltf = {});

/// Reads a glTF 2.0 file (.glb or .gltf) into a Model: one leaf per mesh
/// primitive of every node (node transforms composed) and per GPU instance
/// (EXT_mesh_gpu_instancing), materials from baseColorFactor/alphaMode. The
/// product data proclod writes (gltf_writer.cpp) is restored: primitives with
/// proclod feature IDs are split back into one leaf per feature, each with
/// its rule, tags, lot, asset and LoD form; node extras {rule, tags, asset,
/// keep, level} of older files are read too. Problems go to `diags`; false on
/// failure.
bool read_gltf(const std::string& path, Model& out, Diagnostics& diags);

}  // namespace proclod
