#!/usr/bin/env bash
# lightlab set-up on Debian 12: installs the missing Debian packages (only those), configures
# with Ninja (Release, warnings on) and builds into build/.
#   ./setup.sh           the tool
#   ./setup.sh --tests   also the test-only packages, and the tests
# Re-running it is fast and harmless: nothing is installed twice, the build is incremental.
set -euo pipefail
cd "$(dirname "$0")"

tests=OFF
build_type=Release
for arg in "$@"; do
  case "$arg" in
    --tests) tests=ON ;;
    --debug) build_type=Debug ;;
    -h|--help)
      sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'
      exit 0 ;;
    *) echo "setup.sh: unknown option '$arg' (try --help)" >&2; exit 2 ;;
  esac
done

packages=(cmake ninja-build g++ pkg-config git
  libosmesa6-dev libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri mesa-vulkan-drivers
  libglfw3-dev libglm-dev libopenimageio-dev libcli11-dev libtomlplusplus-dev
  nlohmann-json3-dev libimgui-dev libstb-dev fonts-dejavu-core)
test_packages=(libgtest-dev libgmock-dev libbenchmark-dev xvfb xauth clang libclang-rt-14-dev
  chromium openimageio-tools)
[ "$tests" = ON ] && packages+=("${test_packages[@]}")

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [ "$status" = "install ok installed" ] || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup.sh: installing ${missing[*]}" >&2
  sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup.sh: need root or sudo to install ${missing[*]}" >&2; exit 1; }
    sudo=(sudo)
  fi
  export DEBIAN_FRONTEND=noninteractive
  # A fresh machine's package lists are empty: update once, only because something is missing.
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE="$build_type" -DLIGHTLAB_TESTS="$tests" >/dev/null
cmake --build build
