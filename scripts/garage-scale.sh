#!/usr/bin/env bash
# Time and peak memory of `autopark run` on generated garages of 10, 100, 1,000 and
# 10,000 spaces (two rows of parallel spaces along one aisle, 70 % taken, seed 1), on
# the ideal car and on the realistic one, and on the realistic one in the garage written
# for it (`lot-gen --real-car`: curvature reserve 0.2, 0.2 m from parked cars, park
# sensors), with /usr/bin/time. Prints a Markdown table.
#
#   scripts/garage-scale.sh [BIN]      # BIN: an autopark binary (default: release build)
#   SIZES="10 100 1000" scripts/garage-scale.sh
#   LAYOUT=ring scripts/garage-scale.sh   # ring garages of several one-way aisles:
#     perpendicular bays, 10 = 5 rows x 2, 100 = 4 x 25, 1,000 = 10 x 100 (5 parking
#     aisles), 10,000 = 20 x 500 (10 parking aisles)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$here/target/release/autopark}"
[ -x "$bin" ] || (cd "$here" && cargo build --release -q -p autopark-cli)
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
echo "| spaces | free | car | outcome | re-plans | guard stops | wall s | user s | peak MB | run.json MB |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for n in ${SIZES:-10 100 1000 10000}; do
  if [ "${LAYOUT:-one-aisle}" = ring ]; then
    case "$n" in 10) rows=5 ;; 100) rows=4 ;; 1000) rows=10 ;; 10000) rows=20 ;; *) rows=10 ;; esac
    gen=(--rows "$rows" --spaces-per-row $((n / rows)) --kind perpendicular)
  else
    gen=(--spaces-per-row $((n / 2)))
  fi
  "$bin" lot-gen "${gen[@]}" --out "$out/g$n.toml" > "$out/gen.txt"
  "$bin" lot-gen "${gen[@]}" --real-car --out "$out/g${n}real-car.toml" > /dev/null
  free="$(sed -E 's/.*, ([0-9]+) free.*/\1/' "$out/gen.txt")"
  for plant in ideal realistic real-car; do
    if [ "$plant" = real-car ]; then
      run=("$out/g${n}real-car.toml")   # the file's own [plant]: realistic, park sensors
    else
      run=("$out/g$n.toml" --plant "$plant")
    fi
    /usr/bin/time -f "%e %U %M" -o "$out/time.txt" "$bin" run "${run[@]}" \
      --out "$out/r$n$plant" > /dev/null
    read -r wall user kb < "$out/time.txt"
    python3 - "$out/r$n$plant/run.json" "$n" "$free" "$plant" "$wall" "$user" "$kb" <<'PY'
import json, os, sys
path, n, free, plant, wall, user, kb = sys.argv[1:]
r = json.load(open(path))
mb = os.path.getsize(path) / 1e6
print(f"| {n} | {free} | {plant} | {r['outcome']} | {r['replans']} | {r['guard_stops']} | {float(wall):.2f} | {float(user):.2f} | {int(kb) / 1024:.0f} | {mb:.1f} |")
PY
  done
done
