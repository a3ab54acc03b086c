#!/usr/bin/env bash
# Sourced by the build scripts: sets dsvio_compiler=(cmake flags) for the compiler to build with.
# clang when present (scripts/install_deps.sh installs it): on this code base it compiles the
# Release build about 1.5x faster than GCC 12 (the Eigen- and GoogleTest-heavy test sources most of
# all), and it is the compiler of the sanitizer and fuzz builds, so every stage of CI builds with
# one compiler. CC/CXX in the environment override it (e.g. CXX=g++ CC=gcc scripts/test.sh).
dsvio_compiler=()
if [ -z "${CXX:-}" ] && command -v clang++ >/dev/null 2>&1; then
  dsvio_compiler=(-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++)
fi
