// A fixed scene for evaluating fuzzed keep expressions: two foci, a handful
// of tags, three products (one per focus, one with neither) and a camera.
#pragma once

#include "lod/keep.hpp"

#include <array>
#include <string>
#include <vector>

namespace proclod_fuzz {

struct KeepScene {
    std::vector<std::string> tags{"Lot", "Facade", "Window", "Door", "Roof", "door", "ground_windows"};
    std::array<std::uint32_t, 3> window_tags{1, 2, 6};
    std::array<std::uint32_t, 2> door_tags{3, 5};
    std::array<std::uint32_t, 1> roof_tags{4};
    std::array<float, 5> errors{0.4f, 0.2f, 0.1f, 0.05f, 0.0f};
    std::vector<proclod::LodProduct> products;
    std::vector<proclod::FocusIndex> focus;
    proclod::Camera camera;

    KeepScene() {
        using namespace proclod;
        LodProduct w;
        w.center = vec3(3, 5, -1);
        w.half_size = vec3(0.6, 1.0, 0.15);
        w.tags = window_tags;
        w.focus_mask = 2;
        w.level_error = errors;
        LodProduct d;
        d.center = vec3(10, 1.8, 0);
        d.half_size = vec3(1.0, 1.8, 0.4);
        d.axes[0] = vec3(0, 0, 1);
        d.axes[2] = vec3(-1, 0, 0);
        d.tags = door_tags;
        d.focus_mask = 1;
        LodProduct r;
        r.center = vec3(10, 14, -7);
        r.half_size = vec3(10, 0, 7);  // flat
        r.tags = roof_tags;
        products = {w, d, r};
        focus = FocusIndex::build_all(products, 2);
        camera.position = vec3(45, 6, 30);
        camera.look_at = vec3(10, 6, -7);
        camera.fov_y = 50;
        camera.width = 1280;
        camera.height = 720;
    }

    proclod::KeepSymbols symbols(const std::vector<std::string>& focus_names) const {
        proclod::KeepSymbols s;
        s.focus = focus_names;
        s.known_tags = tags;
        const std::vector<std::string>* t = &tags;
        s.tag_id = [t](std::string_view name) {
            for (std::size_t i = 0; i < t->size(); ++i)
                if ((*t)[i] == name) return int(i);
            return -1;
        };
        return s;
    }

    /// Evaluates `prog` on every product with and without the camera; every
    /// keep must be in [-1, 100] (the documented clamp) and never NaN.
    void evaluate(const proclod::KeepProgram& prog) const {
        using namespace proclod;
        const KeepEnv with_camera(&camera, focus);
        const KeepEnv no_camera(nullptr, focus);
        const KeepEnv no_focus(&camera);
        for (const LodProduct& p : products) {
            for (const KeepEnv* env : {&with_camera, &no_camera, &no_focus}) {
                const double k = prog.eval(p, *env);
                if (!(k >= -1.0 && k <= 100.0)) __builtin_trap();
                (void)prog.steps(p, *env);
            }
        }
        (void)prog.disassemble();
    }
};

inline const KeepScene& keep_scene() {
    static const KeepScene scene;
    return scene;
}

}  // namespace proclod_fuzz
