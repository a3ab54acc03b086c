#!/usr/bin/env bash
# Test fixture: installs the public MCAP/CDR writers that write_mcap.mjs uses into PREFIX
# (npm install --prefix). Never fails the build: without node, npm or the registry it leaves
# PREFIX/unavailable.txt with the reason, and the dependent tests skip with it.
# usage: tests/ros2bag/npm_install.sh PREFIX
set -uo pipefail
prefix=$1
packages=(@mcap/core@2 @foxglove/rosmsg2-serialization@3 @foxglove/rosmsg@5 @foxglove/wasm-zstd@1
          lz4js@0.2)
mkdir -p "$prefix"
rm -f "$prefix/unavailable.txt"
if [ -d "$prefix/node_modules/@mcap/core" ] && [ -d "$prefix/node_modules/lz4js" ] &&
   [ -d "$prefix/node_modules/@foxglove/wasm-zstd" ]; then
  echo "npm packages present in $prefix"
  exit 0
fi
for tool in node npm; do
  if ! command -v $tool >/dev/null 2>&1; then
    echo "$tool not installed (Debian: apt-get install nodejs npm)" | tee "$prefix/unavailable.txt"
    exit 0
  fi
done
if ! timeout 300 npm install --prefix "$prefix" --no-audit --no-fund --loglevel=error \
    "${packages[@]}" >"$prefix/npm_install.log" 2>&1; then
  echo "npm install failed (no registry?): see $prefix/npm_install.log" |
    tee "$prefix/unavailable.txt"
fi
exit 0
