#!/usr/bin/env bash
# Runs every test of the project. This is the README's test command and what
# .ci/run calls. Heavy tests are built in release.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --workspace --release
