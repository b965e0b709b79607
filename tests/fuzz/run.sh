#!/usr/bin/env bash
# tests/fuzz/run.sh [SECONDS] [TARGET...] — builds the fuzz targets (clang-14, ASan + UBSan,
# libFuzzer) in build-fuzz/ and runs each for SECONDS seconds (default 60) on a scratch copy of
# its seed corpus, so the repository is never written to. TARGETs: tris script mesh (default:
# all three, one after the other).
#
# First every committed seed is replayed: one that fails (a fixed bug back) fails the run,
# whoever is to blame. Then the run exits 1 if a fuzzer finds a crash, a hang (10 s), an
# out-of-memory (2 GB), a sanitizer report or a broken promise (see fuzz_common.h) in Gz; each
# reproducer is kept under build-fuzz/artifacts/ and printed with the command that replays it.
#
# Findings inside assimp (the system library, which Gz cannot fix) are printed as warnings and
# do not fail the run unless GZ_FUZZ_STRICT=1: a finding is assimp's when the innermost frame of
# its report that is not libc, libstdc++, the sanitizers or libFuzzer lies in libassimp. So that
# one of them does not end the mesh run early, the mesh fuzzer runs in libFuzzer's fork mode and
# keeps going after crashes and hangs.
#
# Environment: GZ_FUZZ_BUILD (build folder, default build-fuzz), CC / CXX (default clang-14 /
# clang++-14), GZ_FUZZ_JOBS (build parallelism, default nproc), GZ_FUZZ_STRICT.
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

# Who a reproducer's report blames: "gz", "assimp", or "none" when it no longer fails.
blame() {
    local report frame
    report=$(timeout 120 "$1" "${limits[@]}" "$2" 2>&1) && { echo none; return; }
    frame=$(grep -E '^ *#[0-9]+ ' <<<"$report" |
        grep -v -E 'lib(c|m|gcc_s|stdc\+\+)\.so|ld-linux|/libio/|/sysdeps/|/nptl/|in (__interceptor_|__sanitizer|__asan|__ubsan|__lsan|fuzzer::)|in (operator new|operator delete|malloc|calloc|realloc|free|abort|raise)\b|in (mem|str)[a-z]+ ' |
        head -n 1)
    case $frame in
    *libassimp*) echo assimp ;;
    *) echo gz ;;
    esac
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
    if [ "$t" = mesh ]; then
        args+=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
        # assimp 5.2.5 leaks on many of its error paths; Gz's side of mesh import allocates
        # nothing by hand.
        asan+=:detect_leaks=0
    fi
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
    # Fork mode writes its jobs' logs to the working folder: keep them out of the repository.
    status=0
    (cd "$scratch/work-$t" && ASAN_OPTIONS=$asan "$bin" "${args[@]}") >"$log" 2>&1 || status=$?
    { grep -E '^stat::(number_of_executed_units|new_units_added)' "$log" ||
        grep -E '^#[0-9]+: cov' "$log" | tail -n 1; } | sed 's/^/    /' || true
    new=$(comm -13 <(echo "$before") <(ls "$artifacts" | grep "^$t-" || true))
    # In fork mode libFuzzer exits non-zero after any ignored finding: the reproducers decide.
    if [ "$status" -ne 0 ] && [ "$t" != mesh ]; then
        failed=1
        if [ -z "$new" ]; then
            echo "fuzz: $t FAILED (exit $status); last lines of $log:" >&2
            grep -v '^#' "$log" | tail -n 30 >&2
        fi
    fi
    for f in $new; do
        who=$(ASAN_OPTIONS=$asan blame "$bin" "$artifacts/$f")
        if [ "$who" = none ]; then
            echo "fuzz: warning: $t: a finding that does not reproduce: $artifacts/$f" >&2
            continue
        fi
        if [ "$who" = assimp ] && [ -z "${GZ_FUZZ_STRICT:-}" ]; then
            echo "fuzz: warning: $t: a finding inside assimp (not Gz): $artifacts/$f" >&2
            continue
        fi
        failed=1
        echo "fuzz: $t FOUND A BUG (in $who); the report of its replay:" >&2
        ASAN_OPTIONS=$asan timeout 120 "$bin" "${limits[@]}" "$artifacts/$f" 2>&1 |
            grep -v '^INFO:' | tail -n 40 >&2
        echo "fuzz: reproduce with: $bin $artifacts/$f" >&2
    done
done
echo "fuzz: done in $(($(date +%s) - start)) s"
exit $failed
