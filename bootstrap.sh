#!/usr/bin/env bash
# specaa on a fresh Debian 12 machine, one command each:
#   ./bootstrap.sh            install the Debian packages, build, run `specaa conform` on lavapipe
#   ./bootstrap.sh test       install the Debian packages, build, run the test suite (ctest)
#   ./bootstrap.sh deps       install the Debian packages only
# Extra arguments after `conform` go to specaa conform (e.g. ./bootstrap.sh conform --count 4096).
set -euo pipefail
cd "$(dirname "$0")"

packages=(
  cmake ninja-build g++ pkg-config               # build
  glslang-dev spirv-tools                        # run-time GLSL/HLSL -> SPIR-V (glslang's library)
  libvulkan-dev mesa-vulkan-drivers              # Vulkan loader, vulkan.hpp, lavapipe
  vulkan-validationlayers                        # --validation, used by the tests
  libglm-dev libcli11-dev nlohmann-json3-dev     # model math, command line, reports
  libgtest-dev                                   # tests
  libopenimageio-dev python3-matplotlib          # specaa trade: images and metrics; its error/cost plot
)

install_packages() {
  local missing=()
  for package in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
  done
  ((${#missing[@]})) || return 0
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
}

build() {
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
  cmake --build build
}

# Mesa and the validation layers cache under ~/.cache otherwise.
export MESA_SHADER_CACHE_DIR="$PWD/build/cache/mesa" XDG_CACHE_HOME="$PWD/build/cache"
mkdir -p "$MESA_SHADER_CACHE_DIR"

mode="${1:-conform}"
[ $# -gt 0 ] && shift
case "$mode" in
  deps) install_packages ;;
  test) install_packages; build; ctest --test-dir build --output-on-failure ;;
  conform) install_packages; build; exec ./build/specaa conform --device llvmpipe "$@" ;;
  *) echo "usage: $0 [conform [specaa conform options] | test | deps]" >&2; exit 2 ;;
esac
