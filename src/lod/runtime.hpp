// What a LodRuntime holds (for the rooms above lod: impostor baking).
#pragma once

#include "lod/lod_pipeline.hpp"
#include "lod/scene.hpp"
#include "proclod/lod.hpp"
#include "simplify/level_cache.hpp"

#include <memory>

namespace proclod {

/// For the project's own code above lod (the CLI, tests): the runtime's parts.
struct LodRuntimeAccess {
    static const LodRuntime::Impl& impl(const LodRuntime& rt) { return *rt.impl_; }
};

struct LodRuntime::Impl {
    LodPipeline pipeline;
    std::unique_ptr<LevelCache> cache;  ///< before scene: the scene refers to it
    std::unique_ptr<LodScene> scene;
};

}  // namespace proclod
