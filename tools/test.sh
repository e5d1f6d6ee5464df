#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole default test suite (everything
# but the `nightly` label), then the readers' tests again under AddressSanitizer+UBSan.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
jobs="$(nproc)"
"$root/tools/build.sh"
ctest --test-dir "$root/build" -LE nightly --output-on-failure -j "$jobs"

# Sanitizer pass over the file readers and the command line's bad-input handling.
asan="$root/build-asan"
cmake -S "$root" -B "$asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DOCTOMETRIC_SANITIZE=ON -DOCTOMETRIC_BUILD_BENCH=OFF >/dev/null
cmake --build "$asan" -j "$jobs" --target test_surface test_io test_apps octometric
ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS="suppressions=$root/tools/lsan.supp" \
  UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir "$asan" -L "surface|io|apps" -LE nightly -E "shipped case" --output-on-failure \
    -j "$jobs"
