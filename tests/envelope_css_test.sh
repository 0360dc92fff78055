#!/usr/bin/env bash
# The staggered scheme's boundary on a case's measured stability envelope (issue #19; the case's
# README "Stability envelope"), at the ci resolution: CSS with a structure of density RHO_OUT, the
# heaviest measured outside its stable region, must be classified unstable, stopped by the
# added-mass alarm, its probes ending where it stopped and holding no NaN; with RHO_IN, the
# lightest measured inside, it must run to its end and be classified stable (no alarm, every gate
# and the energy criterion passing). IN_CLASSES (default "stable") widens that to "stable,wrong"
# for a case whose ci tier fails an accuracy gate whatever the scheme (liao_2d's peak times): the
# point must still finish without an alarm and pass every stability criterion (those make it
# "unstable"). RHO_IN "none": the case has no measured stable point for CSS (antoci_gate: CSS holds
# at no density up to 40x); only the outside point is run.
#   envelope_css_test.sh MPSFEM PYTHON CASE OUT COUPLING STRUCTURE RHO_OUT RHO_IN [IN_CLASSES]
set -u
mpsfem=$1 python=$2 case=$3 out=$4 coupling=$5 structure=$6 rho_out=$7 rho_in=$8 in_classes=${9:-stable}
rm -rf "$out"
densities=$rho_out; [[ $rho_in != none ]] && densities="$rho_out,$rho_in"
"$mpsfem" sweep "$case" --tier ci --no-plots --stability --out "$out" --set "coupling.$coupling.scheme=\"staggered\"" \
  --vary "structure.$structure.density=$densities" > "$out.log" 2>&1 || { tail -30 "$out.log"; echo "FAIL: the sweep exited non-zero"; exit 1; }
"$python" - "$out" "$rho_out" "$rho_in" "$in_classes" <<'PY' || exit 1
import csv, math, os, sys
out, rho_out, rho_in, in_classes = sys.argv[1:5]
rows = list(csv.DictReader(open(os.path.join(out, "envelope.csv"))))
expected = 1 if rho_in == "none" else 2
if len(rows) != expected:
    sys.exit(f"FAIL: {len(rows)} variants in envelope.csv, expected {expected}")
bad, ok = rows[0], (rows[1] if expected == 2 else None)
if bad["class"] != "unstable" or "oscillates at the step's scale" not in bad["why"]:
    sys.exit(f"FAIL: CSS at {rho_out} is {bad['class']} ({bad['why'][:300]}), not stopped by the added-mass alarm")
probes = list(csv.DictReader(open(os.path.join(out, "variant_0", "probes.csv"))))
if any(not math.isfinite(float(v)) for r in probes for v in r.values()):
    sys.exit("FAIL: the unstable run wrote a non-finite probe value")
report = f"ok: CSS at {rho_out} unstable, stopped at t = {float(probes[-1]['time']):.4f} s: {bad['why'][:120]}"
if ok is not None:
    if ok["class"] not in in_classes.split(","):
        sys.exit(f"FAIL: CSS at {rho_in} is {ok['class']} (allowed: {in_classes}): {ok['why'][:300]}")
    report += f"; at {rho_in} {ok['class']} ({ok['steps']} steps{'; ' + ok['why'][:200] if ok['why'] else ''})"
print(report)
PY
