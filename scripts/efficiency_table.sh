#!/usr/bin/env bash
# Table (6) of docs/RESULTS.md, in the layout of the paper's efficiency table (Tab. ab_eff): action frequency
# in Hz of the small-tier model for discrete and continuous actions, with and without chunking, wrist camera and
# a history frame, at chunk sizes 5 and 10. Every figure is one `rynn bench infer` call (random weights: speed
# does not depend on them) on configs/small/spatial_continuous.yaml with overrides.
# Usage: scripts/efficiency_table.sh [--threads N] [--reps R] [--rynn PATH]   (defaults: 1 thread, 5 reps)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
rynn="$root/build/apps/rynn"
threads=1
reps=5
while [ $# -gt 0 ]; do
  case "$1" in
    --threads) threads=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --rynn) rynn=$2; shift 2 ;;
    -h|--help) sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "efficiency_table.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ -x "$rynn" ] || { echo "efficiency_table.sh: no rynn at $rynn (run scripts/setup.sh, or give --rynn)" >&2; exit 1; }
config="$root/configs/small/spatial_continuous.yaml"
vocab=1902  # the rows of the configs/small/ runs' embedding table (their tokenizers make the vocabulary)

# bench K WRIST HISTORY -> prints the JSON line of rynn bench infer
bench() {
  "$rynn" bench infer --config "$config" model.vocab=$vocab sequence.chunk="$1" sequence.wrist="$2" \
    sequence.history="$3" --threads "$threads" --reps "$reps"
}
field() { echo "$1" | grep -o "\"$2\":[0-9.e+-]*" | cut -d: -f2; }
hz() { printf '%.2f' "$1"; }

echo "| index | action type | action chunking | wrist camera | history length | Hz, K = 5 | Hz, K = 10 |"
echo "|---|---|---|---|---|---|---|"
i=0
declare -A cont seq  # "wrist history" -> "Hz at K 5 | Hz at K 10"
settings=("false 1" "false 2" "true 2")
# Discrete rows: without chunking one action per inference (K = 1); with chunking all K blocks in parallel
# under the action mask (KV cache), as the paper's model decodes them.
for setting in "${settings[@]}"; do
  read -r wrist hist <<< "$setting"
  one=$(bench 1 "$wrist" "$hist")
  k5=$(bench 5 "$wrist" "$hist")
  k10=$(bench 10 "$wrist" "$hist")
  w=$([ "$wrist" = true ] && echo yes || echo no)
  i=$((i + 1)); echo "| $i | discrete | no | $w | $((hist - 1)) | $(hz "$(field "$one" discrete_parallel_hz)") | $(hz "$(field "$one" discrete_parallel_hz)") |"
  i=$((i + 1)); echo "| $i | discrete | yes | $w | $((hist - 1)) | $(hz "$(field "$k5" discrete_parallel_hz)") | $(hz "$(field "$k10" discrete_parallel_hz)") |"
  cont[$setting]="$(hz "$(field "$k5" continuous_hz)") | $(hz "$(field "$k10" continuous_hz)")"
  seq[$setting]="$(hz "$(field "$k5" discrete_block_by_block_hz)") | $(hz "$(field "$k10" discrete_block_by_block_hz)")"
done
for setting in "${settings[@]}"; do
  read -r wrist hist <<< "$setting"
  w=$([ "$wrist" = true ] && echo yes || echo no)
  i=$((i + 1)); echo "| $i | continuous | yes | $w | $((hist - 1)) | ${cont[$setting]} |"
done
echo
echo "Discrete chunks decoded block by block instead (causal decoding of the same K blocks), Hz at K = 5 | 10:"
for setting in "${settings[@]}"; do
  read -r wrist hist <<< "$setting"
  echo "- wrist $wrist, history $((hist - 1)): ${seq[$setting]}"
done
echo
echo "rynn bench infer, $threads thread(s), median of $reps; $(date -u +%Y-%m-%d)"
