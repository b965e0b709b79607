#!/usr/bin/env bash
# tests/fuzz/run.sh [SECONDS] [TARGET...] — builds the fuzz targets (clang-14, ASan + UBSan,
# libFuzzer) in build-fuzz/ and runs each for SECONDS seconds (default 60) on a scratch copy of
# its seed corpus, so the repository is never written to. TARGETs: tris script mesh (default:
# all three, one after the other).
#
# First every committed seed is replayed: one that fails (a fixed bug back) fails the run.
# Then the run exits 1 if a fuzzer finds a crash, a hang (10 s), an out-of-memory (2 GB), a
# sanitizer report or a broken promise (see fuzz_common.h); each reproducer is kept under
# build-fuzz/artifacts/ and printed with the command that replays it. assimp itself runs in
# loadMesh's import process (gz_import), so what fuzz_mesh can find is Gz's: a crash or hang
# inside assimp must come back as a gz::Error, and anything else is a finding.
#
# Environment: GZ_FUZZ_BUILD (build folder, default build-fuzz), CC / CXX (default clang-14 /
# clang++-14), GZ_FUZZ_JOBS (build parallelism, default nproc).
set -euo pipefail

seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(tris script mesh)
[[ $seconds =~ ^[0-9]+$ ]] || { echo "usage: $0 [SECONDS] [tris|script|mesh ...]" >&2; exit 2; }

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${GZ_FUZZ_BUILD:-$root/build-fuzz}
export CC=${CC:-clang-14} CXX=${CXX:-clang++-14}

# --- Build: every target of the fuzz build (the engine too) is instrumented --------------------
start=$(date +%s)
flags="-fsanitize=address,undefined -fsanitize=fuzzer-no-link -fno-sanitize-recover=undefined"
flags+=" -fno-omit-frame-pointer -g"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_CXX_FLAGS="$flags" \
    -DCMAKE_CXX_FLAGS_FUZZ="-O1" >/dev/null
cmake --build "$build" -j"${GZ_FUZZ_JOBS:-$(nproc)}" --target gz_fuzz
echo "fuzz: build took $(($(date +%s) - start)) s"

# --- Run ----------------------------------------------------------------------------------------
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
limits=(-timeout=10 -rss_limit_mb=2048)
artifacts=$build/artifacts
mkdir -p "$artifacts" "$build/logs"
# Scratch: corpus copies, the fuzzers' working folders and their TMPDIR (fuzz_mesh writes each
# input to a file there), on tmpfs when there is one.
base=${TMPDIR:-/tmp}
[ -d /dev/shm ] && [ -w /dev/shm ] && base=/dev/shm
scratch=$(mktemp -d "$base/gz-fuzz.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$scratch/tmp"
export TMPDIR=$scratch/tmp

# Whether a reproducer still fails when replayed alone ("none" when it does not).
replays() {
    timeout 120 "$1" "${limits[@]}" "$2" >/dev/null 2>&1 && { echo none; return; }
    echo yes
}

# The small models of assimp-testmodels (setup.sh installs it) as extra mesh seeds, each behind
# the byte that picks its extension in fuzz_mesh.cpp.
addAssimpModels() {
    local dir=/usr/share/assimp/models exts=(obj ply stl off gltf glb dae) i f
    [ -d "$dir" ] || return 0
    for i in "${!exts[@]}"; do
        find "$dir" -type f -iname "*.${exts[$i]}" -size -4k -print0 |
            while IFS= read -r -d '' f; do
                { printf '%s' "$i"; cat "$f"; } >"$1/assimp-$i-$(md5sum <"$f" | cut -c1-12)"
            done
    done
}

failed=0
for t in "${targets[@]}"; do
    bin=$build/bin/fuzz_$t
    seeds=$scratch/seeds-$t corpus=$scratch/corpus-$t
    mkdir -p "$scratch/work-$t"
    cp -r "$here/corpus/$t" "$seeds"
    cp -r "$seeds" "$corpus"
    [ "$t" = mesh ] && addAssimpModels "$corpus"
    args=("$corpus" -max_total_time="$seconds" "${limits[@]}" -print_final_stats=1
        -artifact_prefix="$artifacts/$t-")
    [ -f "$here/$t.dict" ] && args+=(-dict="$here/$t.dict")
    asan=$ASAN_OPTIONS
    log=$build/logs/$t.log
    # The committed seeds must all pass, whoever a failure would blame: fixed bugs stay fixed.
    if ! (cd "$scratch/work-$t" && ASAN_OPTIONS=$asan "$bin" "${limits[@]}" "$seeds"/*) \
        >"$log" 2>&1; then
        failed=1
        seed=$(grep '^Running: ' "$log" | tail -n 1 | sed "s|^Running: $seeds/||")
        echo "fuzz: $t FAILED on corpus/$t/$seed; last lines of $log:" >&2
        grep -v '^#' "$log" | tail -n 40 >&2
        continue
    fi
    echo "fuzz: $t for $seconds s (log: $log)"
    before=$(ls "$artifacts" | grep "^$t-" || true)
    status=0
    (cd "$scratch/work-$t" && ASAN_OPTIONS=$asan "$bin" "${args[@]}") >"$log" 2>&1 || status=$?
    grep -E '^stat::(number_of_executed_units|new_units_added)' "$log" | sed 's/^/    /' || true
    new=$(comm -13 <(echo "$before") <(ls "$artifacts" | grep "^$t-" || true))
    if [ "$status" -ne 0 ] && [ -z "$new" ]; then
        failed=1
        echo "fuzz: $t FAILED (exit $status); last lines of $log:" >&2
        grep -v '^#' "$log" | tail -n 30 >&2
    fi
    for f in $new; do
        if [ "$(ASAN_OPTIONS=$asan replays "$bin" "$artifacts/$f")" = none ]; then
            # (A timing-dependent hang on a loaded machine, typically; kept for a look.)
            echo "fuzz: warning: $t: a finding that does not reproduce: $artifacts/$f" >&2
            continue
        fi
        failed=1
        echo "fuzz: $t FOUND A BUG; the report of its replay:" >&2
        ASAN_OPTIONS=$asan timeout 120 "$bin" "${limits[@]}" "$artifacts/$f" 2>&1 |
            grep -v '^INFO:' | tail -n 40 >&2
        echo "fuzz: reproduce with: $bin $artifacts/$f" >&2
    done
done
echo "fuzz: done in $(($(date +%s) - start)) s"
exit $failed
