#!/usr/bin/env bash
# Writes scenarios/garage-ring-space-taken.toml: a lot-gen ring garage (4 rows of 10
# perpendicular bays, two one-way parking aisles) with every space taken but R2S5 (first
# aisle) and R4S9 (second), R2S5 taken at 14 s while the car drives to it.
#   scripts/garage-ring-scenario.sh [AUTOPARK_BIN]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$here/target/release/autopark}"
tmp="$(mktemp -d)"
"$bin" lot-gen --rows 4 --spaces-per-row 10 --kind perpendicular --occupancy 0 --out "$tmp/ring.toml" >/dev/null
python3 - "$tmp/ring.toml" "$here/scenarios/garage-ring-space-taken.toml" <<'PY'
import re, sys
src, dst = sys.argv[1], sys.argv[2]
out, cur = [], None
for line in open(src).read().split("\n"):
    m = re.match(r'id = "(R\d+S\d+)"', line)
    if m:
        cur = m.group(1)
    if line.startswith("occupied = ") and cur:
        line = "occupied = %s" % ("false" if cur in ("R2S5", "R4S9") else "true")
    if line == "events = []":
        line = 'events = [{ at_s = 14.0, occupy = "R2S5" }]'
    if line.startswith("curvature_reserve = "):
        line = "curvature_reserve = 0.2"
    if line.startswith("name = \"garage-4x10"):
        line = 'name = "garage-ring-space-taken"'
    if line.startswith("description = \"Generated"):
        line = ('description = "A garage of two one-way parking aisles in a ring (lot-gen --rows 4 '
                '--spaces-per-row 10 --kind perpendicular, scripts/garage-ring-scenario.sh): two spaces free; '
                'the one in the first aisle is taken at 14 s while the car drives to it, and the kernel '
                're-plans round the ring to the other"')
    out.append(line)
open(dst, "w").write("\n".join(out))
PY
rm -rf "$tmp"
echo "wrote scenarios/garage-ring-space-taken.toml"
