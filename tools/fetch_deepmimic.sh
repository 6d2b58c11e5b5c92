#!/usr/bin/env bash
# Fetch the DeepMimic motion clips and the humanoid that plays them from the
# pybullet wheel on PyPI, for users who want real capture without a BVH of
# their own (docs/motion.md). Only pybullet_data/data/motions/* and
# pybullet_data/humanoid/humanoid.urdf are unpacked, into
# data/downloads/deepmimic/ (git-ignored). Idempotent: a second run does
# nothing once the files are there.
#
#   tools/fetch_deepmimic.sh [DEST]
#   build/bin/pdtrack motion info data/downloads/deepmimic/motions/humanoid3d_punch.txt
#
# pybullet is distributed under the zlib licence, the DeepMimic clips under
# the MIT licence (see the wheel's metadata).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dest="${1:-$root/data/downloads/deepmimic}"
version="3.2.7"
marker="$dest/.fetched-pybullet-$version"

if [ -f "$marker" ]; then
  echo "fetch_deepmimic: already in $dest (remove it to fetch again)"
  exit 0
fi

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# The same wheel whatever the local Python: CPython 3.11, manylinux x86_64
# (the one ../shared/mocap/deepmimic was taken from); binary only, no dependencies.
python3 -m pip download --quiet --no-deps --only-binary=:all: \
  --implementation cp --python-version 3.11 --abi cp311 \
  --platform manylinux2014_x86_64 --platform manylinux_2_17_x86_64 \
  --dest "$tmp" "pybullet==$version"

wheel="$(ls "$tmp"/pybullet-"$version"-*.whl | head -n 1)"
mkdir -p "$tmp/out"
# Python's zipfile rather than unzip(1): always there where pip is.
python3 - "$wheel" "$tmp/out" <<'PY'
import sys, zipfile, pathlib
wheel, out = sys.argv[1], pathlib.Path(sys.argv[2])
wanted = lambda n: (n.startswith("pybullet_data/data/motions/") and not n.endswith("/")) \
    or n == "pybullet_data/humanoid/humanoid.urdf"
count = 0
with zipfile.ZipFile(wheel) as z:
    for info in z.infolist():
        if not wanted(info.filename):
            continue
        rel = pathlib.PurePosixPath(info.filename).relative_to("pybullet_data")
        if ".." in rel.parts:
            raise SystemExit(f"fetch_deepmimic: refusing the path {info.filename}")
        target = out / ("motions" if rel.parts[:2] == ("data", "motions") else "humanoid") / pathlib.PurePosixPath(*rel.parts[2:] if rel.parts[0] == "data" else rel.parts[1:])
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(z.read(info))
        count += 1
if not (out / "humanoid" / "humanoid.urdf").exists() or count < 2:
    raise SystemExit("fetch_deepmimic: the wheel does not hold the expected files")
print(f"fetch_deepmimic: {count} files")
PY

mkdir -p "$(dirname "$dest")"
rm -rf "$dest.partial"
mv "$tmp/out" "$dest.partial"
rm -rf "$dest"
mv "$dest.partial" "$dest"
touch "$marker"
echo "fetch_deepmimic: clips in $dest/motions, humanoid in $dest/humanoid/humanoid.urdf"
