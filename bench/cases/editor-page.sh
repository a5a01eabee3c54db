#!/usr/bin/env bash
# The editor's page benchmark (bench/editor-page.mjs): the built editor
# served by `vite preview` on a port of its own, Debian's Chromium, generated
# systems of 1,000 and 4,000 blocks beside the empty editor's frame rate.
# Prints JSON lines {"bench","metric","value","unit",...} (each figure with
# its target and the empty editor's frame rates of the same run).
#   bash bench/cases/editor-page.sh [BUILD_DIR]   (alone; BUILD_DIR is not needed)
#   make bench CASES=editor-page                  (its rows replaced in bench/results.json)
# EDITOR_BENCH_SIZES: the leaf block counts (default "8 32": 1,000 and 4,000 blocks).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
port="${EDITOR_BENCH_PORT:-4188}"
cd "$root"
[ -d node_modules/playwright-core ] || npm ci >&2
# The editor is built again when a source is newer than the build (the benchmark measures the code as it is).
dist="$root/editor/dist/index.html"
if [ ! -f "$dist" ] || [ -n "$(find editor/src editor/index.html shared-schema/src -newer "$dist" -type f -print -quit)" ]; then
  echo "editor-page: building the editor" >&2
  npm run build --workspace @usc/shared-schema >&2
  npm run build --workspace @usc/editor >&2
fi
cd "$root/editor"
# In a session of its own, so that the whole server (npx/vite and what it starts) goes at the end.
setsid "$root/node_modules/.bin/vite" preview --port "$port" --strictPort --bypass-lock >/dev/null 2>&1 &
server=$!
trap 'kill -- -"$server" 2>/dev/null || true' EXIT
for _ in $(seq 1 100); do
  if node -e "fetch('http://127.0.0.1:$port/').then((r) => process.exit(r.ok ? 0 : 1), () => process.exit(1))"; then break; fi
  sleep 0.2
done
# shellcheck disable=SC2086 # the sizes are words
node "$root/bench/editor-page.mjs" "http://127.0.0.1:$port/" ${EDITOR_BENCH_SIZES:-8 32}
