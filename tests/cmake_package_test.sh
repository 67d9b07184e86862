#!/usr/bin/env bash
# Installs betty from BUILD_DIR into a scratch prefix, builds examples/plugin-template out of tree
# against the installed package (find_package(betty), betty_add_plugin), and checks that the
# installed betty loads the plugin by file and by name.
set -euo pipefail
build=$1 source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$source/examples/plugin-template" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" >/dev/null
out=$("$work/prefix/bin/betty" plugin-info "$work/build/libreach_plugin.so" --option reach=2)
echo "$out"
grep -q "^name: reach$" <<<"$out"
grep -q "^predicate: within-reach/1$" <<<"$out"
grep -q "^effect: move-toward/1$" <<<"$out"
grep -q "^initial world: 1 bytes$" <<<"$out"
BETTY_PLUGIN_PATH="$work/build" "$work/prefix/bin/betty" plugin-info reach_plugin | grep -q "^name: reach$"
# A bad option makes the plugin refuse to start: exit code 33 with the plugin's message.
set +e
msg=$("$work/prefix/bin/betty" plugin-info "$work/build/libreach_plugin.so" --option reach=-1 2>&1)
rc=$?
set -e
[ "$rc" -eq 33 ] || { echo "expected exit 33, got $rc: $msg"; exit 1; }
grep -q "reach must not be negative" <<<"$msg"
echo "out-of-tree plugin: ok"
