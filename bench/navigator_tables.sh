#!/usr/bin/env bash
# The bundled navigator's benchmark tables and figures (policies/navigator/benchmark-*.md,
# policies/navigator/figures/), made again with the commands they name:
#
#     cargo build --release -p rlpath
#     bash bench/navigator_tables.sh [POLICY_DIR]      # default: policies/navigator
#     ONLY=movers bash bench/navigator_tables.sh policies/navigator-movers
#
# Each table is a zero-shot benchmark on maps the policy never trained on (the families'
# test splits, the paper's maps with random pairs, MovingAI scenario rows, the families
# with movers, and `--subgoals sensed`), beside the classical planners on the same
# episodes. Outcomes are seeded and do not depend on the machine's load; the policy's rows
# are the same bit for bit on one instruction set (README, "Training runs"), so the
# header names the processor. About 2 minutes on the 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/.."
POLICY=${1:-policies/navigator}
RLPATH=${RLPATH:-target/release/rlpath}
M=../shared/benchmarks/movingai
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$POLICY/figures"

CPU=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
SIMD=$(grep -qw avx512f /proc/cpuinfo && echo "AVX-512" || (grep -qw avx2 /proc/cpuinfo && echo "AVX2, no AVX-512" || echo "no AVX2"))
DIRTY=$(git diff --quiet HEAD -- crates Cargo.toml Cargo.lock || echo " and uncommitted changes to the code")
MADE="Made on $(date -u +%F) with commit $(git rev-parse --short HEAD)$DIRTY on a $(nproc)-core $CPU ($SIMD)."
SPL_NOTE="SPL (Anderson et al. 2018) and path / optimal: each method's path up to where it enters the goal region, over the exact optimum to the region (a stepped method's last step counted to the region's edge, as a planner's polyline is cut there)."

# table FILE TITLE OUT_DIR COMMAND...: runs the benchmark into OUT_DIR and writes FILE.
table() {
    local file=$1 title=$2 out=$3
    shift 3
    "$RLPATH" benchmark "$@" --policy "$POLICY" --quiet --out "$out" >/dev/null
    {
        echo "# $title"
        echo
        echo '```sh'
        echo "rlpath benchmark $*"
        echo '```'
        echo
        echo "$MADE $SPL_NOTE"
        echo
        cat "$out/table.md"
    } >"$file"
    echo "wrote $file"
}

# figures OUT_DIR PREFIX [NAMES...]: the benchmark's figures into the policy's figures/
# (by default its four: success and SPL by group, success by length, example paths).
figures() {
    local out=$1 prefix=$2
    shift 2
    local names=("$@")
    [ ${#names[@]} -gt 0 ] || names=(success_by_group spl_by_group success_by_length example_paths)
    for f in "${names[@]}"; do
        cp "$out/$f.png" "$POLICY/figures/$prefix-$f.png"
    done
}

if [ "${ONLY:-}" != movers ]; then
table "$POLICY/benchmark-families.md" "The five families' test splits, 200 maps each" "$TMP/families" \
    --suite sparse --suite clutter --suite rooms --suite maze --suite doors --count 200 \
    --subgoals none,exact,astar --shield also --planners exact,astar,apf
figures "$TMP/families" families

table "$POLICY/benchmark-paper-maps.md" "The paper's maps: their own pair, then 99 random pairs at least 5 apart" "$TMP/paper" \
    --suite maps/map1.toml --suite maps/map2.toml --count 100 \
    --subgoals none,exact,astar --shield also --planners exact,apf

if [ -d "$M" ]; then
    SCEN=()
    for s in empty-32-32 random-32-32-10 random-32-32-20 room-32-32-4 maze-32-32-4 den312d; do
        SCEN+=(--suite "$M/$s-random-1.scen")
    done
    table "$POLICY/benchmark-movingai.md" "MovingAI maps, 100 rows drawn from each scenario file" "$TMP/movingai" \
        "${SCEN[@]}" --limit 100 --subgoals none,exact,astar --shield also --planners exact,apf
    figures "$TMP/movingai" movingai
    table "$TMP/sensed-movingai.md" "MovingAI maps, 100 rows of each file" "$TMP/sensed-movingai" \
        "${SCEN[@]}" --limit 100 --subgoals none,sensed --shield also --planners none
    figures "$TMP/sensed-movingai" sensed-movingai success_by_group example_paths
else
    echo "no $M: the MovingAI tables are not made" >&2
fi

table "$TMP/sensed-families.md" "The five families' test splits, 200 maps each" "$TMP/sensed-families" \
    --suite sparse --suite clutter --suite rooms --suite maze --suite doors --count 200 \
    --subgoals sensed --shield also --planners none
figures "$TMP/sensed-families" sensed-families success_by_group example_paths
{
    echo '# The bundled navigator on maps it is not given: `--subgoals sensed`'
    echo
    echo "The policy with carrots on an A* path through what its own range scans have shown so far"
    echo "(a 360-ray scan every step into an occupancy grid of 0.1, unseen space taken as free,"
    echo "planned again when a scan closes the way; BENCHMARKS.md, \"The navigator on maps it is not"
    echo "given\")."
    for f in "$TMP/sensed-families.md" "$TMP/sensed-movingai.md"; do
        [ -f "$f" ] || continue
        echo
        sed '1s/^# /## /' "$f"
    done
} >"$POLICY/benchmark-sensed.md"
echo "wrote $POLICY/benchmark-sensed.md"
fi

{
    echo "# Among movers: the families' test splits at four mover speeds"
    echo
    echo '```sh'
    echo "python3 bench/movers.py --policy $POLICY"
    echo '```'
    echo
    echo "40 maps of each family at each speed, folded over the five families. $MADE $SPL_NOTE"
    echo
    python3 bench/movers.py --rlpath "$RLPATH" --policy "$POLICY" --out "$TMP/movers"
} >"$POLICY/benchmark-movers.md"
# Beside the other tables' figures they are named movers-*; a movers-only policy
# (ONLY=movers) has no others, and its README names them bare.
PREFIX=movers-
[ "${ONLY:-}" = movers ] && PREFIX=
for f in metrics_by_speed success_by_group; do
    cp "$TMP/movers/$f.png" "$POLICY/figures/$PREFIX$f.png"
done
echo "wrote $POLICY/benchmark-movers.md"
