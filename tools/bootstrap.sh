#!/usr/bin/env bash
# One-step set-up on a fresh Debian (bookworm or later) machine, then one job:
#
#   bash tools/bootstrap.sh example   # install packages, build LAMMPS + SPH-HYPDIFF, run the headline (examples/headline)
#   bash tools/bootstrap.sh test      # the same set-up, then the whole test suite (ctest)
#   bash tools/bootstrap.sh build     # set-up and build only
#   bash tools/bootstrap.sh asan      # ASan+UBSan build of the package's sources and tests only
#                                     # (-DSPH_HYPDIFF_SANITIZE=ON, in build-asan/), then ctest there
#                                     # (CTEST_ARGS, default: -E 'examples_diffusion|stability_suite',
#                                     # the example regression and the stability suite, ~3 and ~2 min
#                                     # in Release, > 15 min each under ASan; CTEST_ARGS= runs every test)
#
# Environment: BUILD_DIR (default build), JOBS (default nproc), LAMMPS_SOURCE_DIR (your own LAMMPS
# checkout instead of the fetched Debian trixie source), SPH_HYPDIFF_CACHE (source tarball cache).
set -euo pipefail
job=${1:-build}
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
if [ "$job" = asan ]; then BUILD_DIR=${BUILD_DIR:-build-asan}; else BUILD_DIR=${BUILD_DIR:-build}; fi
JOBS=${JOBS:-$(nproc)}

# ---- Debian packages (only those missing; apt needs root or sudo) ----
pkgs=(build-essential cmake ccache git pkg-config curl ca-certificates xz-utils debian-archive-keyring
      libopenmpi-dev openmpi-bin libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev libyaml-dev
      python3 python3-numpy python3-scipy python3-matplotlib)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  echo "bootstrap: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Open MPI refuses to run as root unless told; CI and containers run as root.
if [ "$(id -u)" -eq 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
export OMPI_MCA_rmaps_base_oversubscribe=1
# ccache: paths below the checkout are hashed relative to it, so fresh clones hit the cache
export CCACHE_BASEDIR="$root"

# ---- configure and build (the LAMMPS source is fetched, verified and cached by CMake) ----
cmake_args=(-S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release)
[ -n "${LAMMPS_SOURCE_DIR:-}" ] && cmake_args+=(-DLAMMPS_SOURCE_DIR="$LAMMPS_SOURCE_DIR")
# asan: LAMMPS itself stays a Release build (ccache shares it with build/); only the package's
# sources and the tests get -fsanitize=address,undefined -O1 -g (see CMakeLists.txt)
if [ "$job" = asan ]; then cmake_args+=(-DSPH_HYPDIFF_SANITIZE=ON); else cmake_args+=(-DSPH_HYPDIFF_SANITIZE=OFF); fi
# the configure log goes into the build folder: a clean clone stays clean
mkdir -p "$BUILD_DIR"
cmake "${cmake_args[@]}" > "$BUILD_DIR/configure.log" 2>&1 || { cat "$BUILD_DIR/configure.log"; exit 1; }
cmake --build "$BUILD_DIR" -j "$JOBS"
echo "bootstrap: built $BUILD_DIR/lmp"

case "$job" in
  build) ;;
  example) bash examples/headline/run.sh "$root/$BUILD_DIR/lmp" ;;
  test) ctest --test-dir "$BUILD_DIR" --output-on-failure ;;
  asan)
    # ctest sets ASAN_OPTIONS/UBSAN_OPTIONS per test; the same for a hand-run build-asan/lmp:
    echo "bootstrap: run build-asan/lmp by hand with ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1"
    # shellcheck disable=SC2086
    ctest --test-dir "$BUILD_DIR" --output-on-failure ${CTEST_ARGS--E examples_diffusion|stability_suite} ;;
  *) echo "usage: tools/bootstrap.sh [build|example|test|asan]" >&2; exit 2 ;;
esac
