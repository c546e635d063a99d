#!/usr/bin/env bash
# Runs every test of the project. This is the README's test command and what
# .ci/run calls. Heavy tests are built in release.
#
# Needs, beyond the Rust toolchain: the nightly toolchain with miri and rust-src and
# cargo-fuzz (the reliability checks), libclang (the FMU import tests), valgrind, gdb and
# a C/C++ compiler (the C-ABI host tests and release checks), the thumbv7em-none-eabihf
# target, arm-none-eabi-gcc and qemu-system-arm (the Cortex-M checks), python3-venv (fmpy).
# One-time setup:
# `scripts/setup-test-env.sh` (as root for the system packages); this script
# runs it too and stops with a clear message if something is missing.
#
#   scripts/test.sh           the test command (README, CI)
#   scripts/test.sh --full    also the long checks kept out of CI's time budget: the Rust side
#                             under AddressSanitizer with std instrumented
#                             (scripts/sanitizer_checks.sh), Miri over the fuzz replays
#                             (scripts/miri_checks.sh --full) and every fuzz target for 60 s
set -euo pipefail
cd "$(dirname "$0")/.."
full=0 fuzz_seconds=30 miri_args=()
case "${1:-}" in
"") ;;
--full) full=1 fuzz_seconds=60 miri_args=(--full) ;;
*)
    echo "usage: scripts/test.sh [--full]" >&2
    exit 2
    ;;
esac

# Each part is timed; the times are printed at the end (also when a part fails), so that the
# CI log shows where the run's minutes go.
times=()
part() { # part NAME COMMAND...: runs COMMAND and records how long it took
    local name="$1" t0 rc=0
    shift
    t0=$(date +%s)
    "$@" || rc=$?
    times+=("$(printf '%6d s  %s%s' $(($(date +%s) - t0)) "$name" "$([ $rc -eq 0 ] || echo " (failed, rc $rc)")")")
    return $rc
}
report_times() {
    echo "test.sh: time per part"
    printf '%s\n' "${times[@]}"
    # Disk: a clean run fills several GB of build output; a full disk shows up as a linker
    # "No space left on device", so the log says what the run used and what was left.
    echo "test.sh: disk used by the build output, and free"
    du -sh "${CARGO_TARGET_DIR:-target}"/* fuzz/target 2>/dev/null | sort -h | tail -8 | sed 's/^/    /' || true
    df -h . | tail -1 | awk '{print "    free: " $4 " of " $2}' || true
}
trap report_times EXIT

part "setup-test-env.sh" scripts/setup-test-env.sh
# The controller core builds without std (no_std + libm).
part "no_std core build" cargo build --release -p uam-core --no-default-features
# Every Rust test: plant physics, controller, closed loop and acceptance, FMI
# harness, FMU co-simulation through the `fmi` crate (including `uam run --via fmu`
# == native, bit for bit), C API with C/C++ hosts.
part "cargo test --workspace --release" cargo test --workspace --release
# The C library's release hygiene on a real install (release-debug build, stripped library,
# SONAME and symlinks, debug info found by gdb), and the bare-metal build on an emulated
# Cortex-M4F (golden trace bit for bit, code size, stack, instructions per step).
part capi_release_checks.sh scripts/capi_release_checks.sh
part cortexm_checks.sh scripts/cortexm_checks.sh
# Outside Rust: fmpy/fmutool validation, exported symbols, zip layout, the fmpy
# co-simulation against the native run.
part fmu_checks.sh scripts/fmu_checks.sh
# The closed loop as a system in other engines: UamScenario.fmu, the SSP file in
# fmpy and libcosim, the fmucontainer FMU (issue 6).
part ssp_checks.sh scripts/ssp_checks.sh
# Campaigns on a real local Ray cluster (head + a worker node) == the local `uam sweep`.
part ray_checks.sh scripts/ray_checks.sh
# The FMUs' win64 and aarch64 binaries: cross-built, exported symbols, sizes, and a C
# master flying the helix under wine64 and qemu-aarch64 bit-identically (issue 13).
part platform_checks.sh scripts/platform_checks.sh
# Reliability (issue 14): every cargo-fuzz target for a short while (the campaign is
# `scripts/fuzz.sh --record 1800`; here the targets must build and survive their corpus and
# 30 s of new inputs; their builds are ASan builds, so this runs the FMI harness on the three
# FMUs and the C library under AddressSanitizer on every seed and reproducer).
part fuzz.sh scripts/fuzz.sh "${UAM_FUZZ_SECONDS:-$fuzz_seconds}"
# The Rust-side ASan run over the unit and boundary tests of the C ABI and the FMI harness
# (std rebuilt instrumented: 14 CPU-minutes, mostly the build) is `--full` only: Miri runs the
# same tests and reports every error class ASan would on them (out-of-bounds, use after
# free, double free, leaks) and UB that ASan cannot see, and CI keeps ASan on the fuzz
# targets above and on the C/C++ hosts (cargo test).
[ $full -eq 0 ] || part sanitizer_checks.sh scripts/sanitizer_checks.sh
# Miri over the FMI harness and the C-ABI tests (with --full also the fuzz replays), in shards
# on every core.
part miri_checks.sh scripts/miri_checks.sh "${miri_args[@]}"
