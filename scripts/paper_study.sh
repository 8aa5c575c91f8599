#!/usr/bin/env bash
# The paper's whole study in one command: the seven scenes (free field, single hull, double hull
# at 0/25/50/75/100 % interlayer water, the part fills in the `modelled` fill reading: README, "The
# interlayer fill") and `undex report` on them. The folders are those scripts/validation_record.sh
# takes as --runs. With --fills it runs instead the double hull in every fill reading (0 and
# 100 %, and 25/50/75 % as modelled, layer_inner, layer_outer and whole_gap: 14 scenes), the
# folders validation_record.sh takes as --fill-runs.
#   scripts/paper_study.sh [resolution factor, default 1 = paper resolution] [output root]
#                          [--no-frames] [--fills]
# Called again on the same root it goes on where it stopped: a scene it finished before is not
# run again (<root>/<scene>.done, written after the run's exit code 0), a scene interrupted after
# its first checkpoint (every 10 min of wall time) resumes from it, any other starts afresh.
# Run times on this 2-vCPU machine: README, "The paper's study".
set -euo pipefail
cd "$(dirname "$0")/.."
res="${1:-1}"
root="${2:-output}"
[[ "$res" =~ ^[0-9]+([.][0-9]+)?$ ]] ||
  { echo "paper_study.sh: the first argument is the resolution factor (1 = the paper's dx), not '$res'" >&2; exit 2; }
frames=()
cases=(free_field single_hull double_hull_0 double_hull_modelled_25 double_hull_modelled_50
  double_hull_modelled_75 double_hull_100)
what="all seven scenes"
for flag in "${@:3}"; do
  case "$flag" in
    --no-frames) frames=(--no-frames) ;;
    --fills)
      cases=(double_hull_0 double_hull_100)
      # whole_gap last: near the charge its fills hold the same water as 100 % (README).
      for r in modelled_ layer_inner_ layer_outer_ ""; do
        for p in 25 50 75; do cases+=("double_hull_$r$p"); done
      done
      what="all ${#cases[@]} fill scenes" ;;
    *) echo "paper_study.sh: unknown option '$flag' (see the script's header)" >&2; exit 2 ;;
  esac
done
B="${UNDEX_BIN:-./build/release/src/app/undex}"
[ -x "$B" ] || { echo "build first: ./scripts/setup.sh" >&2; exit 1; }
unset DISPLAY
start=$(date +%s)
for c in "${cases[@]}"; do
  done_mark="$root/$c.done"
  # A finished scene counts only for this resolution and this case file.
  want="resolution $res, case sha256 $(sha256sum "cases/$c.toml" | cut -d' ' -f1)"
  if [ -f "$done_mark" ] && [ "$(cat "$done_mark")" = "$want" ]; then
    echo "paper_study: $c finished before ($done_mark), not run again"
    continue
  fi
  rm -f "$done_mark"
  t0=$(date +%s)
  rc=0
  if [ -f "$root/$c/checkpoint.h5" ]; then
    "$B" run --resume "$root/$c" "${frames[@]}" || rc=$?
    # 2: the checkpoint does not fit this binary (another undex version or format): afresh.
    [ "$rc" -eq 2 ] && echo "paper_study: $c cannot be resumed (above), run from t = 0"
  fi
  if [ ! -f "$root/$c/checkpoint.h5" ] || [ "$rc" -eq 2 ]; then
    rc=0
    "$B" run "cases/$c.toml" --resolution "$res" --output "$root" --overwrite "${frames[@]}" || rc=$?
  fi
  [ "$rc" -eq 0 ] || exit "$rc"
  echo "$want" > "$done_mark"
  echo "paper_study: $c took $(( $(date +%s) - t0 )) s"
done
folders=()
for c in "${cases[@]}"; do folders+=("$root/$c"); done
"$B" report "${folders[@]}" --output "$root/report"
echo "paper_study: $what and the report in $(( $(date +%s) - start )) s; see $root/report/report.md"
