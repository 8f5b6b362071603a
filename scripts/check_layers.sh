#!/usr/bin/env bash
# Fails when a folder includes a header from a folder it may not use (DESIGN.md dependency table).
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$root"
declare -A allowed=(
  [core]="core"
  [nn]="core nn"
  [tokenizers]="core nn tokenizers"
  [data]="core tokenizers data"
  [sim]="core sim"
  [train]="core nn tokenizers data sim train"
  [eval]="core nn tokenizers data sim eval"
)
bad=0
for dir in "${!allowed[@]}"; do
  [ -d "$dir" ] || continue
  while IFS= read -r line; do
    file=${line%%:*}
    inc=$(echo "$line" | sed -E 's/.*#include "([a-z_]+)\/.*/\1/')
    ok=0
    for a in ${allowed[$dir]}; do [ "$inc" = "$a" ] && ok=1; done
    case "$inc" in core|nn|tokenizers|data|sim|train|eval|apps) ;; *) ok=1 ;; esac
    if [ $ok = 0 ]; then echo "layering: $file includes $inc/ but $dir/ may only use: ${allowed[$dir]}"; bad=1; fi
  done < <(grep -rHE '^#include "[a-z_]+/' "$dir" --include='*.h' --include='*.cpp' || true)
done
exit $bad
