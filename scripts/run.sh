#!/usr/bin/env bash
# Installs what is missing, builds Marionette (release), and runs it: with no arguments the window on the
# built-in character where there is a display, else a summary of it and a rendered image; otherwise as
# `marionette ARGS...`. Incremental when run again.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target marionette
bin=build/release/marionette
if [ $# -gt 0 ]; then
  exec "$bin" "$@"
fi
# The window; without a display (or where it cannot open) `marionette` says why and exits with 2.
if [ -n "${DISPLAY:-}" ] && "$bin"; then
  exit 0
fi
"$bin" info builtin:
"$bin" pose builtin: --frames 0,16.5 --end-sites
out=build/release/builtin.png
"$bin" render builtin: --time 0.5 --out "$out" >/dev/null
echo "run.sh: no window here; the built-in character at 0.5 s is in $out"
