#!/usr/bin/env bash
# firmware/core must run without a heap, exceptions, RTTI or an OS (docs/design.md section 4): its
# library may reference only the maths and memory functions below. Anything else it needs from
# outside (malloc, operator new, __cxa_throw, typeinfo, pthread, clock_gettime, ...) fails.
# The sines and cosines are the calibration plan's references (shared/calibration): pure maths,
# from libm on Linux and newlib on a Cortex-M.
# Usage: check_core_symbols.sh LIBRARY.a [NM]
set -euo pipefail
library=${1:?usage: check_core_symbols.sh LIBRARY.a [NM]}
nm_tool=${2:-nm}
allowed='^(ldexp|ldexpf|lround|lroundf|sqrt|sqrtf|fabs|fabsf|sinf|cosf|sincosf|memcpy|memmove|memset|memcmp|__aeabi_[a-z0-9_]+)$'
undefined=$("$nm_tool" --undefined-only "$library" | awk 'NF >= 2 && $1 == "U" { print $2 }' | sort -u)
bad=$(printf '%s\n' "$undefined" | grep -Ev "$allowed" | grep -v '^$' || true)
if [ -n "$bad" ]; then
  echo "firmware/core references functions it must not use:"
  printf '%s\n' "$bad" | c++filt
  exit 1
fi
echo "firmware/core references only: $(printf '%s ' $undefined)"
