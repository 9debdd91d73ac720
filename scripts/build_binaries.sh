#!/usr/bin/env bash
# The shipped FMUs: cross-builds the cdylib for every FMI platform in the stripped `ship`
# profile, once exporting only fmi2* (feature fmi2) and once only fmi3* (feature fmi3),
# packages target/fmu/*.fmu (FMI 2.0) and target/fmu3/*.fmu (FMI 3.0) with all their
# binaries and writes the SSP archives target/ssp/*.ssp. Called by scripts/run.sh and
# scripts/test.sh after setup.sh.
#
#   binaries/linux64   x86_64-unknown-linux-gnu, glibc 2.17 (manylinux2014)   cargo-zigbuild
#   binaries/win64     x86_64-pc-windows-gnu                                  cargo-zigbuild
#   binaries/darwin64  x86_64-apple-darwin + aarch64-apple-darwin, joined     rust-lld
#                      into one universal dylib with llvm-lipo
#
# FMI 3.0 names them x86_64-linux, x86_64-windows, and x86_64-darwin and aarch64-darwin
# (the universal dylib in both).
#
# zig comes from PyPI's ziglang (in .venv). macOS is linked by rustc's own rust-lld rather than
# zig, whose Mach-O linker ignores rustc's exported-symbols list and would export every Rust
# symbol; the only SDK file the link needs, libSystem.tbd, is the one zig ships.
#
# SOURCE_DATE_EPOCH (default: the time of the last commit) becomes generationDateAndTime.
# Runnable from any cwd.
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"
target_dir="${CARGO_TARGET_DIR:-$repo_root/target}"
# cargo-zigbuild runs zig as `python3 -m ziglang` when no zig is on PATH.
export PATH="$repo_root/.venv/bin:$PATH"
SOURCE_DATE_EPOCH="${SOURCE_DATE_EPOCH:-$(git log -1 --format=%ct)}"
export SOURCE_DATE_EPOCH

# Both FMI versions build into the same target directory, one after the other, and their
# libraries are copied out after each build: the features only change this crate, so the
# dependencies are built once for both (CI has little disk), and neither copy is overwritten.
sdk="$target_dir/macos-sdk"
zig_lib="$(python3 -c 'import ziglang, pathlib; print(pathlib.Path(ziglang.__file__).parent / "lib")')"
mkdir -p "$sdk/usr/lib"
cp "$zig_lib/libc/darwin/libSystem.tbd" "$sdk/usr/lib/libSystem.tbd"
ln -sf libSystem.tbd "$sdk/usr/lib/libc.tbd"   # as on macOS, libc and libm are libSystem
ln -sf libSystem.tbd "$sdk/usr/lib/libm.tbd"
for arch in x86_64 aarch64; do
    var="$(echo "$arch" | tr a-z A-Z)_APPLE_DARWIN"
    export "CARGO_TARGET_${var}_LINKER=rust-lld"
    export "CARGO_TARGET_${var}_RUSTFLAGS=-C linker-flavor=ld64.lld"
done

# build_libs FEATURE: the three shipped libraries exporting only FEATURE's functions, copied
# to $target_dir/fmu-binaries/FEATURE/.
build_libs() {
    local feature="$1"
    local features=(--no-default-features --features "$feature")
    echo "== cross-build the $feature binaries (profile ship): linux64 and win64 with cargo-zigbuild"
    cargo zigbuild --profile ship --lib "${features[@]}" \
        --target x86_64-unknown-linux-gnu.2.17 \
        --target x86_64-pc-windows-gnu
    echo "== cross-build the $feature binaries (profile ship): darwin64 with rust-lld"
    SDKROOT="$sdk" cargo build --profile ship --lib "${features[@]}" \
        --target x86_64-apple-darwin --target aarch64-apple-darwin
    local dir="$target_dir/fmu-binaries/$feature"
    mkdir -p "$dir"
    cp "$target_dir/x86_64-unknown-linux-gnu/ship/libcorobot_safety.so" "$dir/libcorobot_safety.so"
    cp "$target_dir/x86_64-pc-windows-gnu/ship/corobot_safety.dll" "$dir/corobot_safety.dll"
    rm -f "$dir/libcorobot_safety.dylib"
    llvm-lipo-14 -create \
        "$target_dir/x86_64-apple-darwin/ship/libcorobot_safety.dylib" \
        "$target_dir/aarch64-apple-darwin/ship/libcorobot_safety.dylib" \
        -output "$dir/libcorobot_safety.dylib"
}

# package FEATURE OPTION...: package_fmus with FEATURE's libraries and the given options.
package() {
    local dir="$target_dir/fmu-binaries/$1"
    shift
    cargo run --quiet --bin package_fmus -- "$@" \
        --lib-linux64 "$dir/libcorobot_safety.so" --lib-win64 "$dir/corobot_safety.dll" \
        --lib-darwin64 "$dir/libcorobot_safety.dylib"
}

build_libs fmi2
build_libs fmi3

echo "== package FMI 2.0 FMUs into target/fmu (linux64, win64, darwin64), and the two-human controllers"
package fmi2 --out target/fmu --humans 2

echo "== package FMI 3.0 FMUs into target/fmu3 (x86_64-linux, x86_64-windows, x86_64-darwin, aarch64-darwin)"
package fmi3 --fmi3 --out target/fmu3

echo "== SSP archives into target/ssp"
(cd scripts && ../.venv/bin/python -m corobot.ssp_archive --fmu-dir ../target/fmu --out ../target/ssp)
