#!/usr/bin/env bash
# Writes scenarios/garage-ring-fleet.toml: a lot-gen ring garage of two-way aisles (4 rows
# of 10 perpendicular bays, two parking aisles, half taken, set up for the real car), ten
# cars arriving 5 s apart at the foot of the west aisle, and three parked cars leaving
# (from R1S1 and R2S5 in the first parking aisle, R3S9 in the second) down the same aisle,
# heading south against the arrivals; 600 s of simulated time.
#   scripts/garage-fleet-scenario.sh [AUTOPARK_BIN]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$here/target/release/autopark}"
tmp="$(mktemp -d)"
"$bin" lot-gen --rows 4 --spaces-per-row 10 --kind perpendicular --occupancy 0.5 \
  --two-way --real-car --out "$tmp/ring.toml" >/dev/null
python3 - "$tmp/ring.toml" "$here/scenarios/garage-ring-fleet.toml" <<'PY'
import sys
src, dst = sys.argv[1], sys.argv[2]
text = open(src).read()
text = text.replace('name = "garage-4x10-perpendicular"', 'name = "garage-ring-fleet"')
lines = []
for line in text.split("\n"):
    if line.startswith('description = "Generated'):
        line = ('description = "Many cars in a garage of several two-way aisles (lot-gen --rows 4 '
                '--spaces-per-row 10 --kind perpendicular --occupancy 0.5 --two-way --real-car, '
                'scripts/garage-fleet-scenario.sh): ten cars arrive 5 s apart at the foot of the west '
                'aisle while three parked cars leave down it, heading south"')
    if line == "cars = []":
        continue
    if line.startswith("max_time_s = "):
        line = "max_time_s = 600.0"
    lines.append(line)
text = "\n".join(lines).rstrip("\n") + "\n"
for i in range(10):
    text += ('\n[[cars]]\nid = "A%02d"\narrive_s = %.1f\n'
             'start = { x = -6.0, y = -12.8, theta_deg = 90.0 }\n' % (i + 1, 5.0 * i))
for j, space in enumerate(["R1S1", "R2S5", "R3S9"]):
    text += ('\n[[cars]]\nid = "L%d"\nleave = "%s"\ndepart_s = %.1f\n'
             'exit = { x = -7.5, y = -14.0, theta_deg = -90.0 }\n' % (j + 1, space, 10.0 * j + 2.0))
open(dst, "w").write(text)
PY
rm -rf "$tmp"
echo "wrote scenarios/garage-ring-fleet.toml"
