#!/usr/bin/env bash
# Build the controller's C library (release) and install it under PREFIX:
#   PREFIX/include/uam_controller.h
#   PREFIX/lib/libuam_controller.{so,a}
#   PREFIX/lib/pkgconfig/uam_controller.pc, uam_controller-static.pc
#   PREFIX/lib/cmake/uam_controller/uam_controllerConfig{,Version}.cmake
#
# Usage: scripts/capi_install.sh PREFIX
# Environment: CARGO_TARGET_DIR as for cargo; UAM_CAPI_LIBDIR=DIR installs the
# libraries already built in DIR instead of building (used by the tests).
set -euo pipefail

if [ $# -ne 1 ] || [ -z "$1" ]; then
    echo "usage: $0 PREFIX" >&2
    exit 2
fi
root="$(cd "$(dirname "$0")/.." && pwd)"
mkdir -p "$1"
prefix="$(cd "$1" && pwd)"
capi="$root/crates/uam-capi"
header="$root/include/uam_controller.h"

if [ -n "${UAM_CAPI_LIBDIR:-}" ]; then
    libdir_src="$UAM_CAPI_LIBDIR"
else
    cargo build --manifest-path "$root/Cargo.toml" -p uam-capi --release --lib
    libdir_src="${CARGO_TARGET_DIR:-$root/target}/release"
fi
for f in libuam_controller.a libuam_controller.so; do
    [ -f "$libdir_src/$f" ] || { echo "$libdir_src/$f not found" >&2; exit 1; }
done

# The version comes from the generated header (itself from the crate version).
version="$(sed -n 's/^#define UAM_VERSION_STRING "\(.*\)"$/\1/p' "$header")"
[ -n "$version" ] || { echo "no UAM_VERSION_STRING in $header" >&2; exit 1; }

# System libraries a static Rust library needs, as rustc reports them.
probe="$(mktemp -d)"
trap 'rm -rf "$probe"' EXIT
: > "$probe/empty.rs"
native="$(rustc --crate-type staticlib --crate-name probe -o "$probe/libprobe.a" "$probe/empty.rs" \
    --print native-static-libs 2>&1 | sed -n 's/.*native-static-libs: //p' | head -n 1)" || true
[ -n "$native" ] || native="-lgcc_s -lutil -lrt -lpthread -lm -ldl -lc"
cmake_native="$(echo "$native" | sed 's/-l//g; s/ \+/;/g')"

install -d "$prefix/include" "$prefix/lib/pkgconfig" "$prefix/lib/cmake/uam_controller"
install -m 644 "$header" "$prefix/include/"
install -m 644 "$libdir_src/libuam_controller.a" "$prefix/lib/"
install -m 755 "$libdir_src/libuam_controller.so" "$prefix/lib/"

subst() {
    sed -e "s|@PREFIX@|$prefix|g" -e "s|@VERSION@|$version|g" \
        -e "s|@NATIVE_STATIC_LIBS@|$native|g" -e "s|@CMAKE_NATIVE_STATIC_LIBS@|$cmake_native|g" "$1" > "$2"
}
subst "$capi/pkgconfig/uam_controller.pc.in" "$prefix/lib/pkgconfig/uam_controller.pc"
subst "$capi/pkgconfig/uam_controller-static.pc.in" "$prefix/lib/pkgconfig/uam_controller-static.pc"
subst "$capi/cmake/uam_controllerConfig.cmake.in" "$prefix/lib/cmake/uam_controller/uam_controllerConfig.cmake"
subst "$capi/cmake/uam_controllerConfigVersion.cmake.in" \
    "$prefix/lib/cmake/uam_controller/uam_controllerConfigVersion.cmake"

echo "installed uam_controller $version under $prefix"
