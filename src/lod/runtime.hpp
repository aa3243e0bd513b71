// What a LodRuntime holds (for the rooms above lod: impostor baking).
#pragma once

#include "lod/lod_pipeline.hpp"
#include "lod/scene.hpp"
#include "proclod/lod.hpp"
#include "simplify/level_cache.hpp"

#include <memory>

namespace proclod {

struct LodRuntime::Impl {
    LodPipeline pipeline;
    std::unique_ptr<LevelCache> cache;  ///< before scene: the scene refers to it
    std::unique_ptr<LodScene> scene;
};

}  // namespace proclod
