#!/usr/bin/env python3
"""Builds the seed corpora fuzz/corpus/<target>/ from the project's own inputs:
examples/*.cga and lod*.toml, the example assets (cut down to small files), and
the string literals of the tests (rule files, configs, keep expressions, tag
expressions, GeoJSON and OBJ fixtures). Run from anywhere; rewrites the corpora.

    python3 fuzz/make_corpus.py
"""
import hashlib
import pathlib
import re
import shutil

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "fuzz" / "corpus"
MAX_SEED = 8 * 1024

TARGETS = ["fuzz_cga_roundtrip", "fuzz_check", "fuzz_derive", "fuzz_expr", "fuzz_keep", "fuzz_lod_config",
           "fuzz_tag_expr", "fuzz_obj", "fuzz_geojson"]

# fuzz_expr: one expression each, after a byte choosing the rule that uses it
# (see fuzz/fuzz_expr.cpp); values that are NaN, infinite, huge, negative,
# and the functions that turn numbers into positions and counts.
EXPR_SEEDS = ["0", "1", "-1", "0/0", "1/0", "-1/0", "1e300", "-1e300", "1e308 * 10", "2.5", "1e12", "4.5e15",
              "find(\"abcabc\", \"c\", 1e300)", "substring(\"abc\", 0/0, 3)", "listItem(s, 1e300)",
              "[1, 2, 3][1e300]", "a[0/0]", "a[-1e300 : 1e300]", "len(str(1e300))", "rand(0, 1e300)",
              "listSize(s) * 1e300", "f(f(0/0))", "ceil(-0.5)", "count(\"aaa\", \"a\")", "rint(1e19)",
              "case scope.sx > 5 : 0/0 else : 1e300", "geometry.area() * 1e300", "pow(10, 400)", "sqrt(-1)"]

ESCAPES = {"n": "\n", "t": "\t", "r": "\r", "0": "\0", "\\": "\\", '"': '"', "'": "'", "a": "\a",
           "b": "\b", "f": "\f", "v": "\v", "?": "?"}

LITERAL = re.compile(r'u8R"([^(\s]*)\((.*?)\)\1"|R"([^(\s]*)\((.*?)\)\3"|"((?:[^"\\\n]|\\.)*)"|(//[^\n]*)|(/\*.*?\*/)',
                     re.S)


def unescape(body):
    out, i = [], 0
    while i < len(body):
        c = body[i]
        if c != "\\":
            out.append(c)
            i += 1
            continue
        e = body[i + 1]
        if e == "x":
            m = re.match(r"[0-9a-fA-F]+", body[i + 2:])
            out.append(chr(int(m.group(0), 16)))
            i += 2 + len(m.group(0))
        elif e in "01234567" and re.match(r"[0-7]{1,3}", body[i + 1:]):
            m = re.match(r"[0-7]{1,3}", body[i + 1:])
            out.append(chr(int(m.group(0), 8)))
            i += 1 + len(m.group(0))
        else:
            out.append(ESCAPES.get(e, e))
            i += 2
    return "".join(out)


def literals(text):
    """Yields (string, offset) for every C++ string literal, adjacent ones joined."""
    pieces = []  # (start, end, value)
    for m in LITERAL.finditer(text):
        if m.group(6) or m.group(7):
            continue
        if m.group(2) is not None:
            value = m.group(2)
        elif m.group(4) is not None:
            value = m.group(4)
        else:
            value = unescape(m.group(5))
        pieces.append((m.start(), m.end(), value))
    joined = []
    for start, end, value in pieces:
        if joined and re.fullmatch(r"\s*", text[joined[-1][1]:start]):
            joined[-1] = (joined[-1][0], end, joined[-1][2] + value)
        else:
            joined.append((start, end, value))
    for start, _, value in joined:
        yield value, start


def call_before(text, offset):
    m = re.search(r"([A-Za-z_:]+)\s*\(\s*$", text[max(0, offset - 80):offset])
    return m.group(1) if m else ""


def add(seeds, target, data):
    if isinstance(data, str):
        data = data.encode("utf-8", "surrogateescape")
    if not data or len(data) > MAX_SEED:
        return
    seeds.setdefault(target, {})[hashlib.sha1(data).hexdigest()[:16]] = data


def small_obj(text, keep_vertices=48):
    """The first vertices of an OBJ file and the faces that only use them."""
    out, counts = [], {"v": 0, "vn": 0, "vt": 0}
    for line in text.splitlines():
        word = line.split(" ", 1)[0]
        if word in counts:
            counts[word] += 1
            if counts[word] <= keep_vertices:
                out.append(line)
        elif word == "f":
            idx = [int(p.split("/")[0]) for p in line.split()[1:]]
            if idx and all(0 < i <= keep_vertices for i in idx):
                out.append(line)
        elif word in ("mtllib", "usemtl", "o", "g", "s") or line.startswith("#"):
            out.append(line)
    return "\n".join(out[:400]) + "\n"


def main():
    seeds = {}
    # Rule files.
    for cga in sorted(ROOT.glob("examples/**/*.cga")):
        for t in ("fuzz_cga_roundtrip", "fuzz_check", "fuzz_derive"):
            add(seeds, t, cga.read_bytes())
    # LoD configurations, their keep expressions and selects.
    for toml in sorted(ROOT.glob("examples/**/*.toml")):
        text = toml.read_text()
        add(seeds, "fuzz_lod_config", text)
        m = re.search(r'keep\s*=\s*"""(.*?)"""', text, re.S)
        if m:
            add(seeds, "fuzz_keep", m.group(1))
        for sel in re.findall(r'select\s*=\s*"([^"]*)"', text):
            add(seeds, "fuzz_tag_expr", sel)
    # Assets, cut down.
    mtls = sorted(ROOT.glob("examples/**/*.mtl"))
    for i, obj in enumerate(sorted(ROOT.glob("examples/**/*.obj"))):
        text = small_obj(obj.read_text(errors="replace"))
        if i % 3 == 0 and mtls:
            text = text.replace("mtllib ", "mtllib m.mtl\n# was: mtllib ") + "#MTL\n" + mtls[i % len(mtls)].read_text()
        add(seeds, "fuzz_obj", text)
    # Test fixtures.
    for test in sorted(ROOT.glob("tests/*.cpp")):
        text = test.read_text(errors="replace")
        for value, at in literals(text):
            fn = call_before(text, at)
            if "-->" in value or re.match(r"\s*(attr|const|version|import)\b", value):
                for t in ("fuzz_cga_roundtrip", "fuzz_check", "fuzz_derive"):
                    add(seeds, t, value)
            if re.search(r"^\s*\[(camera|lod|focus)", value, re.M):
                add(seeds, "fuzz_lod_config", value)
            if test.name == "test_keep.cpp" and fn in ("compile", "eval_text", "expect_error", "expect_warning",
                                                       "compile_keep", "steps_of", "eval"):
                add(seeds, "fuzz_keep", value)
            if fn.endswith("TagExpr::parse") or fn == "parse_tags":
                add(seeds, "fuzz_tag_expr", value)
            if value.lstrip().startswith("{") and '"type"' in value:
                add(seeds, "fuzz_geojson", value)
            if re.search(r"^v\s", value, re.M) and re.search(r"^f\s", value, re.M):
                add(seeds, "fuzz_obj", value)
    for i, expr in enumerate(EXPR_SEEDS):
        for rule in (i % 12, (i * 5 + 3) % 12):
            add(seeds, "fuzz_expr", bytes([rule]) + expr.encode())
    for extra in ("Bottom and Window", "Door or (Window and not Top)", "!A && (B || c) AND d", "not not X"):
        add(seeds, "fuzz_tag_expr", extra)
    for t in TARGETS:
        d = OUT / t
        shutil.rmtree(d, ignore_errors=True)
        d.mkdir(parents=True)
        for name, data in sorted(seeds.get(t, {}).items()):
            (d / name).write_bytes(data)
        print(f"{t}: {len(seeds.get(t, {}))} seeds")


if __name__ == "__main__":
    main()
