#!/usr/bin/env bash
# Installs the build tree into a fresh prefix, checks the prefix layout, then configures, builds
# and runs tests/install/consumer against it (find_package(gtamp), gtamp::planner and
# gtamp::navigation).
# usage: run.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
prefix=$work/prefix

cmake --install "$build" --prefix "$prefix" > "$work/install.log"

missing=0
for f in bin/gtamp bin/gtamp-master bin/gtamp-predicates bin/gtamp-solver bin/gtamp-grounder \
         lib/libgtamp_master.a lib/libgtamp_navigation.a lib/libgtamp_proto.a \
         include/gtamp/master/mcts.hpp include/gtamp/navigation/planner.hpp include/gtamp.pb.h include/navigation.pb.h \
         share/gtamp/robots/mobile_base.urdf share/gtamp/deploy/gtamp-cluster \
         lib/cmake/gtamp/gtampConfig.cmake lib/cmake/gtamp/gtampConfigVersion.cmake lib/cmake/gtamp/gtampTargets.cmake; do
  [ -e "$prefix/$f" ] || { echo "missing in the prefix: $f"; missing=1; }
done
[ $missing = 0 ]

cmake -S "$src/tests/install/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_PREFIX_PATH="$prefix" ${CXX_LAUNCHER:+-DCMAKE_CXX_COMPILER_LAUNCHER=$CXX_LAUNCHER}
cmake --build "$work/consumer" -j1
"$work/consumer/consumer" "$src/examples/tiny.json"
"$work/consumer/nav_consumer" "$src/examples/navigation/scenario1_short_cheap.yaml"

# The installed CLI finds its viewer bundle in P/share/gtamp.
if [ -e "$prefix/share/gtamp/gtamp-viewer.js" ]; then
  env -u GTAMP_VIEWER_JS "$prefix/bin/gtamp" view "$src/examples/tiny.json" -o "$work/tiny.html"
  [ -s "$work/tiny.html" ]
fi
echo "install test: ok"
