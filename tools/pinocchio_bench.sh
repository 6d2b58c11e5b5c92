#!/usr/bin/env bash
# The Pinocchio speed reference (docs/performance.md): installs PyPI's `pin`
# (Pinocchio's C++ headers, library and CMake config under
# site-packages/cmeel.prefix/), `cmeel-eigen` and `cmeel-urdfdom-headers`
# (its CMake config asks for both, and `pin` does not pull them) into a venv, builds and
# installs pdtrack (library only) beside it, builds bench/pinocchio/ against
# both, then runs it: check torques agree, time both, print ours/Pinocchio.
#
#   tools/pinocchio_bench.sh                 check + 15 interleaved repetitions
#   tools/pinocchio_bench.sh --check-only    only the agreement check
#   tools/pinocchio_bench.sh --benchmark_filter=rnea ...   any Google Benchmark flags
#   tools/pinocchio_bench.sh --shipped ...   against the wheel's precompiled
#       libpinocchio_default instead of Pinocchio's headers compiled here
#   tools/pinocchio_bench.sh --native ...    pdtrack and Pinocchio's headers
#       both compiled with -march=native (as Pinocchio's own benchmarks are);
#       separate build folders. --native and --shipped exclude each other.
#
# Everything lands in build-pinocchio/ (or $PDTRACK_PINOCCHIO_DIR), which git
# ignores: nothing from PyPI is ever part of pdtrack's build or repository.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="${PDTRACK_PINOCCHIO_DIR:-$root/build-pinocchio}"
pin_version="${PDTRACK_PIN_VERSION:-4.1.0}"
eigen_version="${PDTRACK_CMEEL_EIGEN_VERSION:-3.4.1}"
urdf_headers_version="${PDTRACK_CMEEL_URDFDOM_HEADERS_VERSION:-3.0.0}"
variant=""
case "${1:-}" in
  --shipped) variant=shipped; shift ;;
  --native) variant=native; shift ;;
esac
flags=()
suffix=""
if [ "$variant" = native ]; then
  flags=(-DCMAKE_CXX_FLAGS=-march=native)
  suffix="-native"
fi
mkdir -p "$work"
# Build steps are quiet; their output goes to a log shown on failure.
log="$work/build.log"
: >"$log"
quiet() { "$@" >>"$log" 2>&1 || { cat "$log" >&2; echo "pinocchio_bench: failed: $*" >&2; exit 1; }; }

venv="$work/venv"
[ -x "$venv/bin/python" ] || quiet python3 -m venv "$venv"
packages=("pin==$pin_version" "cmeel-eigen==$eigen_version" "cmeel-urdfdom-headers==$urdf_headers_version")
# Pinned: satisfied pins cost no download on later runs.
quiet "$venv/bin/pip" install -q --disable-pip-version-check "${packages[@]}"
site="$("$venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
prefix="$site/cmeel.prefix"

# pdtrack's library as a game would consume it: the install tree.
quiet cmake -S "$root" -B "$work/pdtrack-build$suffix" -G Ninja -DCMAKE_BUILD_TYPE=Release "${flags[@]}" \
  -DPDTRACK_BUILD_TESTS=OFF -DPDTRACK_BUILD_BENCHMARKS=OFF -DPDTRACK_BUILD_RUNNER=OFF \
  -DPDTRACK_BUILD_SANDBOX=OFF -DCMAKE_INSTALL_PREFIX="$work/pdtrack-install$suffix"
quiet cmake --build "$work/pdtrack-build$suffix"
quiet cmake --install "$work/pdtrack-build$suffix"

quiet cmake -S "$root/bench/pinocchio" -B "$work/bench-build$suffix" -G Ninja -DCMAKE_BUILD_TYPE=Release "${flags[@]}" \
  -DCMAKE_PREFIX_PATH="$work/pdtrack-install$suffix;$prefix"
binary="$work/bench-build$suffix/pinocchio_bench"
target=pinocchio_bench
if [ "$variant" = shipped ]; then
  binary="${binary}_shipped"
  target=pinocchio_bench_shipped
fi
quiet cmake --build "$work/bench-build$suffix" --target "$target"
LD_LIBRARY_PATH="$prefix/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" exec "$binary" "$@"
