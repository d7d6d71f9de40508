#!/usr/bin/env bash
# Fails listing every tracked C++ file that clang-format would change. Usage: check_format.sh CF
set -uo pipefail
CF="${1:-clang-format}"
files=$(git ls-files '*.cc' '*.h' 2>/dev/null || find core client proto tests bench -name '*.cc' -o -name '*.h')
bad=0
for f in $files; do
  if ! "$CF" --dry-run -Werror "$f" >/dev/null 2>&1; then echo "not formatted: $f"; bad=1; fi
done
[ "$bad" -eq 0 ] && echo "all $(echo "$files" | wc -w) files formatted"
exit "$bad"
