#!/usr/bin/env bash
# The fault table (fault -> ATE clean, ATE faulted, resets): runs the end-to-end fault
# tests (tests/robustness/fault_runs_test.cpp, RobustnessRun.*) in BUILD_DIR and prints the rows
# they record.
# usage: scripts/robustness_table.sh [BUILD_DIR]   (default: build)
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
table="$build/test_scratch/robustness_shared/table"
rm -rf "$table"
ctest --test-dir "$build" -R 'RobustnessRun\.' --output-on-failure --parallel "${DSVIO_JOBS:-2}" \
  | grep -E "tests passed|Skipped|Failed|\*\*\*" || true
printf "%-22s | %-44s | %-9s | %-9s | %s\n" "fault" "SPEC" "ATE clean" "ATE fault" "resets"
printf -- "-----------------------+----------------------------------------------+-----------+-----------+-------\n"
cat "$table"/*.txt 2>/dev/null | sort
