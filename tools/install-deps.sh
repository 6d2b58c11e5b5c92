#!/usr/bin/env bash
# Installs the Debian packages pdtrack's build and tests need. Idempotent: it
# does nothing when all are present. Needs root (or sudo) only to install.
#   tools/install-deps.sh            build + tests (+ sandbox)
#   tools/install-deps.sh --fuzz     also clang for the fuzzers
#   tools/install-deps.sh --list     print the packages, install nothing
#
# The one list: each third_party/<dependency>/README.md names its packages
# on its "Debian packages:" line ("Debian packages (--fuzz):" for the
# fuzzers'), which this script reads (third_party/README.md).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# The packages the READMEs name on their lines starting "$1: ", one a line.
packages_named() {
  sed -n "s/^$1: //p" "$root"/third_party/*/README.md | tr -d '`' | tr ' ' '\n' | sed '/^$/d'
}

# Every dependency folder names its packages (one list, no folder left out).
for dir in "$root"/third_party/*/; do
  if ! grep -q "^Debian packages\( (--fuzz)\)\?: " "$dir/README.md" 2>/dev/null; then
    echo "install-deps: ${dir#"$root"/}README.md has no 'Debian packages:' line" >&2
    exit 2
  fi
done

mapfile -t packages < <(packages_named "Debian packages")
list=0
for arg in "$@"; do
  case "$arg" in
    --fuzz) mapfile -t -O "${#packages[@]}" packages < <(packages_named "Debian packages (--fuzz)") ;;
    --list) list=1 ;;
    *) echo "install-deps: unknown option '$arg'" >&2; exit 2 ;;
  esac
done
if [ $list -eq 1 ]; then
  printf '%s\n' "${packages[@]}"
  exit 0
fi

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
