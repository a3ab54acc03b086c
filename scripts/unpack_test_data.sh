#!/usr/bin/env bash
# Unpacks the real EuRoC subsets of ../shared/data/euroc into the build tree for the tests.
# usage: unpack_test_data.sh SHARED_DATA_DIR DEST_DIR. Absent shared data is not an error: the tests
# that need it skip with a message.
set -euo pipefail
shared=${1:?shared data dir} dest=${2:?destination dir}
if [ ! -d "$shared/euroc" ]; then
  echo "unpack_test_data: $shared/euroc not found; tests on real EuRoC data will be skipped"
  exit 0
fi
for seq in "$shared"/euroc/*/; do
  name=$(basename "$seq")
  if [ -f "$dest/$name/.complete" ]; then continue; fi
  bash "$shared/unpack.sh" "$seq" "$dest/$name"
  touch "$dest/$name/.complete"
done
