#!/usr/bin/env bash
# The test suite: installs what is missing, builds, runs every test (CTest).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/install-deps.sh"
"$root/tools/build.sh"
cd "${PDTRACK_BUILD_DIR:-$root/build}"
ctest --output-on-failure -j "$(nproc)"
