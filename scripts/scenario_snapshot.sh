#!/usr/bin/env bash
# Plans every shipped geometric scenario (problems/betty/*.pddl with its .yaml world) and a few
# tools/chain_world chains, and prints one sha256 per output: the plan, the geometric plan (every
# step's world and motion) and every picture (storyboard SVGs and PNGs, the viewer page). Two
# trees whose listings are equal plan, place and draw the same, byte for byte: a refactoring of
# geometry/ or render/ is checked by a listing before and one after.
#
#   scripts/scenario_snapshot.sh [BUILD_DIR] > before.txt   # ... change, rebuild ...
#   scripts/scenario_snapshot.sh [BUILD_DIR] > after.txt && diff before.txt after.txt
#
# Outputs go to BUILD_DIR/snapshot/ (kept for a look at what differs). Exit status: 1 if a
# scenario did not plan as it did (the listing says its exit code).
set -uo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
betty=$build/tools/betty
out=$build/snapshot
rm -rf "$out"
mkdir -p "$out"
domain=domains/betty/domain.pddl
status=0

run() {  # name problem world [extra betty plan options...]
  local name=$1 problem=$2 world=$3
  shift 3
  local dir=$out/$name
  mkdir -p "$dir"
  "$betty" plan "$domain" "$problem" --world "$world" --plan-file "$dir/plan" \
    --world-plan "$dir/world.json" --render "$dir/pictures" --time-limit 120 "$@" \
    >"$dir/stdout" 2>"$dir/stderr"
  local rc=$?
  echo "$name exit $rc"
  case $rc in 0 | 11) ;; *) status=1 ;; esac
  (cd "$dir" && find . -type f ! -name stdout ! -name stderr | LC_ALL=C sort |
    xargs -r sha256sum | sed "s|  \./|  $name/|")
}

for problem in problems/betty/*.pddl; do
  name=$(basename "$problem" .pddl)
  run "$name" "$problem" "${problem%.pddl}.yaml"
done
for k in 4 8; do
  "$build/tools/chain_world" "$k" --out "$out/chain-$k" >/dev/null
  run "chain-world-$k" "$out/chain-$k.pddl" "$out/chain-$k.yaml"
done
exit $status
