#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the evaluation on
# the project's own default motion (no download). Extra arguments go to `pdtrack eval`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/install-deps.sh"
"$root/tools/build.sh"
bin="${PDTRACK_BUILD_DIR:-$root/build}/bin/pdtrack"
if "$bin" eval --help >/dev/null 2>&1; then
  exec "$bin" eval "$@"
fi
# Until the evaluation lands, the main job prints the model it would simulate.
exec "$bin" model
