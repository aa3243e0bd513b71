// LodRuntime: the public LoD scene (proclod/lod.hpp) over the pipeline:
// prepare_lod (load, rewrite, compile), one derivation, LodScene.
#include "lod/runtime.hpp"

#include <filesystem>

namespace proclod {

LodRuntime::LodRuntime(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LodRuntime::~LodRuntime() = default;

std::unique_ptr<LodRuntime> LodRuntime::create(const std::string& rules_path, const std::string& config_path,
                                               const std::vector<Lot>& lots, const LodOptions& options,
                                               Diagnostics& diags) {
    const int errors = diags.error_count();
    auto impl = std::make_unique<Impl>();
    const DeriveOptions& d = options.derive;
    if (!prepare_lod(rules_path, config_path, d.start_rule, impl->pipeline, diags, d.allowed_roots, d.limits))
        return nullptr;
    const LodConfig& config = impl->pipeline.config;
    std::string cache_dir = options.cache_dir;
    if (cache_dir.empty() && config.cache_dir) cache_dir = *config.cache_dir;
    LodSettings settings = lod_settings(config);
    settings.impostor_dir = !options.impostor_dir.empty() ? options.impostor_dir
                            : cache_dir.empty()           ? std::string()
                                                          : (std::filesystem::path(cache_dir) / "impostors").string();
    impl->cache = std::make_unique<LevelCache>(cache_dir);
    Model model = derive(*impl->pipeline.rewritten, lots, d, diags);
    if (diags.error_count() > errors) return nullptr;
    impl->scene = std::make_unique<LodScene>(std::move(model), settings, *impl->cache, diags);
    if (const int missing = impl->scene->missing_impostor_images(); missing > 0) {
        const SourceLoc at{intern_path(config_path), 0, 0};
        if (settings.impostor_dir.empty())
            diags.warning(at, "no impostor folder (LodOptions::impostor_dir or cache_dir): the impostors of " +
                                  std::to_string(missing) + " asset(s) are drawn untextured");
        else
            diags.warning(at, std::to_string(missing) + " asset(s) have no impostor image in '" +
                                  settings.impostor_dir +
                                  "': their impostors are drawn untextured until bake_impostors() (render.hpp, "
                                  "needs an OpenGL context) or `proclod bake` makes them");
    }
    return std::unique_ptr<LodRuntime>(new LodRuntime(std::move(impl)));
}

const Model& LodRuntime::model() const { return impl_->scene->model(); }
int LodRuntime::frame_count() const { return impl_->pipeline.config.frame_count(); }
Camera LodRuntime::camera(int frame) const { return impl_->pipeline.config.camera_at_frame(frame); }
const std::string& LodRuntime::impostor_dir() const { return impl_->scene->settings().impostor_dir; }
int LodRuntime::missing_impostors() const { return impl_->scene->missing_impostor_images(); }
void LodRuntime::reload_impostors() { impl_->scene->reload_impostor_images(); }

void LodRuntime::draw(const Camera& camera, DrawList& out, Diagnostics& diags) const {
    const FrameChoice choice = impl_->scene->choose(*impl_->pipeline.keep, camera);
    impl_->scene->draw(choice, out, diags);
}

Model LodRuntime::build(const Camera& camera, Diagnostics& diags) const {
    return impl_->scene->build(impl_->scene->choose(*impl_->pipeline.keep, camera), diags);
}

}  // namespace proclod
