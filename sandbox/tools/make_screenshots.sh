#!/usr/bin/env bash
# Regenerates docs/images/sandbox_{local,world,lincomp,ffcomp}.png: the four methods
# at model scale 1.1 on a kick (as the paper's Figure 4: white desired, red
# simulated), at the kick's extension, under Xvfb.
#   sandbox/tools/make_screenshots.sh [BUILD_DIR] [KICK_CLIP]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
clip="${2:-$root/../shared/mocap/deepmimic/humanoid3d_kick.txt}"
frame=70  # 0.70 s into the DeepMimic kick: the leg extended
mkdir -p "$root/docs/images"
for method in local world lincomp ffcomp; do
  xvfb-run -a -s "-screen 0 1280x720x24" "$build/bin/pdtrack-sandbox" --frames "$frame" --width 800 --height 450 \
    --method "$method" --scale 1.1 --hide-panel --screenshot "$root/docs/images/sandbox_$method.png" "$clip"
done
# The panel, for the README: Linear Compensation with its targets shown.
xvfb-run -a -s "-screen 0 1280x720x24" "$build/bin/pdtrack-sandbox" --frames "$frame" --width 1024 --height 576 \
  --method lincomp --scale 1.1 --targets --screenshot-ui --screenshot "$root/docs/images/sandbox_panel.png" "$clip"
