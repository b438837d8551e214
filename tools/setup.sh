#!/usr/bin/env bash
# Sets prism up on a Debian 12 machine (as root) and runs one job:
#   tools/setup.sh demo   install what is missing, build, run the main job
#   tools/setup.sh test   install what is missing, build, run the whole suite
# Idempotent: packages already present are not reinstalled, builds are
# incremental.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES="cmake g++ make pkg-config libembree-dev libtinygltf-dev nlohmann-json3-dev libstb-dev
libopenexr-dev libimath-dev libceres-dev libeigen3-dev libtbb-dev doctest-dev libcli11-dev
libbenchmark-dev libxxhash-dev"

missing=""
for p in $PACKAGES; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "Installing:$missing"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # shellcheck disable=SC2086
  apt-get install -y -qq --no-install-recommends $missing
fi

JOBS=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$JOBS"

case "${1:-demo}" in
  test)
    cd build && ctest --output-on-failure -j "$JOBS"
    ;;
  demo)
    exec tools/demo.sh
    ;;
  *)
    echo "usage: tools/setup.sh demo|test" >&2
    exit 2
    ;;
esac
