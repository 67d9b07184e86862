#!/usr/bin/env bash
# Builds the fuzz targets with clang (ASan + UBSan + libFuzzer) in build-fuzz/ and runs each:
#   tests/fuzz/run.sh [SECONDS]   each target for SECONDS (default 60), printing libFuzzer's lines
#   tests/fuzz/run.sh --smoke     each target for a fixed number of runs from a fixed seed (what
#                                 scripts/test.sh, and so CI, runs): the same inputs every time
# Targets and their seeds: pddl_fuzz on the shipped tool-use task and the shared benchmarks'
# smaller domains, problems and plans (assembled in build-fuzz/corpus, not committed);
# world_fuzz on the shipped world files and tests/fuzz/world-seeds (meshes, OctoMap files, an
# arm), with the schema's keys as a dictionary (tests/fuzz/world.dict), its inputs read as files
# of problems/betty so that their relative paths resolve; octomap_fuzz on OctoMap files
# (tests/fuzz/octomap-seeds). Installs clang and its fuzzer runtime where they are missing.
set -euo pipefail
cd "$(dirname "$0")/../.."
mode=time
seconds=${1:-60}
if [ "${1:-}" = "--smoke" ]; then
  mode=smoke
fi
installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
missing=()
for p in clang libclang-rt-dev; do installed "$p" || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
CXX=clang++ CC=clang cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBETTY_FUZZ=ON \
  -DBETTY_SANITIZE=ON -DBETTY_BUILD_TESTS=OFF -DBETTY_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz --target pddl_fuzz world_fuzz octomap_fuzz
run() {  # target corpus [flags...]
  local target=$1 corpus=$2
  shift 2
  if [ "$mode" = smoke ]; then
    # A fixed number of runs from seed 1, on a copy of the seeds (libFuzzer adds to its corpus).
    local scratch="build-fuzz/smoke-$target"
    rm -rf "$scratch" && mkdir -p "$scratch" && cp "$corpus"/* "$scratch"/
    echo "fuzz smoke: $target, 3000 runs from seed 1"
    "build-fuzz/tests/fuzz/$target" -runs=3000 -seed=1 -timeout=20 -rss_limit_mb=4096 "$@" "$scratch" \
      > "build-fuzz/smoke-$target.log" 2>&1 || { tail -40 "build-fuzz/smoke-$target.log"; exit 1; }
    grep -E "^Done|DONE" "build-fuzz/smoke-$target.log" | tail -1
  else
    "build-fuzz/tests/fuzz/$target" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 "$@" "$corpus"
  fi
}
corpus=build-fuzz/corpus
mkdir -p "$corpus"
cp tests/fuzz/corpus/* "$corpus"/
shared=../shared/benchmarks
for entry in gripper:prob03 blocks:probBLOCKS-6-0 miconic-fulladl:f10-0 psr-middle:p10-s45-n3-l5-f30 \
             elevators-sat08-strips:p03; do
  d=${entry%%:*} p=${entry#*:}
  [ -f "$shared/$d/$p.pddl" ] || continue
  { cat "$shared/$d/domain.pddl"; printf '\0'; cat "$shared/$d/$p.pddl"; printf '\0';
    cat "$shared/plans/$d/$p.lama.plan"; } > "$corpus/$d"
done
run pddl_fuzz "$corpus"
worlds=build-fuzz/world-corpus
mkdir -p "$worlds"
cp problems/betty/*.yaml tests/fuzz/world-seeds/*.yaml "$worlds"/
run world_fuzz "$worlds" -dict=tests/fuzz/world.dict
octomaps=build-fuzz/octomap-corpus
mkdir -p "$octomaps"
cp tests/fuzz/octomap-seeds/* "$octomaps"/
run octomap_fuzz "$octomaps"
