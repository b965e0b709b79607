#!/usr/bin/env bash
# Regenerates bench/results.md and bench/results.png: the micro-benchmarks and the whole-frame
# race against Mesa llvmpipe, in one run on this machine. Takes a few minutes.
#   bench/run.sh            (as root on Debian 12; BUILD=dir to use another build folder,
#                            ROUNDS=n for n rounds of the frame race, default 3)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}

./setup.sh
missing=()
for p in libosmesa6-dev gnuplot-nox python3; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)" >/dev/null

out="$build/bench/results"
mkdir -p "$out"
echo "micro-benchmarks..." >&2
"$build/bin/gz_bench" --benchmark_min_time=0.5 --benchmark_repetitions=5 \
    --benchmark_report_aggregates_only=true --benchmark_filter='-frame/' \
    --benchmark_format=json >"$out/micro.json"

# In rounds, so a slow spell of the machine lands on one round (report.py takes the median).
rounds=${ROUNDS:-3}
echo "whole frames, Gz and llvmpipe side by side, $rounds rounds..." >&2
: >"$out/frames.jsonl"
for round in $(seq "$rounds"); do
    for scene in sphere_8k sphere_500k teapot_gouraud teapot_phong overdraw_4x; do
        # One thread each (LP_NUM_THREADS=1), Gz's one thread against llvmpipe's calling thread
        # alone (LP_NUM_THREADS=0), then all threads on both sides.
        # On a CPU with AVX-512, one thread each at the avx2 level too (both levels reported).
        settings=("1" "1 --llvmpipe-threads 0" "0")
        if grep -qw avx512f /proc/cpuinfo; then settings+=("1 --isa avx2"); fi
        for threads in "${settings[@]}"; do
            # shellcheck disable=SC2086 # a setting is one word or three
            "$build/bin/gz_llvmpipe" "$build/bench/scenes/$scene.scene" --repeat 10 \
                --threads $threads | grep '^{"peer"' >>"$out/frames.jsonl"
        done
    done
done

python3 bench/report.py "$out/micro.json" "$out/frames.jsonl" bench/results.md "$out/frames.dat"
gnuplot -e "data='$out/frames.dat'; out='bench/results.png'" bench/plot.gp
echo "wrote bench/results.md and bench/results.png" >&2
