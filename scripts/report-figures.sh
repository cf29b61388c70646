#!/usr/bin/env bash
# Regenerates the README's screenshots of report.html with headless Chromium, each from
# the command the README names, so that they show what the code of the same commit writes:
#   docs/figures/report.png             autopark demo (the paper's movie 3), 1300 x 900
#   docs/figures/fleet-report.png       autopark run scenarios/garage-rush-hour.toml --banker, 1100 x 760
#   docs/figures/tpcap-case7-report.png autopark tpcap Case7.csv --plant ideal, 1400 x 1700
#                                       (TPCAP_DIR must hold Case7.csv; skipped otherwise)
# A page opens playing from its first step (the fleet report at the moment it picks), so
# each screenshot is the page as a user first sees it.
#
#   scripts/report-figures.sh [BIN]      # BIN defaults to target/release/autopark
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$here/target/release/autopark}"
[ -x "$bin" ] || (cd "$here" && cargo build -q --release -p autopark-cli)
browser="$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)"
[ -n "$browser" ] || { echo "report-figures: no chromium on PATH" >&2; exit 1; }
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
figs="$here/docs/figures"

shot() { # page.html WxH target.png
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars \
    --window-size="$2" --screenshot="$3" "file://$1" 2>/dev/null
  echo "wrote $3 ($2)"
}

"$bin" demo --out "$out/demo" > /dev/null
shot "$out/demo/report.html" 1300,900 "$figs/report.png"

"$bin" run "$here/scenarios/garage-rush-hour.toml" --banker --out "$out/rush" > /dev/null
shot "$out/rush/report.html" 1100,760 "$figs/fleet-report.png"

case7="${TPCAP_DIR:-}/Case7.csv"
if [ -f "$case7" ]; then
  "$bin" tpcap "$case7" --plant ideal --out "$out/case7" > /dev/null
  shot "$out/case7/report.html" 1400,1700 "$figs/tpcap-case7-report.png"
else
  echo "skipped tpcap-case7-report.png: set TPCAP_DIR to a folder holding Case7.csv" >&2
fi
