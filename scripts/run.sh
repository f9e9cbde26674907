#!/usr/bin/env bash
# Installs what is missing, builds Marionette (release), and runs it: with no arguments on the built-in
# character, otherwise as `marionette ARGS...`. Incremental when run again.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target marionette
bin=build/release/marionette
if [ $# -eq 0 ]; then
  "$bin" info builtin:
  "$bin" pose builtin: --frames 0,16.5 --end-sites
else
  exec "$bin" "$@"
fi
