// Expression evaluation: the input is one CGA expression, put into a small
// fixed rule file as an attribute whose value the rules test and pass to the
// operations that turn numbers into counts, indices and coordinates (the
// first byte picks the rule: a condition, extrude and comp, a split, the
// scope operations, primitives, roofs, setback and offset, shapeL,
// alignScopeToGeometry), so that the built-in functions (find, substring,
// listItem, indexing, ...) and the operations see NaN, infinities and huge
// values. Derived under tight limits; a sanitizer finding or a broken
// invariant of the model is a crash. Inputs that do not parse or resolve are
// skipped.
#include "fuzz_common.hpp"

#include "grammar/parser.hpp"
#include "interp/derive.hpp"
#include "resolve/program.hpp"

#include <cmath>
#include <string>

namespace {

constexpr std::size_t kMaxInput = 512;

// `v` is the fuzzed expression; `s` a string list and `a` an array to index.
constexpr const char* kPrelude =
    "attr s = \"ab;cd;ef;\"\n"
    "attr a = [1, 2, 3]\n"
    "f(x) = x\n";

constexpr const char* kRules[] = {
    "Lot --> case v == 0 : A else : B\n",
    "Lot --> extrude(v) comp(f) { v : A | all : B }\n",
    "Lot --> split(x) { v : A | ~1 : B }*\n",
    "Lot --> s(v, 1, v) t(v, 0, 0) r(0, v, 0) center(xz) A\n",
    "Lot --> primitiveCone(v) primitiveCylinder(v) A\n",
    "Lot --> roofHip(v) A\n",
    "Lot --> roofShed(30, v) A\n",
    "Lot --> setback(v) { front : A | remainder : offset(v) B }\n",
    "Lot --> shapeL(v, v) { shape : A | remainder : B }\n",
    "Lot --> extrude(3) alignScopeToGeometry(yUp, v, v) color(v, v, v) A\n",
    "Lot --> split(x) { ~v : A }* \n",
    "Lot --> case listItem(s, v) == \"cd\" || substring(\"abcdef\", v, v) == \"b\" || find(\"aaa\", \"a\", v) == 1 : A\n"
    "        else : print(a[v]) B\n",
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace proclod;
    if (size < 2 || size > kMaxInput) return 0;
    const std::size_t rule = data[0] % (sizeof kRules / sizeof kRules[0]);
    const std::string_view expr = proclod_fuzz::as_text(data + 1, size - 1);
    if (expr.find('\n') != std::string_view::npos) return 0;  // one expression, one line
    const std::string text = std::string(kPrelude) + "attr v = " + std::string(expr) + "\n" + kRules[rule];
    Diagnostics diags;
    auto file = parse_source(text, proclod_fuzz::phantom_rule_path(), diags);
    if (!file || diags.has_errors()) return 0;
    std::unique_ptr<Program> program = build_program(std::move(file), diags);
    if (!program || diags.has_errors()) return 0;

    DeriveOptions opt;
    opt.limits.max_shapes = 2000;
    opt.limits.max_depth = 20;
    opt.limits.max_triangles = 20'000;
    opt.limits.max_shape_vertices = 1 << 14;
    opt.limits.max_eval_steps = 100'000;
    opt.limits.max_string_length = 1 << 14;
    opt.limits.max_array_size = 1 << 12;
    opt.threads = 1;
    Model model = derive(*program, {rectangle_lot(10.0, 8.0)}, opt, diags);

    // Whatever the expression, the model holds only finite numbers.
    for (const TriMesh& m : model.meshes) {
        for (const auto& p : m.positions)
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) __builtin_trap();
        for (std::uint32_t i : m.indices)
            if (i >= m.positions.size()) __builtin_trap();
    }
    for (const Material& mat : model.materials)
        for (int k = 0; k < 4; ++k)
            if (!std::isfinite(mat.color[k])) __builtin_trap();
    for (const Leaf& leaf : model.leaves)
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r)
                if (!std::isfinite(leaf.transform[c][r])) __builtin_trap();
    return 0;
}
