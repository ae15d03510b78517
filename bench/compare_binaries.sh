#!/usr/bin/env bash
# Two forcetrack binaries side by side in one run, alternated
# (docs/benchmarks.md, "Other tools"):
#   bench/compare_binaries.sh OLD_BINARY NEW_BINARY [ROUNDS]
# e.g. build the old one from a worktree of the older commit. Prints, per
# kind of run, each binary's minimum over rounds of its median per run, with
# the spread. Not part of the build or the tests.
set -euo pipefail
old=$1 new=$2 rounds=${3:-5}
log=$(mktemp)
for _ in $(seq "$rounds"); do
  for which in old new; do
    bin=$old; [ "$which" = new ] && bin=$new
    echo "$which-dt5 $("$bin" bench --preset trial-b --ode45 --dt 5 --runs 2000)" >>"$log"
    echo "$which-5001rows $("$bin" bench --preset trial-b --ode45 --runs 300)" >>"$log"
    echo "$which-accurate $("$bin" bench --preset trial-b --runs 300)" >>"$log"
  done
done
python3 - "$log" <<'PY'
import sys
rows = {}
for line in open(sys.argv[1]):
    tag, rest = line.split(" ", 1)
    rows.setdefault(tag, []).append(dict(w.split("=") for w in rest.split() if "=" in w))
for tag in sorted(rows):
    runs = [float(r["per_run_us"]) for r in rows[tag]]
    overheads = [r["overhead"] for r in rows[tag]]
    print(f"{tag}: per run {min(runs):.1f} µs (spread {min(runs):.1f}–{max(runs):.1f}), overhead per round {overheads}")
PY
rm -f "$log"
