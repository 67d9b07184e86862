#!/usr/bin/env bash
# Sets up and builds betty, then runs the main job on the shipped crow scenario (Betty's
# two-stick task): ground the task and validate the seven-step plan.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh >/dev/null
domain=domains/tool-use/domain.pddl
problem=problems/tool-use/two-sticks.pddl
echo "== betty ground $domain $problem"
build/tools/betty ground "$domain" "$problem"
echo "== betty validate $domain $problem problems/tool-use/two-sticks.plan"
cat problems/tool-use/two-sticks.plan
build/tools/betty validate "$domain" "$problem" problems/tool-use/two-sticks.plan
