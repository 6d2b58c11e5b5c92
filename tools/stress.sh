#!/usr/bin/env bash
# Violent inputs (docs/reliability.md): every clip in ../shared/mocap/ at 2x
# speed, pushed (500 N on the thorax for 0.1 s mid-clip), with 1% garbage
# frames, and both; every error method. Writes out/stress.json and
# out/stress.md (the table in the docs) and fails on any non-finite value or
# a push that does not recover.
#   tools/stress.sh [extra pdtrack stress options]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PDTRACK_BUILD_DIR:-$root/build}"
shared="${PDTRACK_SHARED_DIR:-$root/../shared}"
"$root/tools/build.sh" >/dev/null
mkdir -p "$root/out"
"$build/bin/pdtrack" stress "$shared/mocap/cmu" "$shared/mocap/deepmimic" \
  --json "$root/out/stress.json" --markdown "$root/out/stress.md" --force "$@"
