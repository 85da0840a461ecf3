#!/usr/bin/env bash
# Browser end-to-end check: builds the page (trunk build --release), serves dist/ on a free
# 127.0.0.1 port, runs web/e2e.mjs in headless Chromium, stops the server. Exit code = result.
#
#   web/run-e2e.sh                      build + check
#   E2E_SKIP_BUILD=1 web/run-e2e.sh     check the dist/ that is there (check.sh builds it just before)
#   UPDATE_SCREENSHOTS=1 web/run-e2e.sh also write assets/screenshot-web.png
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

say() { printf '\033[1m[run-e2e]\033[0m %s\n' "$*" >&2; }

if [ ! -d web/node_modules/playwright-core ] || ! command -v trunk >/dev/null 2>&1; then
  scripts/install-tools.sh
fi

if [ "${E2E_SKIP_BUILD:-0}" != 1 ]; then
  say "web/build.sh (trunk build --release)"
  web/build.sh
fi
[ -f dist/index.html ] || { say "dist/index.html is missing: run web/build.sh"; exit 1; }

mkdir -p web/out
port_file="$(mktemp -u /tmp/dp-lab-e2e-port.XXXXXX)"
python3 web/serve.py dist 0 --quiet --port-file "$port_file" >web/out/server.log 2>&1 &
server_pid=$!
cleanup() {
  kill "$server_pid" 2>/dev/null || true
  wait "$server_pid" 2>/dev/null || true
  rm -f "$port_file"
}
trap cleanup EXIT

for _ in $(seq 100); do
  [ -s "$port_file" ] && break
  kill -0 "$server_pid" 2>/dev/null || { cat web/out/server.log >&2; say "the server did not start"; exit 1; }
  sleep 0.1
done
[ -s "$port_file" ] || { say "the server did not report its port in 10 s"; exit 1; }
port="$(cat "$port_file")"
say "serving dist/ on http://127.0.0.1:$port/ (pid $server_pid)"

status=0
node web/e2e.mjs "http://127.0.0.1:$port/" || status=$?
exit "$status"
