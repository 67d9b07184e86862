#!/usr/bin/env bash
# k-tool chains from tools/chain_world, end to end: a chain and one with distractors plan, and
# betty plan validates each plan along the worlds it found; a chain too short and one with a caged stick are proved
# unsolvable (exit 11, not a time-out: exit 23); bad generator input is a usage error (exit 36).
# Usage: tool_use_chain_test.sh BETTY CHAIN_WORLD SOURCE_DIR
set -uo pipefail
betty=$1 chain=$2 source=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
domain=$source/domains/betty/domain.pddl
fail() { echo "FAIL: $*"; exit 1; }
expect() {  # expect CODE NAME COMMAND...
  local want=$1 name=$2; shift 2
  "$@" >"$work/$name.out" 2>&1
  local got=$?
  [ "$got" -eq "$want" ] || { cat "$work/$name.out"; fail "$name: exit $got, expected $want"; }
  echo "$name: exit $got as expected"
}
for spec in "3 chain" "3 distractor" "4 too-short" "4 wall"; do
  set -- $spec
  "$chain" "$1" --variant "$2" --out "$work/$2" --quiet || fail "chain_world $spec"
done
for v in chain distractor; do
  expect 0 "plan-$v" "$betty" plan "$domain" "$work/$v.pddl" --world "$work/$v.yaml" \
    --plan-file "$work/$v.plan" --quiet --time-limit 120
  grep -q "plan validated" "$work/plan-$v.out" || fail "plan-$v: no validated plan"
done
# Three sticks: grab, hook, bring, unhook and let go per stick but the last, then the meat.
steps=$(grep -c '^(' "$work/chain.plan")
[ "$steps" -ge 11 ] || fail "a 3-stick chain in $steps steps"
for v in too-short wall; do
  expect 11 "plan-$v" "$betty" plan "$domain" "$work/$v.pddl" --world "$work/$v.yaml" \
    --plan-file "$work/$v.plan" --quiet --time-limit 120
done
expect 36 "k-out-of-range" "$chain" 0 --out "$work/bad" --quiet
expect 36 "unknown-variant" "$chain" 3 --variant nope --out "$work/bad" --quiet
echo "ok"
