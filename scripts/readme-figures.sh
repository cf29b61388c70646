#!/usr/bin/env bash
# Prints every figure of the README's "Results" table, each with the command that made it,
# so that the README can be checked against the code of the same commit (and drift seen).
# Release build; about two minutes on two cores (the smallest-space bisection is most of it).
# ALL=1 also runs the 10000-run batch and every benchmark (about 15 minutes more). Figures of the Reliability and Performance
# sections take hours or an idle machine: their commands are printed, not run.
#
#   scripts/readme-figures.sh [BIN]      # BIN defaults to target/release/autopark
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$here/target/release/autopark}"
[ -x "$bin" ] || (cd "$here" && cargo build -q --release -p autopark-cli)
tpcap_dir="${TPCAP_DIR:-$here/../shared/benchmarks/tpcap}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

show() { printf '%-58s %s\n' "$1" "$2"; printf '%-58s   $ %s\n' "" "$3"; }

summary() { # run.json -> one line
  python3 - "$1" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print(f'{r["outcome"]} in {r["space"]}, {r["replans"]} re-plan(s), N_g {r["gear_changes"]}, '
      f'{r["length_m"]:.2f} m, {r["collisions"]} contact steps, '
      f'final {r["final_error_m"]*1000:.1f} mm / {r["final_error_deg"]:.2f} deg')
PY
}

cmd="autopark net --demo-case"
routes=$("$bin" net --demo-case --out "$out/net-demo" | grep -c -- '-> P5' || true)
show "demonstrative net (Figs. 9-12), car in P8: routes to P5" "$routes" "$cmd"

cmd="autopark net scenarios/paper-lot.toml"
"$bin" net "$here/scenarios/paper-lot.toml" --out "$out/net-lot" > "$out/net-lot.txt"
show "paper-lot net" "$(grep -E '^(places|transitions) \(' "$out/net-lot.txt" | sed 's/:.*//' | paste -sd' ') , $(grep '^reachable' "$out/net-lot.txt")" "$cmd"

for w in 1,1,1 1,10,1; do
  p=$("$bin" plan "$here/scenarios/paper-lot.toml" --weights "$w" --out "$out/plan-$w")
  show "GA weights $w on paper-lot" "$(echo "$p" | grep -E '^(space|length D|gear runs)' | sed 's/  */ /g' | paste -sd';')" "autopark plan scenarios/paper-lot.toml --weights $w"
done

cmd="autopark drive --start 20,30,-50 --goal 50,70,60"
d=$("$bin" drive --start 20,30,-50 --goal 50,70,60 --out "$out/drive")
show "goal seeking, unoptimised controller" "$(echo "$d" | grep -E '^(final error|E \(Eq. 17\))' | sed 's/  */ /g' | paste -sd';')" "$cmd"

cmd="autopark tune --generations 50"
t=$("$bin" tune --generations 50 --out "$out/tune")
show "GA tuning, population 20, 50 generations, seed 1" "$(echo "$t" | grep -E '^(before|after)' | sed 's/  */ /g' | paste -sd';')" "$cmd"

"$bin" paper --out "$out/paper" > /dev/null
python3 - "$out/paper/index.html" <<'PY'
import re, sys
html = open(sys.argv[1]).read()
row = re.search(r'<td>Fig\. 22</td>.*?</td><td>(.*?)</td>', html, re.S)
print(f'{"reverse tracking of the quintic (Fig. 22)":58s} {row.group(1) if row else "?"}')
print(f'{"":58s}   $ autopark paper (the Fig. 22 row of index.html)')
row = re.search(r'<td>Figs\. 6-7</td>.*?</td><td>(.*?)</td>', html, re.S)
print(f'{"regions of S2 in paper-single-space (Fig. 6), 0.1 m cells":58s} {row.group(1) if row else "?"}')
print(f'{"":58s}   $ autopark paper (the Figs. 6-7 row of index.html)')
PY
python3 - <<'PY'
# The reference quintic of the (8, 6.5) case: its largest curvature, by a dense scan of
# Eq. 8 on Eq. 6 (independent of the Rust code).
xe, ye = 8.0, 6.5
def d1(x): s = x / xe; return 30 * ye * s * s * (s - 1) ** 2 / xe
def d2(x): s = x / xe; return 60 * ye * s * (2 * s - 1) * (s - 1) / xe ** 2
k = max(abs(d2(x)) / (1 + d1(x) ** 2) ** 1.5 for x in (i * xe / 200000 for i in range(200001)))
print(f'{"largest curvature of the (8, 6.5) quintic":58s} {k:.3f} 1/m')
print(f'{"":58s}   $ python3 (Eq. 6 and Eq. 8, dense scan)')
PY

for sc in movie1-no-obstacle movie2-space-occupied-at-start movie3-space-taken-while-driving \
          mixed-lot mixed-movie3-bay-taken forward-bays paper-single-space; do
  "$bin" run "$here/scenarios/$sc.toml" --plant ideal --out "$out/$sc" > /dev/null
  show "$sc" "$(summary "$out/$sc/run.json")" "autopark run scenarios/$sc.toml"
done

# forward-bays with its target taken while driving.
f="$out/forward-bays-taken.toml"
{ cat "$here/scenarios/forward-bays.toml"; printf '\n[[events]]\nat_s = 4.0\noccupy = "G1"\n'; } > "$f"
"$bin" run "$f" --plant ideal --out "$out/forward-bays-taken" > /dev/null
show "forward-bays, G1 taken at 4 s" "$(summary "$out/forward-bays-taken/run.json")" "autopark run (forward-bays.toml + [[events]] at_s = 4.0, occupy = \"G1\")"

# Starts the paper's pieces cannot leave (the kernel's connect_k).
for start in "12.0 5.5 180.0" "14.0 4.5 90.0" "21.5 1.9 28.65"; do
  set -- $start
  f="$out/start-$1-$2.toml"
  python3 - "$here/scenarios/paper-lot.toml" "$f" "$1" "$2" "$3" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
x, y, th = sys.argv[3:6]
text = re.sub(r'\[start\]\nx = [^\n]*\ny = [^\n]*\ntheta_deg = [^\n]*',
              f'[start]\nx = {x}\ny = {y}\ntheta_deg = {th}', text)
open(sys.argv[2], 'w').write(text)
PY
  "$bin" run "$f" --plant ideal --out "$out/start-$1-$2" > /dev/null
  show "paper-lot from ($1, $2, $3 deg)" "$(summary "$out/start-$1-$2/run.json")" "autopark run (paper-lot.toml, [start] x = $1, y = $2, theta_deg = $3)"
done

for c in 1 2 3; do
  o=$("$bin" tpcap "$tpcap_dir/Case$c.csv" --plant ideal --out "$out/tpcap$c")
  sc=$(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(f'reached {d[\"reached\"]}, {d[\"collision_frames\"]} collision frames, exceeded {len(d[\"exceeded\"])}: {d[\"execution_s\"]:.2f} s, cost {d[\"cost\"]:.1f}, {d[\"gear_changes\"]} gear changes')" "$out/tpcap$c/score.json")
  show "TPCAP case $c" "$sc; $(echo "$o" | grep '^plan' | sed 's/  */ /g; s/, [0-9.]* ms//')" "autopark tpcap Case$c.csv --plant ideal"
done

fleet() { # fleet run.json -> one line
  python3 - "$1" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
done = sum(c["outcome"] in ("parked", "left") for c in r["cars"])
print(f'{done} of {len(r["cars"])} done, {r["collisions"]} contact steps, {r["deadlocks"]} deadlocks, '
      f'ends {r["end_s"]:.2f} s, {r["throughput_per_h"]:.1f} cars/h, '
      f'waiting p50 {r["waited_p50_s"]:.2f} s / p95 {r["waited_p95_s"]:.2f} s')
PY
}
for sc in garage-swap garage-rush-hour garage-ring-fleet; do
  for flag in "" --banker --no-reservation; do
    [ "$sc" = garage-rush-hour ] && [ "$flag" = --no-reservation ] && continue
    "$bin" run "$here/scenarios/$sc.toml" $flag --out "$out/$sc$flag" > /dev/null 2>&1 || true
    show "Many cars: $sc ${flag:-(reservation)}" "$(fleet "$out/$sc$flag/run.json")" \
      "autopark run scenarios/$sc.toml $flag"
  done
done
echo "  (the 1000-run fleet batches: autopark fleet-batch --runs 1000 --seed 1 [--banker] [--layout ring];"
echo "   garage sizes: scripts/garage-scale.sh)"

echo
echo "The smallest parallel space each family enters:"
echo "  $ cargo run --release -p autopark --example min_space"
(cd "$here" && cargo run -q --release -p autopark --example min_space)

if [ "${ALL:-}" != 1 ]; then
  echo
  echo "Reliability and Performance figures: run with ALL=1 (about 15 minutes; timings want"
  echo "an otherwise idle machine):"
  echo "  $ autopark batch scenarios/paper-lot.toml --runs 10000 --random-start --random-occupancy 0.5 --events-rate 0.3 --plant ideal"
  echo "  $ cargo bench --workspace"
  echo "and the real-car batches (1000 runs realistic and harsh, 200 per steering law)."
  exit 0
fi

echo
echo "The real car (guard off):"
lot="$here/scenarios/paper-lot-real-car.toml"
real=(--random-start --random-occupancy 0.5 --events-rate 0.3 --no-guard)
for p in realistic harsh; do
  echo "  $ autopark batch scenarios/paper-lot-real-car.toml --runs 1000 ${real[*]} --plant $p"
  "$bin" batch "$lot" --runs 1000 "${real[@]}" --plant "$p" \
    --out "$out/real-$p" 2>/dev/null | grep -E '^(parked|collisions|guard)' | sed 's/^/  /'
done
for law in fuzzy-ff rear-wheel ff pure-pursuit stanley fuzzy; do
  echo "  $ autopark batch scenarios/paper-lot-real-car.toml --runs 200 ${real[*]} --law $law"
  "$bin" batch "$lot" --runs 200 "${real[@]}" --law "$law" \
    --out "$out/law-$law" 2>/dev/null | grep -E '^(parked|collisions|final)' | sed 's/^/  /'
done
for p in realistic harsh ideal; do
  echo "  $ autopark track-bench scenarios/paper-lot-real-car.toml --plant $p --runs 200 --random-occupancy 0.5"
  "$bin" track-bench "$lot" --plant "$p" --runs 200 --random-occupancy 0.5 \
    --out "$out/track-bench-$p" 2>/dev/null | sed 's/^/  /'
done
echo "  $ autopark track-bench scenarios/paper-lot-real-car.toml --runs 200 --random-occupancy 0.5 --controller controllers/paper-unoptimised.fll --controllers fuzzy-ff"
"$bin" track-bench "$lot" --runs 200 --random-occupancy 0.5 --controllers fuzzy-ff \
  --controller "$here/controllers/paper-unoptimised.fll" --out "$out/track-bench-untuned" 2>/dev/null | sed 's/^/  /'
echo "  $ autopark batch scenarios/paper-lot.toml --runs 1000 ${real[*]} --curvature-reserve 0.2 (0.1 m from parked cars)"
"$bin" batch "$here/scenarios/paper-lot.toml" --runs 1000 "${real[@]}" --curvature-reserve 0.2 \
  --out "$out/real-margin-0.1" 2>/dev/null | grep -E '^(parked|collisions)' | sed 's/^/  /'
nobias="$out/paper-lot-real-car-no-bias.toml"
sed -e 's/^preset = "realistic"$/preset = "realistic"\nbias_m = 0.0\nbias_heading_deg = 0.0/' \
  -e "s|^file = \"../controllers/|file = \"$here/controllers/|" "$lot" > "$nobias"
echo "  $ autopark batch paper-lot-real-car.toml with [plant] bias_m = 0, bias_heading_deg = 0 --runs 1000 ${real[*]}"
"$bin" batch "$nobias" --runs 1000 "${real[@]}" --out "$out/real-no-bias" 2>/dev/null \
  | grep -E '^(parked|collisions)' | sed 's/^/  /'
sensors="$here/scenarios/paper-lot-park-sensors.toml"
echo "  $ autopark batch scenarios/paper-lot-park-sensors.toml --runs 1000 ${real[*]}"
"$bin" batch "$sensors" --runs 1000 "${real[@]}" --out "$out/park-sensors" 2>/dev/null \
  | grep -E '^(parked|collisions|guard|length|gear|final)' | sed 's/^/  /'
# The continuous-curvature family (the paper's quintic) against the arcs and their
# steering stops, on the same runs.
sensors_quintic="$out/paper-lot-park-sensors-quintic.toml"
sed -e 's/^family = "arcs"$/family = "quintic"/' \
  -e "s|^file = \"../controllers/|file = \"$here/controllers/|" "$sensors" > "$sensors_quintic"
echo "  $ autopark batch paper-lot-park-sensors.toml with [planner] family = \"quintic\" --runs 1000 ${real[*]}"
"$bin" batch "$sensors_quintic" --runs 1000 "${real[@]}" --out "$out/park-sensors-quintic" 2>/dev/null \
  | grep -E '^(parked|collisions|length|gear|final)' | sed 's/^/  /'
sensors_harsh="$out/paper-lot-park-sensors-harsh.toml"
sed -e 's/^preset = "realistic"$/preset = "harsh"/' -e '/^slot_noise/d' \
  -e "s|^file = \"../controllers/|file = \"$here/controllers/|" "$sensors" > "$sensors_harsh"
echo "  $ autopark batch paper-lot-park-sensors.toml with [plant] preset = \"harsh\" (its sensor noise) --runs 1000 ${real[*]}"
"$bin" batch "$sensors_harsh" --runs 1000 "${real[@]}" --out "$out/park-sensors-harsh" 2>/dev/null \
  | grep -E '^(parked|collisions|guard)' | sed 's/^/  /'
for c in "" "--controller $here/controllers/paper-unoptimised.fll"; do
  echo "  $ autopark batch scenarios/paper-lot-real-car.toml --runs 500 --seed 2 ${real[*]} ${c:+--controller paper-unoptimised.fll}"
  "$bin" batch "$lot" --runs 500 --seed 2 "${real[@]}" $c --out "$out/real-seed2" 2>/dev/null \
    | grep -E '^(parked|collisions)' | sed 's/^/  /'
  echo "  $ autopark track-bench scenarios/paper-lot-real-car.toml --runs 200 --seed 2 --random-occupancy 0.5 --controllers fuzzy-ff,rear-wheel ${c:+--controller paper-unoptimised.fll}"
  "$bin" track-bench "$lot" --runs 200 --seed 2 --random-occupancy 0.5 --controllers fuzzy-ff,rear-wheel $c \
    --out "$out/track-bench-seed2" 2>/dev/null | sed -n '3,4p' | sed 's/^/  /'
done
for k in 1 2 3; do
  echo "  $ autopark tpcap Case$k.csv --plant ideal && autopark tpcap-score Case$k.csv solution.csv"
  "$bin" tpcap "$tpcap_dir/Case$k.csv" --plant ideal --out "$out/tpcap-ideal$k" > /dev/null
  "$bin" tpcap-score "$tpcap_dir/Case$k.csv" "$out/tpcap-ideal$k/solution.csv" --out "$out/tpcap-ideal$k" \
    | grep -E '^(terminal|collisions|TPCAP|limit)' | sed 's/^/  /'
done
echo "  $ autopark tune scenarios/paper-lot-real-car.toml --plant realistic --population 20 --generations 20 --variations 16 --controller controllers/paper-unoptimised.fll"
"$bin" tune "$lot" --plant realistic --population 20 --generations 20 --variations 16 \
  --controller "$here/controllers/paper-unoptimised.fll" --out "$out/tune-realistic" | sed 's/^/  /'

echo
echo "TPCAP: the 200-case hard set, and every case of TPCAP_ALL (a folder of Case*.csv) when set:"
echo "  $ autopark tpcap-gen --count 200 --seed 1 && autopark tpcap --all out/hard --plant ideal"
"$bin" tpcap-gen --out "$out/hard" --count 200 --seed 1 > /dev/null
tpcap_table() { # folder of an --all run -> clean count, execution total, planning median/p95/max
  python3 - "$1" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/tpcap.csv")))
ok = [r for r in rows if not r["error"]]
clean = [r for r in ok if r["reached"] == "true" and r["collision_frames"] == "0" and not r["exceeded"]]
pm = sorted(float(r["planning_ms"]) for r in ok)
print(f"  {len(clean)} of {len(rows)} clean; execution {sum(float(r['execution_s']) for r in ok):.1f} s over {len(ok)} solved; "
      f"planning median {statistics.median(pm):.0f} ms, p95 {pm[int(0.95 * len(pm))]:.0f} ms, max {pm[-1]:.0f} ms; "
      f"{sum(int(r['runs_as_searched']) for r in ok)} runs kept as searched")
for r in rows:
    if r["error"]:
        print(f"  {r['case']}: {r['error']}")
PY
}
"$bin" tpcap --all "$out/hard" --plant ideal --out "$out/hard-solved" > /dev/null 2>&1 || true
tpcap_table "$out/hard-solved"
if [ -n "${TPCAP_ALL:-}" ]; then
  echo "  $ autopark tpcap --all \$TPCAP_ALL --plant ideal"
  "$bin" tpcap --all "$TPCAP_ALL" --plant ideal --out "$out/tpcap-all" > /dev/null 2>&1 || true
  tpcap_table "$out/tpcap-all"
  echo "  the README's table (scripts/tpcap-table.py, today's from docs/figures/tpcap-today.csv):"
  python3 "$here/scripts/tpcap-table.py" "$out/tpcap-all" | sed 's/^/  /'
fi

echo
echo "Garage sizes (time and memory want an otherwise idle machine):"
echo "  $ SIZES=\"10 100 1000\" scripts/garage-scale.sh"
SIZES="10 100 1000" "$here/scripts/garage-scale.sh" "$bin" | sed 's/^/  /'
echo "  $ LAYOUT=ring SIZES=\"10 100 1000\" scripts/garage-scale.sh"
LAYOUT=ring SIZES="10 100 1000" "$here/scripts/garage-scale.sh" "$bin" | sed 's/^/  /'

echo
echo "Reliability:"
echo "  $ autopark batch scenarios/paper-lot.toml --runs 10000 --random-start --random-occupancy 0.5 --events-rate 0.3 --plant ideal"
"$bin" batch "$here/scenarios/paper-lot.toml" --runs 10000 --random-start --random-occupancy 0.5 \
  --events-rate 0.3 --plant ideal --out "$out/batch" 2>/dev/null | sed 's/^/  /'

echo
echo "Performance (criterion means):"
echo "  $ cargo bench --workspace"
(cd "$here" && cargo bench --workspace 2>/dev/null) | awk '
  /^[A-Za-z0-9_\/ .()-]+$/ && !/^(Benchmarking|Found|Gnuplot|running|test )/ { name = $0 }
  /time: *\[/ { sub(/^ +/, ""); print "  " (name != "" ? name ": " : "") $0; name = "" }'
