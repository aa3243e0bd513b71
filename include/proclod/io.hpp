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

/// Reads lots from a GeoJSON FeatureCollection (Polygon / MultiPolygon, metric
/// coordinates [x, y] mapped to world (x, 0, -y), optional z ignored) or from the faces
/// of an OBJ file. Problems are reported to `diags`; returns the lots read.
std::vector<Lot> read_lots(const std::string& path, Diagnostics& diags);

/// Writes `bytes` to `path` atomically. Returns false (and reports) on failure.
bool write_file_atomic(const std::string& path, std::string_view bytes, Diagnostics& diags);

/// glTF 2.0: binary GLB when `path` ends in .glb, JSON + embedded buffer for .gltf.
bool write_gltf(const Model& model, const std::string& path, Diagnostics& diags);
/// Wavefront OBJ with a MTL file beside it (same stem).
bool write_obj(const Model& model, const std::string& path, Diagnostics& diags);

/// Stats JSON: triangles, shapes, leaves, inserts, tags, bbox, warnings, errors, seconds.
std::string stats_json(const Model& model, const Diagnostics& diags);
bool write_stats(const Model& model, const Diagnostics& diags, const std::string& path);

/// Dispatches on the extension: .glb/.gltf -> glTF, .obj -> OBJ. Reports an
/// unknown extension as an error.
bool write_model(const Model& model, const std::string& path, Diagnostics& diags);

/// Reads a glTF 2.0 file (.glb or .gltf) into a Model: one leaf per mesh
/// primitive of every node (node transforms composed), materials from
/// baseColorFactor/alphaMode, extras {rule, tags, asset, keep, level} where
/// present (as proclod writes them). Problems go to `diags`; false on failure.
bool read_gltf(const std::string& path, Model& out, Diagnostics& diags);

}  // namespace proclod
