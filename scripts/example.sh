#!/usr/bin/env bash
# Sets up and builds betty, then runs the main job: plan a geometric Betty scenario (a crow at a
# table takes a short stick, rakes the meat in with it, lets go and takes the meat), with the
# geometry plugin computing every reach, hook and pose against the world file and the motion
# between them; replay it in a physics engine (MuJoCo: the crow's head driven along the plan's
# motions, every body dynamic) and say where each body ended against the plan; validate the plan
# and show it with the world of every step; draw the plan and what physics did (a storyboard and
# a 3-D viewer of each).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh >/dev/null
domain=domains/betty/domain.pddl
problem=problems/betty/one-stick.pddl
world=problems/betty/one-stick.yaml
plan=build/one-stick.plan
world_plan=build/one-stick.world.json
pictures=build/one-stick.pictures
echo "== betty plan $domain $problem --world $world --plan-file $plan --world-plan $world_plan --render $pictures --simulate"
build/tools/betty plan "$domain" "$problem" --world "$world" --plan-file "$plan" \
  --world-plan "$world_plan" --render "$pictures" --stats --simulate
echo "== the plan"
cat "$plan"
echo "== betty validate $domain $problem $plan --world $world"
build/tools/betty validate "$domain" "$problem" "$plan" --world "$world"
echo "== where things are before each step ($world_plan)"
python3 - "$world_plan" <<'PY' 2>/dev/null || echo "(python3 is not installed: see $world_plan)"
import json, sys
plan = json.load(open(sys.argv[1]))
steps = plan["steps"] + [{"action": "(goal reached)", "world": plan["final"]}]
for s in steps:
    g = s["world"]["geometry"]
    head = g["actor"]["pose"]["xyz"]
    print(f'{s["action"]:40s} head {head}')
    for b in g["bodies"]:
        held = f' held by {b["held_by"]}' if b["held_by"] else ""
        print(f'    {b["name"]:12s} at {b["pose"]["xyz"]}{held}')
PY
echo "== the pictures ($pictures)"
echo "the 3-D viewer: open $(pwd)/$pictures/viewer.html in a browser (works offline)"
echo "the storyboard: $(pwd)/$pictures/storyboard.html, or step-01.svg ... final.svg (and .png) there"
echo "what physics did (the replay): $(pwd)/$pictures/simulated/viewer.html and storyboard.html"
