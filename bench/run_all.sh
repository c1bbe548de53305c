#!/usr/bin/env bash
# Every figure of BENCHMARKS.md, one after the other (never two at once), logs into
# /tmp/rlpath-bench-{date}/ (or $1). About half an hour on a quiet 2-core machine. Needs
# PyTorch for the reference (pip install torch); skipped without it.
#
#   bash bench/run_all.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-/tmp/rlpath-bench-$(date +%Y-%m-%d-%H%M)}
mkdir -p "$out"
log() { echo "== $*" >&2; }

{
  date -u +"%Y-%m-%d %H:%M UTC"
  lscpu | grep -E "Model name|^CPU\(s\)"
  echo "AVX-512: $(grep -o 'avx512[a-z_0-9]*' /proc/cpuinfo | sort -u | tr '\n' ' ')"
  uptime
  rustc --version
} > "$out/machine.txt"

log "1. environment steps"
cargo bench -p rlpath-bench --bench env_step 2>&1 | tee "$out/env_step.txt" >/dev/null
log "2. hindsight sampling"
cargo bench -p rlpath-bench --bench her_sample 2>&1 | tee "$out/her_sample.txt" >/dev/null
log "3. network updates vs gemm"
cargo bench -p rlpath-bench --bench sac_update 2>&1 | tee "$out/sac_update.txt" >/dev/null
sed -n '/^Update vs gemm/,$p' "$out/sac_update.txt"
log "3b. single networks"
cargo bench -p rlpath-bench --bench nn_update 2>&1 | tee "$out/nn_update.txt" >/dev/null
log "5. PyTorch reference (right after the Rust updates)"
if python3 -c "import torch" 2>/dev/null; then
  python3 bench/sac_update_torch.py | tee "$out/sac_update_torch.txt"
  python3 bench/sac_update_torch.py --adam fused | tee "$out/sac_update_torch_fused.txt"
else
  echo "PyTorch not installed: pip install torch" | tee "$out/sac_update_torch.txt"
fi
log "4. end to end"
cargo build --release -p rlpath 2>&1 | tail -1
python3 bench/end_to_end.py paper --out "$out/paper" | tee "$out/paper.txt"
python3 bench/end_to_end.py solve --out "$out/solve" | tee "$out/solve.txt"
python3 bench/end_to_end.py compare --fresh --out "$out/compare" | tee "$out/compare.txt"
uptime >> "$out/machine.txt"
log "done: $out"
