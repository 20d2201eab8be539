#!/usr/bin/env bash
# Installs every Debian 12 package gtamp needs to build and test. Idempotent; run as root.
set -euo pipefail
packages=(
  build-essential cmake pkg-config ninja-build git
  libeigen3-dev libfcl-dev libccd-dev libompl-dev
  libboost-filesystem-dev libboost-serialization-dev libboost-system-dev libboost-program-options-dev
  liburdfdom-dev libassimp-dev libqhull-dev libtinyxml2-dev
  coinor-libcbc-dev coinor-libclp-dev coinor-libosi-dev coinor-libcoinutils-dev
  libprotobuf-dev protobuf-compiler
  libspdlog-dev libfmt-dev libcli11-dev libyaml-cpp-dev libsqlite3-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev clang-format
  nodejs chromium librsvg2-bin fonts-dejavu-core
  openssl iproute2
)
# The viewer's build (npm ci + esbuild) needs npm; a node from elsewhere (NodeSource) brings its own.
command -v npm >/dev/null 2>&1 || packages+=(npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
