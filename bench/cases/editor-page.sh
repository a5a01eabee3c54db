#!/usr/bin/env bash
# The editor's page benchmark (bench/editor-page.mjs): the built editor
# served by `vite preview` on a port of its own, Debian's Chromium, generated
# systems of 1,000 and 4,000 blocks beside the empty editor's frame rate.
# Prints JSON lines {"bench","metric","value","unit"}.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
port="${EDITOR_BENCH_PORT:-4188}"
if [ ! -f "$root/editor/dist/index.html" ]; then
  npm run build --workspace @usc/shared-schema >/dev/null
  npm run build --workspace @usc/editor >/dev/null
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
node "$root/bench/editor-page.mjs" "http://127.0.0.1:$port/" 8 32
