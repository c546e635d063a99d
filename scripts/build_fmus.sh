#!/usr/bin/env bash
# Builds the FMUs for every platform and packages them (issue 13):
#  1. `rustup target add x86_64-pc-windows-gnu aarch64-unknown-linux-gnu` (if rustup is there
#     and they are missing);
#  2. the host build: cargo build --release -p fmu-controller -p fmu-plant -p fmu-scenario and
#     the `uam` binary;
#  3. `uam ssp --out DIR` (default <target>/fmus), which first cross-builds the three FMU
#     crates for both targets (one cargo build --release --target <triple>...), linked with
#     Debian's cross compilers (apt: gcc-mingw-w64-x86-64, gcc-aarch64-linux-gnu;
#     scripts/setup-test-env.sh installs them; this script stops if one is missing). The
#     linkers are set in the repository's .cargo/config.toml ([target.<triple>] linker = ...),
#     which also strips the MinGW DLLs' symbol tables and builds them for size. It writes
#     UamScenario.fmu, UamController.fmu,
#     UamPlant.fmu with binaries/linux64 + binaries/win64, DIR/aarch64-linux/*.fmu with the
#     aarch64 library in binaries/linux64, UamSystem.ssp for both, UamSystem.json; it prints
#     which platforms went into which file.
# Usage: scripts/build_fmus.sh [DIR]
set -euo pipefail
cd "$(dirname "$0")/.."

target="${CARGO_TARGET_DIR:-target}"
out="${1:-$target/fmus}"
triples=(x86_64-pc-windows-gnu aarch64-unknown-linux-gnu)
linkers=(x86_64-w64-mingw32-gcc aarch64-linux-gnu-gcc)

for l in "${linkers[@]}"; do
    command -v "$l" >/dev/null || {
        echo "build_fmus: the linker $l is missing (apt-get install gcc-mingw-w64-x86-64 gcc-aarch64-linux-gnu," \
            "or run scripts/setup-test-env.sh as root)" >&2
        exit 1
    }
done
if command -v rustup >/dev/null; then
    installed=$(rustup target list --installed)
    for t in "${triples[@]}"; do
        grep -qx "$t" <<<"$installed" || rustup target add "$t"
    done
fi

cargo build --release -q -p fmu-controller -p fmu-plant -p fmu-scenario -p uam --bin uam
"$target/release/uam" ssp --out "$out"
