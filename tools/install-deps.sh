#!/usr/bin/env bash
# Installs the Debian packages pdtrack's build and tests need. Idempotent: it
# does nothing when all are present. Needs root (or sudo) only to install.
#   tools/install-deps.sh            build + tests (+ sandbox)
#   tools/install-deps.sh --fuzz     also clang for the fuzzers
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libbullet-dev libbullet-extras-dev libglm-dev nlohmann-json3-dev libcli11-dev
  libopenexr-dev libgtest-dev libbenchmark-dev
  libglfw3-dev libepoxy-dev libimgui-dev libstb-dev
  xvfb xauth libgl1-mesa-dri
  python3
)
for arg in "$@"; do
  case "$arg" in
    --fuzz) packages+=(clang libclang-rt-14-dev) ;;
    *) echo "install-deps: unknown option '$arg'" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
