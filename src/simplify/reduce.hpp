// Boundary-preserving asset reduction (paper §5.1, InsertLoD: "an external
// polygon reduction engine that guarantees boundary preservation"; the cache
// of reduced levels is level_cache.hpp).
//
// The engine is meshoptimizer's quadric edge-collapse simplifier (Garland and
// Heckbert 1997) with meshopt_SimplifyLockBorder: the open border of an asset,
// where neighbouring geometry meets it, never moves, so reduced assets leave
// no gaps. Reduction is a pure function over a mesh; LevelCache
// (level_cache.hpp) adds the quantized levels (`levels` steps of keep),
// shared by all derivation threads and kept on disk between runs.
#pragma once

#include "proclod/diagnostics.hpp"
#include "proclod/geometry.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace proclod {

struct ReduceOptions {
    /// Largest error the simplifier may reach, relative to the mesh extent
    /// (meshoptimizer's unit: 0.01 = 1% of the largest bounding-box side).
    /// The default 1 is no bound in practice, so the triangle target is what
    /// stops the reduction: the keep factor the criteria chose is honoured,
    /// and the error it costs is reported instead of limiting it.
    float max_relative_error = 1.0f;
    /// Faces meeting at more than this angle get separate vertex normals (a
    /// hard edge); smaller angles are smoothed, area weighted.
    float hard_angle_degrees = 60.0f;
};

enum class ReduceStatus : std::uint8_t {
    Ok,            ///< reduced, or returned unchanged at keep 100
    EmptyInput,    ///< no triangles: returned unchanged
    InvalidInput,  ///< index out of range, non-finite position, index count not a
                   ///< multiple of 3, or normals/uvs count != positions count: returned empty
};

struct ReducedMesh {
    TriMesh mesh;
    ReduceStatus status = ReduceStatus::Ok;
    float keep_percent = 100.0f;         ///< as applied, clamped to [0, 100]
    std::uint32_t source_triangles = 0;  ///< triangles of the input
    float relative_error = 0.0f;         ///< meshopt result_error: fraction of the mesh extent
    float error = 0.0f;                  ///< the same in asset units (x meshopt_simplifyScale)

    bool ok() const { return status != ReduceStatus::InvalidInput; }
};

/// Reduces `full` to `keep_percent` % of its triangles, keeping its open border.
///
/// keep >= 100 (or NaN) returns the input unchanged; keep <= 0 asks for zero
/// triangles, which gives the coarsest mesh the locked border allows (nothing
/// at all for a closed mesh without uv seams). Otherwise the simplifier runs on
/// vertices welded by position (and by uv where the mesh has uvs): assets
/// arrive with vertices split at hard edges, and meshoptimizer treats such
/// splits as seams, which it collapses only along their length, and locks every
/// vertex where more than two copies meet; on the example house's assets that
/// stalls reduction at 50-90% of the input whatever the target. Uv seams stay
/// seams, so texture charts survive. The simplifier may stop above the target
/// when only locked vertices remain. The result is compacted, normals are
/// recomputed (area weighted, split at hard edges, see ReduceOptions) and uvs
/// are kept where the input has them. Positions are always a subset of the
/// input's: edge collapses move no vertex. The result may hold zero-area
/// triangles along a locked border (meshoptimizer's way of keeping a border
/// vertex without a T-junction); their corners get the normal of a real face
/// beside them.
///
/// Preconditions: none; invalid input is reported in `status`, never a crash.
/// Thread safe (no shared state).
ReducedMesh reduce_mesh(const TriMesh& full, float keep_percent, const ReduceOptions& options = {});

/// Error in asset units of each cache level l = 0..levels (keep = 100 l /
/// levels, as LevelCache builds them); level `levels` is the full asset, 0.
/// Level 0 is keep 0, the coarsest border-locked mesh. The values are made
/// non-decreasing towards level 0 (each is at least the next finer level's),
/// because the simplifier's own error may dip by a hair between targets and
/// the criteria expect more reduction never to look better. One preparation,
/// then one simplification per level without the output stage: meant to run
/// once per asset. Empty when levels < 1 or the mesh is invalid; all zeros for
/// a mesh without triangles.
std::vector<float> level_errors(const TriMesh& full, int levels, const ReduceOptions& options = {});

}  // namespace proclod
