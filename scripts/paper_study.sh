#!/usr/bin/env bash
# The paper's whole study in one command: the seven scenes (free field, single hull, double hull
# at 0/25/50/75/100 % interlayer water, the part fills in the `modelled` reading: README, "The
# interlayer fill") and `undex report` on them. The folders are those scripts/validation_record.sh
# takes as --runs.
#   scripts/paper_study.sh [resolution factor, default 1 = paper resolution] [output root]
# Run times on this 2-vCPU machine: README, "The paper's study".
set -euo pipefail
cd "$(dirname "$0")/.."
res="${1:-1}"
root="${2:-output}"
B=./build/release/src/app/undex
[ -x "$B" ] || { echo "build first: ./scripts/setup.sh" >&2; exit 1; }
unset DISPLAY
cases=(free_field single_hull double_hull_0 double_hull_modelled_25 double_hull_modelled_50
  double_hull_modelled_75 double_hull_100)
start=$(date +%s)
for c in "${cases[@]}"; do
  t0=$(date +%s)
  "$B" run "cases/$c.toml" --resolution "$res" --output "$root" --overwrite
  echo "paper_study: $c took $(( $(date +%s) - t0 )) s"
done
folders=()
for c in "${cases[@]}"; do folders+=("$root/$c"); done
"$B" report "${folders[@]}" --output "$root/report"
echo "paper_study: all seven scenes and the report in $(( $(date +%s) - start )) s; see $root/report/report.md"
