#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer, in its own build
# folder: -fsanitize=address,undefined -fno-omit-frame-pointer -O1 with line tables, any UB report
# fatal, the optional ROS layer left out (its bag code is Debian ROS C++ more than ours).
# With clang the same build also holds the libFuzzer targets (DSVIO_FUZZ=ON), so scripts/fuzz.sh
# can reuse it: `scripts/fuzz.sh 30 build-asan`.
#
# Left out for time (the slowest tests of the Release suite, 3-40 s each there and several times
# that under ASan; the code they run is covered by shorter tests that do run): the end-to-end
# fault runs (RobustnessRun.*: 16 s sequences through dsvio run), the 60 s rendered end-to-end run,
# the Monte-Carlo consistency runs (the SLAM landmarks' one included) and the multi-seed
# covariance checks of the initializers, the rendered frontend accuracy runs, the real-data CLI
# and pipeline runs and the long statistical sampling tests of the motion profiles and the IMU
# bias walk (each 25-150 s under ASan), and five
# 24-42 s runs whose code their siblings run in a fraction of that (the estimator's planted-outlier
# run, the seed-determinism render, the real mocap spline fit and dead reckoning, the attitude
# filter's simulated flight). Set DSVIO_ASAN_EXCLUDE to change the list ("" runs everything).
# A test name list rather than `-LE slow`: several of these are fast in Release and sit in `unit`
# binaries, and the `slow` binaries hold short tests that do run here.
#
# Built: every *_test target except the CLI ones (cli_test, cli_real_data_test, cli_slow_test,
# robustness_cli_test: they run the dsvio binary over the same library code, and the dsvio app with
# its CLI11 units is a quarter of the build time), sim_slow_test (its one test is excluded above)
# and the frontend's long rendered/real-data runs (frontend_sim_test,
# frontend_real_data_test; frontend_test covers the same code on short inputs), the pipeline's
# end-to-end initialization and coupling runs (dynamic_init_pipeline_test, attitude_coupling_test,
# start_kinds_test:
# 15-60 s each in Release; pipeline_test runs the same Odometry code on short inputs), plus the fuzz
# targets. DSVIO_ASAN_SKIP_TARGETS changes that list ("" builds all).
#
# ASan and UBSan instrument the library (src/, every layer) but not the test binaries' own sources
# (-fno-sanitize=address,undefined there, and no fuzzer coverage): instrumenting them costs a third
# of their clang compile time, they run faster without it, and the code we ship is the library's.
# The ASan runtime is linked into every test binary, so the library's heap and stack accesses are
# checked wherever the memory came from. DSVIO_ASAN_TEST_FLAGS="" instruments the tests too.
# The layers behind the parsers (all but core, camera, io) leave out UBSan's pointer checks: half
# their compile time, for checks that find least on data the parsers checked (null and wild
# accesses still fault under ASan, which checks every access). DSVIO_ASAN_INNER_FLAGS="" keeps
# them. DSVIO_TEST_DATA_DIR reuses another build's unpacked EuRoC subsets (CI: the Release
# build's) instead of decoding them again.
#
# usage: scripts/test_sanitizers.sh [BUILD_DIR]   (default: build-asan)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-asan}
jobs=${DSVIO_JOBS:-$(nproc)}
exclude=${DSVIO_ASAN_EXCLUDE-'RobustnessRun\.|Profiles\.(StayWithin|Handheld|Aggressive)|ImuSynth\.BiasRandomWalk|PipelineEndToEnd\.(RenderedSequence|RealMh01)|MonteCarlo|JointGravityUpdate\.Consistent|FrontendSim\.|RunCli\.RealEuroc|DemoCli\.|DynamicInitFilter\.|DynamicInitializer\.(SuggestedCovariance|StartsAtRest|RecoversGravity)|KeyframeClonePolicy\.EstimatorRuns|PipelineCascade\.Real|PipelineOnlineCalib\.Real|AttitudeFilter\.DoesNotDivergeUnderTheAggressive|StartKinds\.|SlamLandmarks\.ShortRun|MsckfEstimator\.GatingRejects|Simulate\.OneSeedGivesIdenticalBytes|Trajectory\.SmoothsRealMocap|ImuSynth\.DeadReckoningReproducesGroundTruthMH01|AttitudeFilter\.StaysBoundedInSimulatedFlight'}
compiler=()
fuzz=OFF
if command -v clang++ >/dev/null 2>&1; then
  compiler=(-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++)
  fuzz=ON
fi
# Line tables only: symbolized stacks at a fraction of full debug info's compile and link time.
debug=-g1
[ ${#compiler[@]} -gt 0 ] && debug=-gline-tables-only
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1 $debug"
# No line tables in the test objects either (-7 % of their compile): reports still name the
# test's functions, and the library's frames keep their lines.
test_flags="-fno-sanitize=address,undefined -g0"
# UBSan's pointer checks (alignment, null, pointer overflow, vptr, object size) nearly double the
# compile time of Eigen and image code; the layers behind the parsers keep ASan and the rest of UBSan.
inner_flags="-fno-sanitize=alignment,null,pointer-overflow,vptr,object-size"
data=()
[ -n "${DSVIO_TEST_DATA_DIR:-}" ] && data=(-DDSVIO_TEST_EUROC_DIR="$DSVIO_TEST_DATA_DIR")
start=$(date +%s)
cmake -S "$root" -B "$build" -G Ninja "${compiler[@]}" -DCMAKE_BUILD_TYPE=None \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DDSVIO_BUILD_BENCHMARKS=OFF -DDSVIO_WITH_ROS=OFF -DDSVIO_FUZZ=$fuzz \
  -DDSVIO_TEST_CXX_FLAGS="${DSVIO_ASAN_TEST_FLAGS-$test_flags}" \
  -DDSVIO_INNER_CXX_FLAGS="${DSVIO_ASAN_INNER_FLAGS-$inner_flags}" "${data[@]}" >/dev/null
skip=" ${DSVIO_ASAN_SKIP_TARGETS-cli_test cli_real_data_test cli_slow_test robustness_cli_test sim_slow_test frontend_sim_test frontend_real_data_test dynamic_init_pipeline_test attitude_coupling_test start_kinds_test} "
targets=()
for t in $(ninja -C "$build" -t targets all | grep -v '^cmake_' | sed -n 's/^\([A-Za-z0-9_]*_test\|fuzz_[a-z]*\): phony$/\1/p'); do
  [[ "$skip" == *" $t "* ]] || targets+=("$t")
done
cmake --build "$build" --parallel "$jobs" --target "${targets[@]}"
built=$(date +%s)
# detect_leaks: the tests must not leak either; abort_on_error gives a core-style stack.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest_args=(--test-dir "$build" --output-on-failure --parallel "$jobs" --timeout 900)
# Targets not built register as <target>_NOT_BUILT: leave those out too.
exclude="${exclude:+$exclude|}_NOT_BUILT"
ctest_args+=(-E "$exclude")
ctest "${ctest_args[@]}"
echo "test_sanitizers: build $((built - start)) s, tests $(($(date +%s) - built)) s (excluded: '${exclude}')"
