#!/usr/bin/env bash
# Installs the Debian packages betty needs (only those missing), then configures and builds it
# in build/ (Release). Safe to run again: it only does what is left to do.
set -euo pipefail
cd "$(dirname "$0")/.."

# liburdfdom-dev: URDF robot descriptions (geometry/arm.h, with console_bridge and TinyXML);
# libjs-three: three.js, inlined into the 3-D viewer page; librsvg2-bin: the storyboard's PNGs;
# libompl-dev: OMPL, the motion pipeline's sampling-based planner;
# libmujoco-dev: MuJoCo, the physics (bodies let go settle, plans replayed), with libqhull-dev
#   (its CMake target names qhull's headers);
# libpng-dev: the browser test reads its screenshots; a headless Chromium (below) runs that test.
packages=(cmake ninja-build g++ pkg-config
  libeigen3-dev libfcl-dev libccd-dev libceres-dev liboctomap-dev
  nlohmann-json3-dev libyaml-cpp-dev libcli11-dev libassimp-dev libtinyobjloader-dev
  liburdfdom-dev libompl-dev libmujoco-dev libqhull-dev libgtest-dev libgmock-dev libjs-three librsvg2-bin libpng-dev)
installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
missing=()
for p in "${packages[@]}"; do
  installed "$p" || missing+=("$p")
done
browser=yes
installed chromium-headless-shell || installed chromium || browser=no
if [ ${#missing[@]} -gt 0 ] || [ "$browser" = no ]; then
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  # Debian's headless shell where the release has it (bookworm does), else the whole browser.
  if [ "$browser" = no ]; then
    if apt-cache show chromium-headless-shell >/dev/null 2>&1; then
      missing+=(chromium-headless-shell)
    else
      missing+=(chromium)
    fi
  fi
  echo "betty setup: installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build
