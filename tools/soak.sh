#!/usr/bin/env bash
# Soak (docs/reliability.md): one character looping one clip for an hour of
# simulated time (TrackerOptions::loop), error statistics and resident memory
# per simulated minute. Writes out/soak-<clip>-<method>.json.
#   tools/soak.sh [CLIP [METHOD [MINUTES]]]
#   default: ../shared/mocap/cmu/135_03.bvh lincomp 60
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PDTRACK_BUILD_DIR:-$root/build}"
shared="${PDTRACK_SHARED_DIR:-$root/../shared}"
clip="${1:-$shared/mocap/cmu/135_03.bvh}"
method="${2:-lincomp}"
minutes="${3:-60}"
"$root/tools/build.sh" >/dev/null
mkdir -p "$root/out"
name="$(basename "$clip")"
"$build/bin/pdtrack" stress --soak "$minutes" --methods "$method" "$clip" \
  --json "$root/out/soak-${name%.*}-$method.json"
