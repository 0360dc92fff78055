#!/usr/bin/env bash
# scripts/reproduce.py end to end on the cheapest paper case (the cantilever at its ci tier): the
# estimate is printed before the runs, the report holds the case's figure, its metrics and its
# accuracy-cost front; a second invocation takes every finished run as it is (no run again) and
# calibrates its estimate on them.
#   reproduce_test.sh PYTHON MPSFEM OUT
set -u
python=$1 mpsfem=$2 out=$3
rm -rf "$out"
fail() { echo "FAIL: $*"; exit 1; }
"$python" scripts/reproduce.py --tier ci --cases cantilever,liao_3d --mpsfem "$mpsfem" --out "$out" > "$out.first.log" 2>&1 \
  || { tail -20 "$out.first.log"; fail "first reproduce failed"; }
grep -q "^| \*\*total\*\* |" "$out.first.log" || fail "no estimated total before the runs"
grep -q "fallback constants" "$out.first.log" || fail "a case never run here is not estimated from the fallback constants"
grep -q "liao_3d: not built" "$out.first.log" || fail "a case that is not built is not reported"
idx="$out/index.md"
[ -f "$idx" ] || fail "no index.md"
for want in "cantilever-ci/fig9_tip_deflection.png" "cantilever_front.png" "| passed |" "amplitude_rel_error" \
            "## What accuracy costs" "| liao_3d |"; do
  grep -qF "$want" "$idx" || fail "index.md lacks '$want'"
done
[ -s "$out/cantilever_front.png" ] || fail "no accuracy-cost front figure"
"$python" scripts/reproduce.py --tier ci --cases cantilever --mpsfem "$mpsfem" --out "$out" --checkpoint-every "10 min" \
  > "$out.second.log" 2>&1 \
  || { tail -20 "$out.second.log"; fail "second reproduce failed"; }
# the ci tier's 6 runs are 5: its 5 mm convergence level is the base run (validate runs it once)
runs=$(grep -c "finished before" "$out/cantilever-ci.log")
[ "$runs" -eq 5 ] || fail "the second reproduce ran again instead of taking the 5 finished runs ($runs taken)"
# the checkpoint interval reaches validate (a long reproduce on a machine that may be switched off)
tail -n +"$(grep -n '^\$ ' "$out/cantilever-ci.log" | tail -1 | cut -d: -f1)" "$out/cantilever-ci.log" | head -1 \
  | grep -q -- '--checkpoint-every 10 min' || fail "--checkpoint-every did not reach validate"
grep -q "5 measured run(s) of this case on this machine" "$out.second.log" || fail "the second estimate is not calibrated on the measured runs"
echo "ok: reproduce: report with figure, metrics and front; the second invocation took the 5 finished runs"
