#!/usr/bin/env bash
# Two points of hydrostatic_plate's measured stability envelope (issue #19; README "Stability
# envelope"), at the ci resolution and the case's dt: the default scheme (IQN-ILS) at the case's
# plate (rho_s / rho_f = 2.7) must be classified stable; the serial staggered scheme (the paper's
# CSS) at a plate RHO_CSS, the first measured point outside its stable region, must be classified
# unstable, stopped by the added-mass alarm (its diagnostic in envelope.csv), with its probes ending
# where it stopped and holding no NaN. The same CSS point with the alarm off must run to its end and
# be classified unstable by the energy criterion instead (energy_created: the interface's account
# of the energy the partitioned step created, lib/scene/coupling_component.hpp).
#   envelope_test.sh MPSFEM PYTHON CASE OUT RHO_CSS END
set -u
mpsfem=$1 python=$2 case=$3 out=$4 rho_css=$5 end=$6
rm -rf "$out"
fail() { echo "FAIL: $*"; exit 1; }
"$mpsfem" sweep "$case" --tier ci --set "time.end=$end" --no-plots --stability --out "$out" \
  --vary "coupling.plate.scheme=iqn_ils,staggered" --vary "structure.plate.density=2700 kg/m^3,$rho_css" \
  > "$out.log" 2>&1 || { tail -30 "$out.log"; fail "the sweep exited non-zero"; }
"$mpsfem" sweep "$case" --tier ci --set "time.end=$end" --no-plots --stability --out "$out/no_alarm" \
  --set 'coupling.plate.scheme="staggered"' --set "structure.plate.density=$rho_css" \
  --vary "coupling.plate.alternation_limit=0" > "$out.no_alarm.log" 2>&1 || { tail -30 "$out.no_alarm.log"; fail "the sweep without the alarm exited non-zero"; }
"$python" - "$out" "$end" "$rho_css" <<'PY' || exit 1
import csv, math, os, sys
out, end = sys.argv[1], float(sys.argv[2].split()[0])
rows = list(csv.DictReader(open(os.path.join(out, "envelope.csv"))))
def row(scheme, density):
    for k, r in enumerate(rows):
        if r["coupling.plate.scheme"] == scheme and r["structure.plate.density"] == density:
            return k, r
    sys.exit(f"FAIL: no variant {scheme}, {density}")
_, ok = row("iqn_ils", "2700 kg/m^3")
if ok["class"] != "stable":
    sys.exit(f"FAIL: IQN-ILS at the case's plate is {ok['class']}: {ok['why']}")
k, bad = row("staggered", sys.argv[3])
if bad["class"] != "unstable" or "oscillates at the step's scale" not in bad["why"]:
    sys.exit(f"FAIL: CSS at {bad['structure.plate.density']} is {bad['class']} ({bad['why']}), not stopped by the added-mass alarm")
t = [float(r["time"]) for r in csv.DictReader(open(os.path.join(out, f"variant_{k}", "probes.csv")))]
vals = [float(v) for r in csv.DictReader(open(os.path.join(out, f"variant_{k}", "probes.csv"))) for v in r.values()]
if not t or t[-1] >= end - 1e-9:
    sys.exit(f"FAIL: the unstable run's probes run to {t[-1] if t else None} s: it did not stop")
if any(not math.isfinite(v) for v in vals):
    sys.exit("FAIL: the unstable run wrote a non-finite probe value")
quiet = list(csv.DictReader(open(os.path.join(out, "no_alarm", "envelope.csv"))))
if len(quiet) != 1 or quiet[0]["class"] != "unstable" or not quiet[0]["why"].startswith("energy_created = "):
    sys.exit(f"FAIL: CSS at {sys.argv[3]} without the alarm is not classified unstable by energy_created: {quiet}")
t2 = [float(r["time"]) for r in csv.DictReader(open(os.path.join(out, "no_alarm", "variant_0", "probes.csv")))]
if not t2 or t2[-1] < end - 1e-6:
    sys.exit(f"FAIL: CSS without the alarm stopped at {t2[-1] if t2 else None} s: expected it to run to its end")
print(f"ok: IQN-ILS stable ({ok['fluid_solves_per_step']} fluid solves per step); CSS at "
      f"{bad['structure.plate.density']} unstable, stopped at t = {t[-1]:.4f} s: {bad['why'][:160]}; "
      f"without the alarm it runs to {t2[-1]:.3f} s and is unstable by {quiet[0]['why']}")
PY
