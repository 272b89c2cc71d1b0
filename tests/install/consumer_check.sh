#!/usr/bin/env bash
# The CMake package and the pkg-config file as a consumer sees them (ctest runs this):
#   1. `cmake --install` of this build into a scratch prefix;
#   2. tests/install/consumer built against it with find_package, then through add_subdirectory and
#      FetchContent of the source tree, each run (it checks the model's value and the headers);
#   3. the same main.cpp built with `pkg-config --cflags specaa` alone.
# Usage: consumer_check.sh SOURCE_DIR BUILD_DIR SCRATCH_DIR
set -euo pipefail
source_dir="$1" build_dir="$2" scratch="$3"
rm -rf "$scratch" && mkdir -p "$scratch"
prefix="$scratch/prefix"
cmake --install "$build_dir" --prefix "$prefix" >"$scratch/install.log"
for mode in package subdirectory fetchcontent; do
  cmake --no-warn-unused-cli -S "$source_dir/tests/install/consumer" -B "$scratch/$mode" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DSPECAA_CONSUMER_MODE=$mode -DSPECAA_SOURCE_DIR="$source_dir" -DCMAKE_PREFIX_PATH="$prefix" >"$scratch/$mode.log"
  cmake --build "$scratch/$mode" >>"$scratch/$mode.log"
  "$scratch/$mode/specaa_consumer"
done
# A version the package does not claim must be refused (the version file is installed and read).
if cmake -S "$source_dir/tests/install/consumer" -B "$scratch/wrong-version" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
     -DSPECAA_CONSUMER_MODE=package -DSPECAA_WANT_VERSION=9.0 >"$scratch/wrong-version.log" 2>&1; then
  echo "consumer_check: find_package(specaa 9.0) succeeded against version $(grep -o 'PACKAGE_VERSION "[^"]*"' "$prefix"/lib*/cmake/specaa/specaaConfigVersion.cmake)" >&2
  exit 1
fi
grep -q 'specaaConfig.cmake, version: ' "$scratch/wrong-version.log" ||
  { echo "consumer_check: find_package(specaa 9.0) failed, but not on the version:" >&2; cat "$scratch/wrong-version.log" >&2; exit 1; }
export PKG_CONFIG_PATH="$prefix/share/pkgconfig"
glsl_dir="$(pkg-config --variable=glsldir specaa)"
c++ -std=c++20 $(pkg-config --cflags specaa) -DSPECAA_GLSL_DIR="\"$glsl_dir\"" "$source_dir/tests/install/consumer/main.cpp" -o "$scratch/pkgconfig-consumer"
"$scratch/pkgconfig-consumer"
echo "consumer_check: package, add_subdirectory, FetchContent and pkg-config consumers pass"
