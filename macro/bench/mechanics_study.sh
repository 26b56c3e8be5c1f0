#!/bin/bash
# Error against run time of the staggered mechanics (issue 13, docs/benchmarks.md):
# the constrained casting (examples/cast_constrained_bar.prm) to 150 s with
# probes every 5 s; the error is the largest difference of the strain-rate
# history d_xx(t) at the bar centre under the feeder (probe 0) from the
# finest run, relative to that run's largest |d_xx|. Also the cost of
# mechanics + feeding against the thermal model alone at the same macro step.
#   macro/bench/mechanics_study.sh build/bin/hottear OUT_DIR
set -euo pipefail
HOTTEAR=${1:?hottear}; OUT=${2:?output directory}
SCENE=$(dirname "$0")/../../examples/cast_constrained_bar.prm
mkdir -p "$OUT"
run() { # name cells step mechanics
  local start end
  start=$(date +%s.%N)
  "$HOTTEAR" cast "$SCENE" --set "Geometry/Cells across width=$2" --set "Time/Macro step=$3" \
    --set "Time/End time=150" --set "Time/Output interval=5" --set "Output/Write fields=false" \
    --set "Mechanics/Enabled=$4" --set "Feeding/Enabled=$4" --output "$OUT/$1" > "$OUT/$1.log"
  end=$(date +%s.%N)
  echo "$1 $2 $3 $4 $(echo "$end - $start" | bc)" >> "$OUT/times.txt"
}
rm -f "$OUT/times.txt"
run ref 8 0.625 true
for cells in 2 4 8; do
  for step in 5 2.5 1.25; do
    run "c${cells}_s${step}" "$cells" "$step" true
  done
done
# Cost: thermal alone and with mechanics + feeding, interleaved, 3 times each (medians).
for rep in 1 2 3; do
  for cells in 2 4 8; do
    run "thermal_c${cells}_r${rep}" "$cells" 2.5 false
    run "mech_c${cells}_r${rep}" "$cells" 2.5 true
  done
done
python3 - "$OUT" <<'PY'
import csv, sys
out = sys.argv[1]
def history(name):
    with open(f"{out}/{name}/probes.csv") as f:
        rows = list(csv.DictReader(f))
    return [float(r["probe0_strain_rate_xx_per_s"]) for r in rows]
ref = history("ref")
scale = max(abs(v) for v in ref)
times = {}
for line in open(f"{out}/times.txt"):
    name, cells, step, mech, wall = line.split()
    times[name] = (int(cells), float(step), mech, float(wall))
print("| cells across | macro step (s) | wall time (s) | error of d_xx(t) at the hot spot |")
print("|---|---|---|---|")
for name, (cells, step, mech, wall) in sorted(times.items(), key=lambda kv: (kv[1][0], -kv[1][1])):
    if not name.startswith("c"):
        continue
    h = history(name)
    err = max(abs(a - b) for a, b in zip(h, ref)) / scale
    print(f"| {cells} | {step} | {wall:.2f} | {err:.3g} |")
print(f"\nreference: 8 cells across, macro step 0.625 s, {times['ref'][3]:.2f} s; largest |d_xx| {scale:.3g} 1/s\n")
import statistics
print("| cells across | thermal alone (s, median of 3) | thermal + mechanics + feeding (s) | ratio |")
print("|---|---|---|---|")
for cells in (2, 4, 8):
    t = statistics.median(times[f"thermal_c{cells}_r{r}"][3] for r in (1, 2, 3))
    m = statistics.median(times[f"mech_c{cells}_r{r}"][3] for r in (1, 2, 3))
    print(f"| {cells} | {t:.2f} | {m:.2f} | {m / t:.2f} |")
PY
