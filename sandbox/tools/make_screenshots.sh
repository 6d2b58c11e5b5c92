#!/usr/bin/env bash
# Regenerates the sandbox's pictures in docs/images, under Xvfb, all at model
# scale 1.1 on the DeepMimic kick (white desired, red simulated):
#  - sandbox_{local,world,lincomp,ffcomp}.png: the four methods in the
#    paper's isolation (as its Figure 4), at the kick's extension (0.7 s);
#  - sandbox_panel.png: the panel, Linear Compensation with its targets;
#  - sandbox_feet_{local,world,lincomp,ffcomp}.png: the same instant in
#    contact mode from a lower camera, the contact points drawn, and
#    sandbox_feet_isolated.png (Local, isolated) where the feet sink through
#    the floor instead;
#  - sandbox_throw.png: a ball thrown at the chest by a right drag (15 m/s)
#    as it hits, the panel on its contacts tab;
#  - sandbox_rig.png (docs/rigs.md): assimp-testmodels' BCN_Epileptic at
#    scale 1.0, its skinned mesh (violet) tracking its own animation in
#    contact mode, 0.4 s in, the ghost's solids (white) where they leave the mesh.
#   sandbox/tools/make_screenshots.sh [BUILD_DIR] [KICK_CLIP] [RIG]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
clip="${2:-$root/../shared/mocap/deepmimic/humanoid3d_kick.txt}"
rig="${3:-${PDTRACK_ASSIMP_MODELS:-/usr/share/assimp/models}/X/BCN_Epileptic.X}"
frame=70  # 0.70 s into the DeepMimic kick: the leg extended
images="$root/docs/images"
mkdir -p "$images"
# LP_NUM_THREADS=0: Mesa 22.3's llvmpipe threads can corrupt the heap (tools/README-xvfb.md).
sandbox() { LP_NUM_THREADS=0 xvfb-run -a -s "-screen 0 1280x720x24" "$build/bin/pdtrack-sandbox" --scale 1.1 "$@" "$clip"; }
feet_camera=106:10:2.4:0.5  # yaw, pitch (degrees), distance, height of the point looked at (m)
for method in local world lincomp ffcomp; do
  sandbox --frames "$frame" --width 800 --height 450 --method "$method" --isolated --hide-panel \
    --screenshot "$images/sandbox_$method.png"
  sandbox --frames "$frame" --width 800 --height 450 --method "$method" --hide-panel --contacts --camera "$feet_camera" \
    --screenshot "$images/sandbox_feet_$method.png"
done
sandbox --frames "$frame" --width 800 --height 450 --method local --isolated --hide-panel --camera "$feet_camera" \
  --screenshot "$images/sandbox_feet_isolated.png"
# The panel, for the README: Linear Compensation with its targets shown.
sandbox --frames "$frame" --width 1024 --height 576 --method lincomp --isolated --targets --screenshot-ui \
  --screenshot "$images/sandbox_panel.png"
# A ball thrown at the chest at 0.30 s (a right drag of 150 pixels: 15 m/s);
# it reaches the right forearm in front of the chest at 0.44 s.
sandbox --frames 45 --width 1280 --height 720 --contacts --contacts-tab --screenshot-ui \
  --drags "835:290-985:290@30" --screenshot "$images/sandbox_throw.png"
# The rig, at its own size (not the x1.1 of the pictures above).
LP_NUM_THREADS=0 xvfb-run -a -s "-screen 0 1280x720x24" "$build/bin/pdtrack-sandbox" --frames 40 --width 800 --height 450 --hide-panel \
  --screenshot "$images/sandbox_rig.png" "$rig"
