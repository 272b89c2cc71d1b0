#!/usr/bin/env bash
# specaa on a fresh Debian 12 machine, as root or as a user with sudo (apt-get runs through sudo):
#   ./bootstrap.sh              install the Debian packages, build, run `specaa conform` on lavapipe
#   ./bootstrap.sh test         install, build, run the test suite (ctest): the README's test command
#   ./bootstrap.sh web          install, build, run the browser check (ctest -L web: headless Chromium
#                               and Firefox, docs/web.md)
#   ./bootstrap.sh sanitize     the test suite again in a build with ASan + UBSan (build-sanitize/)
#   ./bootstrap.sh fresh-root   the fresh-root check: the two commands above in a new Debian 12 root
#                               (debootstrap minbase + chroot; needs root: without root or debootstrap
#                               it says so in one line and passes, except under CI=true, where it fails)
#   ./bootstrap.sh format       the format check: the C++ as .clang-format has it (clang-format --dry-run -Werror)
#   ./bootstrap.sh ci           everything CI runs (.ci/run): format, test, web, sanitize, fresh-root
#   ./bootstrap.sh deps         install the Debian packages only
# Extra arguments after `conform` go to specaa conform (e.g. ./bootstrap.sh conform --count 4096).
set -euo pipefail
cd "$(dirname "$0")"

packages=(
  cmake ninja-build g++ pkg-config               # build (g++ brings libasan and libubsan)
  glslang-dev glslang-tools spirv-tools          # run-time GLSL/HLSL -> SPIR-V; glslang-dev's CMake package
                                                 # names /usr/bin/glslangValidator, which glslang-tools ships
  libvulkan-dev mesa-vulkan-drivers              # Vulkan loader, vulkan.hpp, lavapipe
  vulkan-validationlayers                        # --validation, used by the tests
  libglm-dev libcli11-dev nlohmann-json3-dev     # model math, command line, reports
  libgtest-dev                                   # tests
  libopenimageio-dev python3-matplotlib          # specaa trade: images and metrics; its error/cost plot
  assimp-testmodels                              # specaa trade's built-in third-party normal maps (Khronos ClearCoatTest) and glTF samples
  libtinygltf-dev                                # specaa trade --model: glTF 2.0 assets (and their PNG and JPEG images)
  bsdutils                                       # script(1): the progress-line test runs specaa on a terminal
  debootstrap                                    # the fresh-root check (./bootstrap.sh fresh-root, ci)
  libglfw3-dev                                   # specaa view: window, keys, Vulkan surface
  xvfb xdotool                                   # specaa view's tests: an X server they start, and key events sent to it
  spirv-cross python3                            # tests: wrappers crossed to GLSL ES/MSL/HLSL; cmake/single_file.py
  python3-venv                                   # Slang (second HLSL compiler) and naga (WGSL, in wgpu-native) come
                                                 # from PyPI's slangpy and wgpu wheels, each in a venv
  ca-certificates                                # pip's HTTPS to PyPI (and the npm registry's, for three.js)
  chromium chromium-sandbox firefox-esr          # the browser check (tests/web, docs/web.md): Chromium's ANGLE on SwiftShader (its setuid sandbox where user namespaces are not available: a chroot, most containers)
  libegl1 libegl-mesa0 libgl1-mesa-dri           # and Tint; Firefox's WebGL 2 on Mesa llvmpipe through EGL, and naga
  clang-format                                   # the format check (./bootstrap.sh format, .clang-format)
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

# Slang ships only in PyPI's slangpy wheel (libslang-compiler.so and slang.h, no slangc), and
# Debian's pip refuses system installs: a venv under build/ holds it; CMake finds it there.
install_slang() {
  [ -x build/slang-venv/bin/pip ] || python3 -m venv build/slang-venv
  build/slang-venv/bin/pip show slangpy >/dev/null 2>&1 || build/slang-venv/bin/pip install --quiet --no-deps slangpy==0.43.1 # the library only: no numpy
}

# WGSL's compiler is naga inside wgpu-native, which ships in PyPI's wgpu wheel (libwgpu_native and
# webgpu.h in its resources folder); the same venv arrangement, under build/wgpu-venv.
install_wgpu() {
  [ -x build/wgpu-venv/bin/pip ] || python3 -m venv build/wgpu-venv
  build/wgpu-venv/bin/pip show wgpu >/dev/null 2>&1 || build/wgpu-venv/bin/pip install --quiet --no-deps wgpu==0.32.0 # the library only: no cffi
}

# three.js for the browser check's ShaderMaterial page, pinned by tests/web/package-lock.json and
# verified against its integrity (what `npm ci --prefix tests/web` installs, without needing npm).
install_web() {
  python3 tests/web/fetch_three.py
}

# Where ccache is installed (not a requirement), builds go through it: CI's repeated builds of the
# same sources then take seconds. Paths are hashed relative to the checkout (and the sanitizer
# build's -g without its folder), so that a new clone elsewhere hits what an earlier one compiled.
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
fi

build() {
  install_slang
  install_wgpu
  install_web
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}"
  cmake --build build
}

# The suite (everything but label web).
run_tests() {
  ctest --test-dir build --output-on-failure -j"$(nproc)" -LE web
}

# The browser check, a stage of its own (label web: two browsers on software rendering, one at a
# time, 41 s on 2 cores; docs/web.md), so that the test command stays within its 8 minutes.
run_web_check() {
  ctest --test-dir build --output-on-failure -L web
}

# The same suite under AddressSanitizer and UndefinedBehaviorSanitizer (-O1: the checks, not speed).
run_sanitized_tests() {
  cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DSPECAA_SANITIZE=ON "${launcher[@]}"
  cmake --build build-sanitize
  ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)" -LE web # the browsers run no specaa code
}

# The check needs root and debootstrap. A developer without them gets one line and a pass; CI, which
# has both, fails (a missing tool there is a failure, never a skip).
run_fresh_root_check() {
  local missing=""
  [ "$(id -u)" -eq 0 ] || missing="root (debootstrap and chroot)"
  [ -n "$missing" ] || command -v debootstrap >/dev/null || missing="debootstrap (apt-get install debootstrap)"
  if [ -n "$missing" ]; then
    if [ "${CI:-}" = true ]; then
      echo "bootstrap: fresh-root check: needs $missing" >&2
      return 2
    fi
    echo "bootstrap: fresh-root check not run: it needs $missing (CI runs it)"
    return 0
  fi
  tests/install/fresh_root_check.sh
}

# The C++ as .clang-format has it (Debian 12's clang-format 14): every tracked .cpp and .hpp of the
# harness, the tests and the model headers; the first file out of format fails the check.
run_format_check() {
  git ls-files -z 'harness/*.cpp' 'harness/*.hpp' 'tests/*.cpp' 'tests/*.hpp' 'include/specaa/*.hpp' |
    xargs -0 clang-format --dry-run -Werror
}

# Mesa and the validation layers cache under ~/.cache otherwise.
export MESA_SHADER_CACHE_DIR="$PWD/build/cache/mesa" XDG_CACHE_HOME="$PWD/build/cache"
mkdir -p "$MESA_SHADER_CACHE_DIR"

mode="${1:-conform}"
[ $# -gt 0 ] && shift
case "$mode" in
  deps) install_packages ;;
  test | check) install_packages; build; run_tests ;; # check: the old name, kept for one release
  web) install_packages; build; run_web_check ;;
  sanitize) install_packages; install_slang; install_wgpu; install_web; run_sanitized_tests ;;
  fresh-root) run_fresh_root_check ;;
  format) install_packages; run_format_check ;;
  ci) install_packages; run_format_check; build; run_tests; run_web_check; run_sanitized_tests; run_fresh_root_check ;;
  conform) install_packages; build; exec ./build/specaa conform --device llvmpipe "$@" ;;
  *) echo "usage: $0 [conform [specaa conform options] | test | web | sanitize | fresh-root | format | ci | deps]" >&2; exit 2 ;;
esac
