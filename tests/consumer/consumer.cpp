// Derives a rule file on a 20 x 14 m lot through the public API only, then
// draws frame 0 of a LoD configuration, and prints what it got:
//   consumer RULES.cga LOD.toml
// Exit 0 when both worked and the frame holds LoD groups; 1 otherwise.
#include <proclod/proclod.hpp>

#include <cstdio>
#include <iostream>

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: consumer RULES.cga LOD.toml\n");
        return 2;
    }
    proclod::Diagnostics diags;
    const proclod::Rules rules = proclod::Rules::load(argv[1], diags);
    if (!rules.valid()) {
        diags.print(std::cerr);
        return 1;
    }
    const std::vector<proclod::Lot> lots{proclod::rectangle_lot(20, 14)};
    const proclod::Model model = proclod::derive(rules, lots, {}, diags);
    const auto runtime = proclod::LodRuntime::create(argv[1], argv[2], lots, {}, diags);
    if (diags.has_errors() || !runtime) {
        diags.print(std::cerr);
        return 1;
    }
    proclod::DrawList frame;
    runtime->draw(runtime->camera(0), frame, diags);
    std::size_t instances = 0;
    for (const proclod::DrawBatch& b : frame.batches) instances += b.instances.size();
    std::printf("proclod %s\nderived_triangles=%llu\nframe_triangles=%llu\ngroups=%llu\nbatches=%zu\ninstances=%zu\n",
                PROCLOD_VERSION, static_cast<unsigned long long>(model.triangle_count()),
                static_cast<unsigned long long>(frame.stats.triangles),
                static_cast<unsigned long long>(frame.stats.groups), frame.batches.size(), instances);
    return model.triangle_count() > 0 && frame.stats.groups > 0 && !frame.batches.empty() ? 0 : 1;
}
