#!/usr/bin/env bash
# The fmu_cosim_helix comparison as instruction counts (valgrind --tool=callgrind), which do
# not move with the machine's load the way criterion's wall-clock times do:
#
#   scripts/bench_instructions.sh
#
# prints the instructions of one 35 s helix natively (`uam_sim::runner::run`) and through
# both FMUs (the bench's `fmu_run`: the same loop via the `fmi` crate, every CSV column
# recorded at each row), their ratio, and the FMU path's overhead per row. Only the two functions are
# counted (`--toggle-collect`), so building the FMUs and loading them is not. Needs valgrind
# (`apt-get install valgrind`); takes about a minute and a half.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v valgrind >/dev/null || { echo "bench_instructions.sh: valgrind is not installed" >&2; exit 1; }
cargo build --release -q -p fmu-controller -p fmu-plant
bench=$(cargo bench -q -p uam --bench fmu_cosim_helix --no-run --message-format=json 2>/dev/null |
    sed -n 's/.*"executable":"\([^"]*fmu_cosim_helix[^"]*\)".*/\1/p' | tail -n 1)
[ -x "$bench" ] || { echo "bench_instructions.sh: no fmu_cosim_helix bench binary" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
count() { # $1 = native|fmu, $2 = function to count
    UAM_BENCH_ONCE=$1 valgrind --tool=callgrind --toggle-collect="$2" \
        --callgrind-out-file="$out/$1.out" "$bench" >"$out/$1.log" 2>&1
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$out/$1.log"
}
native=$(count native 'uam_sim::runner::run')
fmu=$(count fmu 'fmu_cosim_helix::fmu_run')
rows=$(sed -n 's/^fmu: \([0-9]*\) rows$/\1/p' "$out/fmu.log")
awk -v n="$native" -v f="$fmu" -v r="$rows" 'BEGIN {
    printf "| run | instructions | per row |\n|---|---|---|\n"
    printf "| native | %d | %.0f |\n", n, n / r
    printf "| FMUs | %d | %.0f |\n", f, f / r
    printf "| FMUs / native | %.3f | overhead %.0f per row |\n", f / n, (f - n) / r
}'
