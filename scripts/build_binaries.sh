#!/usr/bin/env bash
# The shipped FMUs: cross-builds the cdylib for every FMI platform in the stripped `ship`
# profile, packages target/fmu/*.fmu with all three binaries and writes the SSP archives
# target/ssp/*.ssp. Called by scripts/run.sh and scripts/test.sh after setup.sh.
#
#   binaries/linux64   x86_64-unknown-linux-gnu, glibc 2.17 (manylinux2014)   cargo-zigbuild
#   binaries/win64     x86_64-pc-windows-gnu                                  cargo-zigbuild
#   binaries/darwin64  x86_64-apple-darwin + aarch64-apple-darwin, joined     rust-lld
#                      into one universal dylib with llvm-lipo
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

echo "== cross-build the FMU binaries (profile ship): linux64 and win64 with cargo-zigbuild"
cargo zigbuild --profile ship --lib \
    --target x86_64-unknown-linux-gnu.2.17 \
    --target x86_64-pc-windows-gnu

echo "== cross-build the FMU binaries (profile ship): darwin64 with rust-lld"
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
SDKROOT="$sdk" cargo build --profile ship --lib --target x86_64-apple-darwin --target aarch64-apple-darwin

bin_dir="$target_dir/fmu-binaries"
mkdir -p "$bin_dir"
linux64="$bin_dir/libcorobot_safety.so"
win64="$bin_dir/corobot_safety.dll"
darwin64="$bin_dir/libcorobot_safety.dylib"
cp "$target_dir/x86_64-unknown-linux-gnu/ship/libcorobot_safety.so" "$linux64"
cp "$target_dir/x86_64-pc-windows-gnu/ship/corobot_safety.dll" "$win64"
rm -f "$darwin64"
llvm-lipo-14 -create \
    "$target_dir/x86_64-apple-darwin/ship/libcorobot_safety.dylib" \
    "$target_dir/aarch64-apple-darwin/ship/libcorobot_safety.dylib" \
    -output "$darwin64"

echo "== package FMUs into target/fmu (linux64, win64, darwin64), and the two-human controllers"
cargo run --quiet --bin package_fmus -- --out target/fmu --humans 2 \
    --lib-linux64 "$linux64" --lib-win64 "$win64" --lib-darwin64 "$darwin64"

echo "== SSP archives into target/ssp"
(cd scripts && ../.venv/bin/python -m corobot.ssp_archive --fmu-dir ../target/fmu --out ../target/ssp)
