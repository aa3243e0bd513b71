#!/usr/bin/env bash
# Builds the libFuzzer targets with clang 14 (ASan + UBSan) and runs each one
# for TIME seconds, one after another, then prints executions and coverage.
#
#   fuzz/run.sh TIME [BUILD_DIR] [TARGET...]
#
#   TIME       seconds per target (libFuzzer -max_total_time)
#   BUILD_DIR  build folder (default /tmp/build-fuzz; anything outside the
#              source tree, or build-fuzz/ inside it, which .gitignore covers)
#   TARGET     fuzz_* names to run (default: every fuzz/fuzz_*.cpp)
#
# Environment: FUZZ_FLAGS adds libFuzzer flags (e.g. FUZZ_FLAGS=-only_ascii=1, or
# "-fork=1 -ignore_crashes=1" to go on fuzzing past a known crash);
# FUZZ_NO_BUILD=1 skips the build. Needs clang-14 and libclang-rt-14-dev
# (apt-get install -y clang-14 libclang-rt-14-dev).
#
# Each target starts from its seeds in fuzz/corpus/<target>/ (read only) and
# grows a working corpus in BUILD_DIR/corpus/<target>/, kept between runs.
# Crashes, leaks, timeouts and out-of-memory inputs are written to
# BUILD_DIR/artifacts/<target>/ and make the script exit 1; minimise one with
#   BUILD_DIR/fuzz_X -minimize_crash=1 -runs=100000 -exact_artifact_path=fuzz/crashes/X-name CRASH
set -u -o pipefail

if [[ $# -lt 1 || ! "$1" =~ ^[0-9]+$ ]]; then
    sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
fi
TIME=$1
SRC=$(cd "$(dirname "$0")/.." && pwd)
# The seed corpora are made from the project's own inputs, not committed.
for f in "$SRC"/fuzz/fuzz_*.cpp; do
    [ -d "$SRC/fuzz/corpus/$(basename "$f" .cpp)" ] || { python3 "$SRC/fuzz/make_corpus.py"; break; }
done
BUILD=${2:-/tmp/build-fuzz}
shift $(( $# >= 2 ? 2 : 1 ))

CXX=${CXX:-clang++-14}
if [[ -z "${FUZZ_NO_BUILD:-}" ]]; then
    cmake -S "$SRC" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
          -DCMAKE_CXX_COMPILER="$CXX" -DPROCLOD_FUZZ=ON -DPROCLOD_BUILD_TESTS=OFF -DPROCLOD_BUILD_BENCH=OFF \
          >"$BUILD.cmake.log" 2>&1 || { cat "$BUILD.cmake.log"; exit 1; }
fi

if [[ $# -gt 0 ]]; then
    TARGETS=("$@")
else
    TARGETS=()
    for f in "$SRC"/fuzz/fuzz_*.cpp; do TARGETS+=("$(basename "$f" .cpp)"); done
fi
if [[ -z "${FUZZ_NO_BUILD:-}" ]]; then
    ninja -C "$BUILD" "${TARGETS[@]}" || exit 1
fi
mkdir -p "$BUILD/logs"

dict_of() {
    case "$1" in
        fuzz_cga_roundtrip|fuzz_check|fuzz_derive|fuzz_expr) echo cga ;;
        fuzz_lod_config) echo lod ;;
        fuzz_keep) echo keep ;;
        fuzz_tag_expr) echo tag_expr ;;
        fuzz_obj) echo obj ;;
        fuzz_geojson) echo geojson ;;
    esac
}

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
# Scratch files of the targets that go through the file system.
if [[ -z "${TMPDIR:-}" && -d /dev/shm && -w /dev/shm ]]; then export TMPDIR=/dev/shm; fi

status=0
summary=()
# The crashes found earlier (fuzz/crashes/<target>-<what>) must run cleanly.
for c in "$SRC"/fuzz/crashes/fuzz_*; do
    t=${c##*/}; t=${t%%-*}
    [[ " ${TARGETS[*]} " == *" $t "* ]] || continue
    if ! "$BUILD/$t" "$c" >"$BUILD/logs/$t.regression.log" 2>&1; then
        echo "$t: regression input ${c#"$SRC"/} FAILED (see $BUILD/logs/$t.regression.log)"
        status=1
    fi
done
for t in "${TARGETS[@]}"; do
    corpus="$BUILD/corpus/$t"
    artifacts="$BUILD/artifacts/$t"
    log="$BUILD/logs/$t.log"
    mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
    stamp="$BUILD/logs/$t.stamp"
    touch "$stamp"  # artifacts newer than this are from this run
    flags=(-max_total_time="$TIME" -timeout=20 -rss_limit_mb=2560 -print_final_stats=1
           -artifact_prefix="$artifacts/")
    d=$(dict_of "$t")
    [[ -n "$d" && -f "$SRC/fuzz/$d.dict" ]] && flags+=(-dict="$SRC/fuzz/$d.dict")
    # shellcheck disable=SC2086
    "$BUILD/$t" "${flags[@]}" ${FUZZ_FLAGS:-} "$corpus" "$SRC/fuzz/corpus/$t" >"$log" 2>&1
    rc=$?
    last=$(grep -E '^#[0-9]+' "$log" | tail -1)
    execs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}')
    # -fork=N runs print no final stats; their last status line starts "#EXECS:".
    [[ -z "$execs" ]] && execs=$(sed -nE 's/^#([0-9]+).*/\1/p' <<<"$last")
    cov=$(sed -nE 's/.* cov: ([0-9]+).*/\1/p' <<<"$last")
    ft=$(sed -nE 's/.* ft: ([0-9]+).*/\1/p' <<<"$last")
    corp=$(sed -nE 's/.* corp: ([0-9]+\/[0-9]+[a-zA-Z]*).*/\1/p' <<<"$last")
    result=ok
    found=$(find "$artifacts" -type f -newer "$stamp" 2>/dev/null | wc -l)
    if [[ $rc -eq 0 && $found -gt 0 ]]; then
        result="ok, but $found new artifact(s) in $artifacts (crashes ignored by -fork)"
        status=1
    fi
    if [[ $rc -ne 0 ]]; then
        result="FAILED (exit $rc; see $log and $artifacts)"
        status=1
    fi
    line=$(printf '%-20s execs %-10s cov %-6s ft %-7s corpus %-12s %s' "$t" "${execs:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$result")
    echo "$line"
    summary+=("$line")
done
echo
echo "summary ($TIME s per target, build $BUILD):"
printf '  %s\n' "${summary[@]}"
exit $status
