#!/usr/bin/env bash
# Benchmark of roombots optimize --mpi on this machine: evaluations per second with N = 1, 2
# and 3 ranks (rank 0 optimizes; with N > 1 ranks 1..N-1 evaluate, 1 thread each), against
# the local thread pool (optimize --threads 1 and 2), all on the same gait problem. The rows
# run round-robin ROUNDS times so that a change in the machine's load hits them alike; each
# row shows the median of its rounds (min..max) from the result's wall time (the optimization,
# without MPI's start-up), the median wall time of the whole command (mpirun included) and its
# CPU time per evaluation (all processes: the evaluations and the overhead around them).
# A second table does the same on a test function, where an evaluation costs microseconds:
# the messaging overhead; a third runs one evaluation: what starting the processes costs (the
# whole command's figures of the first tables include it). Prints figures; asserts nothing.
#
#   tests/bench/bench_mpi.sh [BUILD_DIR] [DURATION_S] [SWARM] [ITERATIONS] [ROUNDS]
#   e.g. tests/bench/bench_mpi.sh build-mpi 2 6 10 3
set -euo pipefail
build=${1:-build}
duration=${2:-2}
swarm=${3:-6}
iterations=${4:-10}
rounds=${5:-3}
roombots="$build/app/roombots"
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
command -v mpirun >/dev/null || { echo "bench_mpi.sh: no mpirun (install openmpi-bin)" >&2; exit 1; }

# Open MPI on a small shared machine: as root if need be, more ranks than cores, shared memory
# only, no binding to cores (other jobs run on them too)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader \
    OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_hwloc_base_binding_policy=none

# configs/quadruped.xml with the simulated duration asked for
sed "s/duration=\"[0-9.]*\"/duration=\"$duration\"/" "$source_dir/configs/quadruped.xml" >"$tmp/quadruped.xml"
gait=("$tmp/quadruped.xml" --set "swarm_size=$swarm" --iterations "$iterations" --seed 3 --json)
function=(--function sphere --dimension 10 --algorithm cmaes --budget 20000 --seed 3 --json)

# the rows: a name and the command after "roombots optimize PROBLEM..."
names=("optimize --threads 1" "optimize --threads 2" "mpirun -n 1 --mpi" "mpirun -n 2 --mpi"
       "mpirun -n 3 --mpi")
row() {  # row INDEX PROBLEM...
    local i=$1
    shift
    case $i in
    0) "$roombots" optimize "$@" --threads 1 ;;
    1) "$roombots" optimize "$@" --threads 2 ;;
    2) mpirun --oversubscribe -n 1 "$roombots" optimize "$@" --mpi ;;
    3) mpirun --oversubscribe -n 2 "$roombots" optimize "$@" --mpi ;;
    4) mpirun --oversubscribe -n 3 "$roombots" optimize "$@" --mpi ;;
    esac
}

# every row ROUNDS times, round-robin; then one line per row
table() {  # table LABEL PROBLEM...
    local label=$1
    shift
    for ((r = 0; r < rounds; ++r)); do
        for i in "${!names[@]}"; do
            # wall and CPU time of the whole command (mpirun's include its ranks')
            TIME_ROW=$i /usr/bin/time -f "%e %U %S" -o "$tmp/$label.$i.$r.time" \
                bash -c "$(declare -f row); roombots='$roombots'; row \$TIME_ROW \"\$@\"" row "$@" \
                >"$tmp/$label.$i.$r.json" 2>"$tmp/$label.$i.$r.err"
        done
    done
    for i in "${!names[@]}"; do
        python3 - "$tmp" "$label" "$i" "$rounds" "${names[$i]}" <<'EOF'
import json, statistics, sys
tmp, label, i, rounds, name = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5]
rates, totals, cpu, best = [], [], [], set()
for r in range(rounds):
    o = json.load(open(f"{tmp}/{label}.{i}.{r}.json"))
    rates.append(o["evaluations"] / o["wall_time"])
    wall, user, system = map(float, open(f"{tmp}/{label}.{i}.{r}.time").read().split()[-3:])
    totals.append(wall)
    cpu.append(1000 * (user + system) / o["evaluations"])
    best.add(o["best_objective"])
    evaluations = o["evaluations"]
print("%-22s %9.1f eval/s (%.1f..%.1f)  whole command %5.2f s, CPU %.3f ms/eval  "
      "%d evaluations  best %s" % (
    name, statistics.median(rates), min(rates), max(rates), statistics.median(totals),
    statistics.median(cpu), evaluations, " ".join("%.12g" % b for b in sorted(best))))
EOF
    done
}

echo "quadruped.xml, ${duration} s simulated, swarm $swarm, $iterations iterations," \
    "$rounds rounds, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
table gait "${gait[@]}"
echo
echo "sphere 10-D, CMA-ES, 20000 evaluations (messaging overhead), $rounds rounds"
table function "${function[@]}"
echo
echo "start-up and shut-down alone: one evaluation of sphere, $rounds rounds"
table startup --function sphere --dimension 10 --algorithm random --budget 1 --json
