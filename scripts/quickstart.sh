#!/usr/bin/env bash
# The main job, from a fresh Debian 12 checkout: set-up, then demos -> VQ tokenizer -> training -> evaluation.
# Usage: scripts/quickstart.sh [key.sub=value ...]   (overrides for configs/quickstart.yaml)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$("$root/scripts/setup.sh" | tail -1)
rynn="$build/apps/rynn"
cd "$root"
start=$(date +%s)
echo "== 1/3 train the action-world model (VLA + world-model mix, both heads);"
echo "   the demos (sim expert) and the VQ image tokenizer are made first when missing"
if [ -d runs/quickstart/checkpoints ]; then
  "$rynn" train configs/quickstart.yaml "$@" --resume
else
  "$rynn" train configs/quickstart.yaml "$@"
fi
echo "== 2/3 evaluate (closed loop, world model, Hz)"
"$rynn" eval runs/quickstart
echo "== 3/3 done in $(( $(date +%s) - start )) s"
echo "report: runs/quickstart/report.md   (plots in runs/quickstart/plots/, videos in runs/quickstart/videos/)"
