// Limits on what one run may read and make. Every bound a stranger's rule
// file or lot file could push is here, in one value the caller passes along
// (DeriveOptions::limits, and the readers that take a Limits); each is an
// error with its location when reached, never a crash or a hang.
#pragma once

#include <cstdint>

namespace proclod {

struct Limits {
    int max_depth = 200;                                   ///< nested rule applications per branch (at most 100000)
    /// Shapes per run. The default stops a runaway rule within seconds (a
    /// shape costs 1 to 30 us); the bundled city makes 189,000.
    std::uint64_t max_shapes = 1'000'000;
    /// Bytes of the model a run builds: each leaf's record and the vertices
    /// and indices of the geometry it owns (inserted assets are shared and
    /// bounded by max_asset_bytes). The default keeps a runaway within about
    /// 2 GB of memory, writers included; the bundled city needs about 85 MB.
    std::uint64_t max_model_bytes = std::uint64_t(512) << 20;
    std::uint64_t max_triangles = 1'000'000'000;           ///< triangles of the leaves per run, inserted assets included
    /// Vertices of one shape's geometry (extrude of a solid multiplies them:
    /// `A --> extrude(2) A` grows without bound in few shapes).
    std::uint64_t max_shape_vertices = std::uint64_t(1) << 22;
    /// Expression evaluation steps per lot (each evaluated expression node is
    /// one step): stops runaway recursive functions.
    std::uint64_t max_eval_steps = 1'000'000'000;
    std::uint64_t max_string_length = std::uint64_t(1) << 24;  ///< bytes of a string value
    std::uint64_t max_array_size = std::uint64_t(1) << 24;     ///< elements of an array value
    std::uint64_t max_asset_bytes = std::uint64_t(1) << 28;    ///< an asset file and each file it names (256 MiB)
    std::uint64_t max_asset_vertices = std::uint64_t(1) << 24; ///< vertices of an asset, or of an OBJ lot file
    std::uint64_t max_input_bytes = std::uint64_t(1) << 28;    ///< a rule file, lot file or lot map (256 MiB)
};

}  // namespace proclod
