#!/usr/bin/env bash
# Sets up and builds betty, then runs the main job: plan Betty's two-stick task (a short stick
# fetches a long stick that fetches the meat), validate the plan and show it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh >/dev/null
domain=domains/tool-use/domain.pddl
problem=problems/tool-use/two-sticks.pddl
plan=build/two-sticks.plan
echo "== betty plan $domain $problem --plan-file $plan"
build/tools/betty plan "$domain" "$problem" --plan-file "$plan"
echo "== the plan"
cat "$plan"
echo "== betty validate $domain $problem $plan"
build/tools/betty validate "$domain" "$problem" "$plan"
