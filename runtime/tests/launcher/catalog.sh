#!/usr/bin/env bash
# catalog.sh: the block catalog of every module in the build tree.
#   catalog.sh write FILE   writes it (`cmake --build BUILD --target catalog`
#                           writes examples/catalog.json this way)
#   catalog.sh check FILE   fails when FILE differs from it (a stale commit)
# Uses `ubx-modinfo -json` over every module, sorted by import name.
set -euo pipefail
. "$(dirname "$0")/lib.sh"
mode="$1"
file="$2"
mods=()
for so in "$UBX_BUILD"/lib/ubx/modules/*.so; do
  n="$(basename "$so" .so)"
  mods+=("$n")
done
[ "${#mods[@]}" -gt 0 ] || fail "no modules under $UBX_BUILD/lib/ubx/modules"
UBX_MODULES="$UBX_BUILD/lib/ubx/modules" "$UBX_BUILD/bin/ubx-modinfo" -json "${mods[@]}" >"$TMP/catalog.json"
case "$mode" in
  write) cp "$TMP/catalog.json" "$file" ;;
  check)
    if ! cmp -s "$TMP/catalog.json" "$file"; then
      diff "$file" "$TMP/catalog.json" | head -20 >&2 || true
      fail "$file is stale: regenerate it with 'cmake --build build --target catalog' and commit it"
    fi
    echo "catalog: $file is up to date (${#mods[@]} modules)" ;;
  *) fail "usage: catalog.sh write|check FILE" ;;
esac
