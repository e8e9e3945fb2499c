#!/usr/bin/env bash
# Benchmark of roombots serve / work on loopback: evaluations per second with 1 and 2 workers
# (1 thread each), believed (--verify 0) and checked (the default, --verify 0.1: every result
# of a new worker until 8 match, then a tenth, run again on a thread of the server), against
# the local thread pool (roombots optimize --threads N) and the server's own local threads
# (serve --local-threads N). Prints figures; asserts nothing. Every line must show the same
# best.
#
#   tests/bench/bench_net.sh [BUILD_DIR] [DURATION_S] [SWARM] [ITERATIONS]
#   e.g. tests/bench/bench_net.sh build 10 6 10
set -euo pipefail
build=${1:-build}
duration=${2:-10}
swarm=${3:-6}
iterations=${4:-10}
roombots="$build/app/roombots"
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# configs/single.xml with the simulated duration asked for
sed "s/duration=\"[0-9.]*\"/duration=\"$duration\"/" "$source_dir/configs/single.xml" >"$tmp/single.xml"
args=("$tmp/single.xml" --set "swarm_size=$swarm" --iterations "$iterations" --seed 3 --json)

# the evaluations and wall time of a JSON result, as "evals/s wall best"
figures() {
    python3 -c 'import json,sys; o=json.load(open(sys.argv[1])); print("%8.1f eval/s  %7.3f s  best %.12g" % (o["evaluations"]/o["wall_time"], o["wall_time"], o["best_objective"]))' "$1"
}

# serve with N workers of 1 thread each (extra serve options after N)
served() {
    local workers=$1
    shift
    # (the server's own CPU time, without the evaluations when they run on workers)
    /usr/bin/time -f "%U %S" -o "$tmp/serve.cpu" \
        "$roombots" serve "${args[@]}" --port 0 "$@" >"$tmp/serve.json" 2>"$tmp/serve.err" &
    local server=$!
    local port=""
    while [ -z "$port" ]; do
        sleep 0.02
        port=$(grep -o 'listening on 127.0.0.1:[0-9]*' "$tmp/serve.err" | cut -d: -f2 || true)
    done
    for ((i = 0; i < workers; ++i)); do
        "$roombots" work "127.0.0.1:$port" --threads 1 >/dev/null 2>&1 &
    done
    wait "$server"
    wait
    local cpu
    cpu=$(python3 -c 'import json,sys; o=json.load(open(sys.argv[1])); u,s=map(float,open(sys.argv[2]).read().split()[-2:]); print("%.2f" % (1000*(u+s)/o["evaluations"]))' "$tmp/serve.json" "$tmp/serve.cpu")
    echo "$(figures "$tmp/serve.json")  server CPU $cpu ms/eval"
}

echo "single.xml, ${duration} s simulated, swarm $swarm, $iterations iterations ($((swarm * iterations)) evaluations)"
"$roombots" optimize "${args[@]}" --threads 1 >"$tmp/o1.json" 2>/dev/null
echo "optimize --threads 1          $(figures "$tmp/o1.json")"
"$roombots" optimize "${args[@]}" --threads 2 >"$tmp/o2.json" 2>/dev/null
echo "optimize --threads 2          $(figures "$tmp/o2.json")"
echo "serve + 1 worker, --verify 0   $(served 1 --verify 0)"
echo "serve + 1 worker (default)    $(served 1)"
echo "serve + 2 workers, --verify 0  $(served 2 --verify 0)"
echo "serve + 2 workers (default)   $(served 2)"
echo "serve --local-threads 1       $(served 0 --local-threads 1)"
echo "serve --local-threads 2       $(served 0 --local-threads 2)"
