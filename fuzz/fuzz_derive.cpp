// Derivation of small fuzzed grammars under tight limits (1000 shapes, depth
// 30, 50k triangles, 65536 vertices per shape, 200k evaluation steps, one
// thread, a 10 x 8 lot or an L-shaped one), then the model's invariants, the
// stats JSON and the glTF writer. Rule files that do not parse or resolve
// cleanly are skipped (fuzz_check covers those).
#include "fuzz_common.hpp"

#include "interp/derive.hpp"
#include "grammar/parser.hpp"
#include "proclod/io.hpp"
#include "resolve/program.hpp"

namespace {
constexpr std::size_t kMaxInput = 2 * 1024;

std::vector<proclod::Lot> lots_for(std::size_t size) {
    using namespace proclod;
    if (size % 2 == 0) return {rectangle_lot(10.0, 8.0)};
    Lot l;
    l.polygon.outer = {vec3(0, 0, 0), vec3(12, 0, 0), vec3(12, 0, -4), vec3(5, 0, -4), vec3(5, 0, -9), vec3(0, 0, -9)};
    l.name = "L lot";
    return {l};
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace proclod;
    if (size > kMaxInput) return 0;
    Diagnostics diags;
    auto file = parse_source(proclod_fuzz::as_text(data, size), proclod_fuzz::phantom_rule_path(), diags);
    if (!file || diags.has_errors()) return 0;
    std::unique_ptr<Program> program = build_program(std::move(file), diags);
    if (!program || diags.has_errors()) return 0;

    DeriveOptions opt;
    opt.limits.max_shapes = 1000;
    opt.limits.max_depth = 30;
    opt.limits.max_triangles = 50'000;  // the grown corpus's heaviest inputs took seconds each at 200k
    // An extruded solid grows six-fold per step (A --> extrude(2) A): at the
    // default 2^22 vertices per shape one input took 13 s.
    opt.limits.max_shape_vertices = 1 << 16;
    opt.limits.max_eval_steps = 200'000;  // recursive functions (f(n) = f(n-1) + f(n-1)) stop fast
    opt.limits.max_string_length = 1 << 16;
    opt.limits.max_array_size = 1 << 14;
    opt.threads = 1;
    opt.seed = size;
    Model model = derive(*program, lots_for(size), opt, diags);

    // Every index a writer follows must be in range.
    for (const Leaf& leaf : model.leaves) {
        if (leaf.mesh >= 0 && std::size_t(leaf.mesh) >= model.meshes.size()) __builtin_trap();
        if (leaf.material >= model.materials.size()) __builtin_trap();
        if (leaf.tags >= model.tag_sets.size()) __builtin_trap();
        if (leaf.rule >= model.names.size()) __builtin_trap();
        if (leaf.asset >= 0 && std::size_t(leaf.asset) >= model.assets.size()) __builtin_trap();
        if (leaf.lod_group >= 0 && std::size_t(leaf.lod_group) >= model.lod_groups.size()) __builtin_trap();
    }
    for (const auto& set : model.tag_sets)
        for (std::uint32_t t : set)
            if (t >= model.names.size()) __builtin_trap();
    for (const TriMesh& m : model.meshes) {
        if (m.indices.size() % 3 != 0) __builtin_trap();
        for (std::uint32_t i : m.indices)
            if (i >= m.positions.size()) __builtin_trap();
    }
    if (model.mesh_keys.size() != model.meshes.size()) __builtin_trap();

    (void)model.triangle_count();
    (void)model.bounds();
    (void)stats_json(model, diags);
    Diagnostics write_diags;
    (void)write_gltf(model, (proclod_fuzz::scratch_dir() / "out.glb").string(), write_diags);
    return 0;
}
