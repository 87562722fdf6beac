#!/usr/bin/env bash
# Builds firmware/core for a Cortex-M4F with toolchains/arm-none-eabi.cmake and checks what
# docs/design.md section 4.3 asks of it: the library references no allocator, exception runtime
# or OS function, and the linked bare-metal image contains no heap (malloc, sbrk) and no exception
# tables.
# Usage: cortex_m_build.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source_dir=$1
build_dir=$2
if ! command -v arm-none-eabi-g++ >/dev/null; then
  echo "arm-none-eabi-g++ not found: run toolchains/install-dependencies.sh" >&2
  exit 1
fi
cmake -S "$source_dir" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=MinSizeRel \
  -DCMAKE_TOOLCHAIN_FILE="$source_dir/toolchains/arm-none-eabi.cmake" -DEP_WARNINGS_AS_ERRORS=ON \
  >"$build_dir.configure.log" 2>&1 || { cat "$build_dir.configure.log"; exit 1; }
cmake --build "$build_dir" --target ep_firmware_core ep_cortex_m_image
"$source_dir/tests/firmware/check_core_symbols.sh" "$build_dir/firmware/libep_firmware_core.a" \
  arm-none-eabi-nm
image="$build_dir/bin/ep_cortex_m_image.elf"
[ -f "$image" ] || image=$(find "$build_dir" -name 'ep_cortex_m_image.elf' | head -n 1)
heap=$(arm-none-eabi-nm "$image" | awk '{print $NF}' | grep -E '^(malloc|_malloc_r|free|_free_r|_sbrk|_sbrk_r|__cxa_throw|__cxa_allocate_exception|__gxx_personality_v0)$' || true)
if [ -n "$heap" ]; then
  echo "the Cortex-M image pulls in heap or exception support:"
  echo "$heap"
  exit 1
fi
tables=$(arm-none-eabi-objdump -h "$image" | grep -E '\.(ARM\.extab|gcc_except_table)' || true)
if [ -n "$tables" ]; then
  echo "the Cortex-M image has exception tables:"
  echo "$tables"
  exit 1
fi
arm-none-eabi-size "$image"
echo "Cortex-M4F image links with no heap and no exception tables"
