#!/usr/bin/env bash
# Installs the jam C library under PREFIX:
#   PREFIX/include/jam.h, jam.hpp          the C header and the C++17 wrapper
#   PREFIX/lib/libjam.so, libjam.a         the shared and the static library
#   PREFIX/lib/pkgconfig/jam.pc            pkg-config
#   PREFIX/lib/cmake/jam/                  CMake package: find_package(jam) -> jam::jam, jam::jam_static
#
# usage: capi/install.sh PREFIX [LIB_DIR]
# Without LIB_DIR it runs `cargo build --release --lib -p jam-capi` and takes the libraries
# from the target folder (CARGO_TARGET_DIR, else target/); with LIB_DIR it takes them there.
set -euo pipefail
[ $# -ge 1 ] && [ $# -le 2 ] || { sed -n '2,10p' "$0" >&2; exit 2; }
prefix=$(mkdir -p "$1" && cd "$1" && pwd)
capi=$(cd "$(dirname "$0")" && pwd)
if [ $# -eq 2 ]; then
  lib_dir=$2
else
  (cd "$capi/.." && cargo build --release --lib -p jam-capi)
  lib_dir=${CARGO_TARGET_DIR:-$capi/../target}/release
fi
version=$(sed -n 's/^version = "\(.*\)"$/\1/p' "$capi/Cargo.toml" | head -n 1)
# `cargo rustc --release -p jam-capi -- --print native-static-libs` on Linux.
native_static_libs="-lgcc_s -lutil -lrt -lpthread -lm -ldl -lc"

install -d "$prefix/include" "$prefix/lib/pkgconfig" "$prefix/lib/cmake/jam"
install -m 644 "$capi/include/jam.h" "$capi/include/jam.hpp" "$prefix/include/"
install -m 755 "$lib_dir/libjam.so" "$prefix/lib/"
install -m 644 "$lib_dir/libjam.a" "$prefix/lib/"
sed -e "s|@PREFIX@|$prefix|" -e "s|@VERSION@|$version|" \
    -e "s|@NATIVE_STATIC_LIBS@|$native_static_libs|" \
    "$capi/jam.pc.in" > "$prefix/lib/pkgconfig/jam.pc"
install -m 644 "$capi/cmake/jam-config.cmake" "$prefix/lib/cmake/jam/"
sed "s|@VERSION@|$version|" "$capi/cmake/jam-config-version.cmake.in" \
    > "$prefix/lib/cmake/jam/jam-config-version.cmake"
echo "installed jam $version under $prefix"
