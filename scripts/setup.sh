#!/usr/bin/env bash
# Set-up command 1: install the Debian packages undex needs (only those missing), configure and
# build (Release), then run the built-in default scene into output/default/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)"
unset DISPLAY  # rendering is offscreen (OSMesa); no X server is needed or used
./build/release/src/app/undex run --overwrite
