#!/usr/bin/env bash
# The validation record, tests/validation/REPORT.md and its figures, in one command from run
# folders (nothing here runs the scenes; scripts/paper_study.sh and `undex study damage` do):
#   scripts/validation_record.sh --runs DIR [--fill-runs DIR] [--damage DIR] [--study DIR]
#                                [--axisymmetric DIR] [--ctest-log FILE]
#   scripts/validation_record.sh --update [--runs DIR] [--fill-runs DIR] [--axisymmetric DIR]
#                                [--ctest-log FILE]
#   scripts/validation_record.sh --axisymmetric DIR [--ctest-log FILE]   (update mode too)
#     --runs       output root of the paper-resolution runs: free_field, single_hull,
#                  double_hull_0, double_hull_modelled_{25,50,75}, double_hull_100 (the fill of
#                  the record: README, "The interlayer fill"); missing ones are "not run"
#     --fill-runs  output root of runs of every fill reading (double_hull_{25,50,75},
#                  double_hull_{modelled,layer_inner,layer_outer}_{25,50,75}, _0, _100), any dx
#     --damage     folder of `undex study damage` (damage.md, damage_*.png)
#     --study      folder of `undex study speed-accuracy` and `undex study stability`
#     --axisymmetric  folder of `undex study axisymmetric` (the r–z spherical charges and the
#                  Taylor bar: axisymmetric.md, axisymmetric_*.png)
#     --ctest-log  a ctest output (e.g. .ci/run's or scripts/test.sh's) to read the verification
#                  tests' table from, instead of running them here
# The verification tests' table comes from running build/release's `ctest -L verification`
# unless --ctest-log gives their results.
# Update mode (--update, or no --runs): the existing record is kept but for the sections given
# here (with --runs the paper's scenes and their figures, with --fill-runs the fill readings,
# with --axisymmetric the r–z section,
# with --ctest-log the verification tests; reasons.md always), which are replaced, and a line
# under its header says which sections were regenerated when, from which commit.
# tests/validation/reasons.md, the measured reasons for the differences, is kept by hand and
# copied in as it is.
set -euo pipefail
runs="" fills="" damage="" study="" axi="" ctest_log="" update=""
[ "${1:-}" = "--update" ] && { update=1; shift; }
while [ $# -gt 1 ]; do
  # Absolute paths: the script works from the repository root.
  case "$1" in
    --runs) runs="$(realpath -m "$2")"; shift 2 ;;
    --fill-runs) fills="$(realpath -m "$2")"; shift 2 ;;
    --damage) damage="$(realpath -m "$2")"; shift 2 ;;
    --study) study="$(realpath -m "$2")"; shift 2 ;;
    --axisymmetric) axi="$(realpath -m "$2")"; shift 2 ;;
    --ctest-log) ctest_log="$(realpath -m "$2")"; shift 2 ;;
    *) break ;;
  esac
done
[ $# -eq 0 ] || { echo "validation_record.sh: unknown argument '$1' (see the script's header)" >&2; exit 2; }
[ -n "$runs" ] || [ -n "$axi" ] || [ -n "$fills" ] ||
  { echo "validation_record.sh: --runs DIR (or, to update the record, --fill-runs or --axisymmetric DIR) is needed" >&2; exit 2; }
[ -n "$runs" ] || update=1
[ -z "$axi" ] || [ -f "$axi/axisymmetric.md" ] ||
  { echo "validation_record.sh: no axisymmetric.md in $axi (run \`undex study axisymmetric\`)" >&2; exit 1; }
[ -z "$ctest_log" ] || [ -f "$ctest_log" ] ||
  { echo "validation_record.sh: no ctest log $ctest_log" >&2; exit 1; }
cd "$(dirname "$0")/.."
B=./build/release/src/app/undex
[ -x "$B" ] || { echo "build first: ./scripts/setup.sh" >&2; exit 1; }
unset DISPLAY
dest=tests/validation
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/figures"

# Markdown section `## title` of a file, up to the next `## `; says so when there is none.
section() {
  local text
  text="$(awk -v t="## $2" '$0 == t {on = 1; print; next} on && /^## / {exit} on {print}' "$1")"
  if [ -n "$text" ]; then printf '%s\n\n' "$text"; else printf '## %s\n\n(not in %s)\n\n' "$2" "$1"; fi
}

# The r–z section from `undex study axisymmetric`, its charts copied into the record's figures.
axisymmetric_section() {
  sed 's/](axisymmetric_/](figures\/axisymmetric_/' "$axi/axisymmetric.md"
  echo
  for f in "$axi"/axisymmetric_*.png; do [ -f "$f" ] && cp "$f" "$work/figures/"; done
}

# The verification tests' table: from --ctest-log, or by running them.
verification_section() {
  echo "## The verification tests"
  echo
  if [ -n "$ctest_log" ]; then
    echo "From the ctest log \`$(basename "$ctest_log")\` (tests/verification: each compares with an"
  else
    echo "\`ctest -L verification\` in build/release (tests/verification: each compares with an"
  fi
  echo "exact solution, a published result or a conservation law; tolerances are justified"
  echo "in the tests' comments):"
  echo
  echo "| test | result | time [s] |"
  echo "|---|---|---|"
  if [ -n "$ctest_log" ]; then
    # The lines of the tests build/release labels `verification` (listed, not run).
    (cd build/release && ctest -N -L verification) | sed -n 's/^ *Test *#[0-9]*: *//p' > "$work/names"
    grep -F -f "$work/names" "$ctest_log" | grep -E ' Test +#[0-9]+: '
  else
    (cd build/release && ctest -L verification -j "$(nproc)" 2>&1 || true)
  fi |
    sed -n 's/^ *[0-9]*\/[0-9]* Test *#[0-9]*: \([^ ]*\) \.*\** *\([A-Za-z* ]*[A-Za-z]\).* \([0-9.]*\) sec$/| \1 | \2 | \3 |/p' |
    sort -u
  echo
}

# The paper's scenes at the paper's resolution, from --runs; their figures copied into the
# record's figures.
paper_cases=(free_field single_hull double_hull_0 double_hull_modelled_25 double_hull_modelled_50
  double_hull_modelled_75 double_hull_100)
paper_section() {
  local folders=() c f s
  for c in "${paper_cases[@]}"; do folders+=("$runs/$c"); done
  "$B" report "${folders[@]}" --output "$work/paper" > /dev/null
  for f in "$work"/paper/report_*.png; do [ -f "$f" ] && cp "$f" "$work/figures/"; done
  echo "## The paper's scenes at the paper's resolution"
  echo
  echo "Cases: ${paper_cases[*]} (the partly filled double hulls in the \`modelled\` fill reading)."
  echo "Values at t = 1.6 ms; lengths over the charge radius R."
  echo
  for s in "Runs" "Our values next to the paper's" "The paper's orderings between cases" \
    "Free field (paper §2.2, Fig. 3)"; do
    section "$work/paper/report.md" "$s" | sed '1s/^## /### /'
  done
  echo "### Figures"
  echo
  for f in "$work"/figures/report_*.png; do
    [ -f "$f" ] && echo "![$(basename "$f" .png)](figures/$(basename "$f"))"
  done
  echo
}

# The fill readings' section: `undex report` on every double_hull_* folder under --fill-runs.
fill_section() {
  local ffolders=() d
  for d in "$fills"/double_hull_*; do [ -d "$d" ] && ffolders+=("$d"); done
  [ "${#ffolders[@]}" -gt 0 ] || { echo "validation_record.sh: no double_hull_* runs in $fills" >&2; exit 1; }
  "$B" report "${ffolders[@]}" --output "$work/fills" > /dev/null
  echo "## The interlayer fill readings"
  echo
  echo "Every fill reading, run from \`$fills\` (dx in the runs table)."
  echo
  local t
  # The single hull's rows are the paper section's (no single hull among these runs).
  for t in "Runs" "Our values next to the paper's" "The paper's orderings between cases"; do
    section "$work/fills/report.md" "$t" | sed '1s/^## /### /' | grep -v -e '^| single' -e 'single = —'
  done
}

if [ -n "$update" ]; then
  # Update mode: replace the given sections of the existing record.
  [ -f "$dest/REPORT.md" ] || { echo "validation_record.sh: no $dest/REPORT.md to update" >&2; exit 1; }
  new="$work/REPORT.md"
  cp "$dest/REPORT.md" "$new"
  replace_section() {  # title (without "## "), file with the new section; else before $3
    awk -v t="## $1" -v f="$2" -v before="## $3" '
      function emit() { while ((getline line < f) > 0) print line; done = 1 }
      $0 == t { emit(); skip = 1; next }
      skip && /^## / { skip = 0 }
      skip { next }
      !done && $0 == before { emit() }
      { print }
      END { if (!done) emit() }' "$new" > "$new.tmp" && mv "$new.tmp" "$new"
  }
  updated=()
  if [ -n "$runs" ]; then
    paper_section > "$work/paper.md"
    replace_section "The paper's scenes at the paper's resolution" "$work/paper.md" \
      "The interlayer fill readings"
    updated+=("the paper's scenes (runs in $runs)")
  fi
  if [ -n "$fills" ]; then
    fill_section > "$work/fills.md"
    replace_section "The interlayer fill readings" "$work/fills.md" \
      "Damage against failure model, method and dx (\`undex study damage\`)"
    updated+=("the fill readings (runs in $fills)")
  fi
  if [ -n "$axi" ]; then
    axi_title="$(head -1 "$axi/axisymmetric.md" | sed 's/^## //')"
    axisymmetric_section > "$work/axi.md"
    replace_section "$axi_title" "$work/axi.md" "The verification tests"
    updated+=("r–z verification")
  fi
  if [ -n "$ctest_log" ]; then
    verification_section > "$work/verif.md"
    replace_section "The verification tests" "$work/verif.md" "Why ours differ, measured"
    updated+=("the verification tests")
  fi
  # reasons.md, kept by hand, is copied in as it is now.
  if [ -f "$dest/reasons.md" ]; then
    replace_section "Why ours differ, measured" "$dest/reasons.md" ""
    updated+=("reasons.md")
  fi
  note="Updated by \`scripts/validation_record.sh\` on $(date -u +%Y-%m-%d) from commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown): $(IFS=,; echo "${updated[*]}" | sed 's/,/, /g')."
  # Newest first, the earlier updates' lines kept.
  awk -v n="$note" 'NR == 1 { print; print ""; print n; next } { print }' "$new" > "$new.tmp" && mv "$new.tmp" "$new"
  [ -z "$axi" ] || rm -f "$dest"/figures/axisymmetric_*.png
  [ -z "$runs" ] || rm -f "$dest"/figures/report_*.png
  for f in "$work"/figures/*.png; do [ -f "$f" ] && cp "$f" "$dest/figures/"; done
  mv "$new" "$dest/REPORT.md"
  echo "validation_record.sh: updated $dest/REPORT.md (${updated[*]})"
  exit 0
fi

{
  echo "# Validation record"
  echo
  echo "Regenerated by \`scripts/validation_record.sh\` on $(date -u +%Y-%m-%d) from commit"
  echo "$(git rev-parse --short HEAD 2>/dev/null || echo unknown) on $(nproc) CPU(s); the runs"
  echo "were made beforehand (README, \"The paper's study\"). Every number below is read from"
  echo "the run folders; the reasons for the differences (reasons.md) are the measured ones."
  echo
  paper_section
  [ -z "$fills" ] || fill_section
  if [ -n "$damage" ] && [ -f "$damage/damage.md" ]; then
    echo "## Damage against failure model, method and dx (\`undex study damage\`)"
    echo
    sed '1d; s/^## /### /' "$damage/damage.md"
    for f in single_hull_K single_hull_lost double_hull_100_N_A double_hull_100_N_B \
      double_hull_100_K; do
      if [ -f "$damage/damage_$f.png" ]; then
        cp "$damage/damage_$f.png" "$work/figures/"
        echo "![damage_$f](figures/damage_$f.png)"
      fi
    done
    echo
  fi
  if [ -n "$study" ]; then
    echo "## Speed against accuracy, and stability (\`undex study\`)"
    echo
    for f in speed_accuracy_free_field_2d speed_accuracy_cj_water stability_shell_error \
      stability_tension; do
      if [ -f "$study/$f.png" ]; then
        cp "$study/$f.png" "$work/figures/"
        echo "![$f](figures/$f.png)"
      fi
    done
    echo
  fi
  [ -z "$axi" ] || axisymmetric_section
  verification_section
  if [ -f "$dest/reasons.md" ]; then cat "$dest/reasons.md"; else echo "(no $dest/reasons.md)"; fi
} > "$work/REPORT.md"

# Replace the old record only now that the new one is complete.
mkdir -p "$dest/figures"
rm -f "$dest"/figures/*.png
for f in "$work"/figures/*.png; do [ -f "$f" ] && cp "$f" "$dest/figures/"; done
mv "$work/REPORT.md" "$dest/REPORT.md"
echo "validation_record.sh: wrote $dest/REPORT.md and $(ls "$dest"/figures | wc -l) figures"
