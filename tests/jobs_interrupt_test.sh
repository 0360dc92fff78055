#!/usr/bin/env bash
# validate --jobs 2 stopped by SIGTERM while runs are still waiting to start: the running runs
# leave their checkpoints, the command exits 130 at once (session 12: it waited for ever on the runs
# it was no longer going to start), and --restart --jobs 2 finishes the validate.
#   jobs_interrupt_test.sh MPSFEM CASE WORK
set -u
mpsfem=$1 case=$2 work=$3
rm -rf "$work" && mkdir -p "$work/refs/tiny"
printf "t,y\n0,0\n0.3,0.001\n0.6,0\n" > "$work/refs/tiny/curve.csv"
fail() { echo "FAIL: $*"; exit 1; }
# 20 s of simulated time: each of the three runs takes several seconds on one thread
args=(validate "$case" --no-plots --reference-dir "$work/refs" --set 'time.end="20 s"')
"$mpsfem" "${args[@]}" --out "$work/out" --jobs 2 > "$work/first.log" 2>&1 &
pid=$!
# Signal once a run is stepping (its probes.csv has a data row), not after a fixed sleep: under a
# loaded machine a fixed 2 s could fall before any run had started, and no run then had a
# checkpoint to leave (session 23). The third run is still waiting for a slot then.
started=0
for i in $(seq 1 600); do
  for f in "$work"/out/*/probes.csv "$work"/out/*/*/probes.csv; do
    [ -f "$f" ] && [ "$(wc -l < "$f")" -ge 2 ] && started=1
  done
  [ $started -eq 1 ] && break
  kill -0 $pid 2>/dev/null || break
  sleep 0.1
done
[ $started -eq 1 ] || { kill -9 $pid 2>/dev/null; cat "$work/first.log"; fail "no run started stepping within 60 s"; }
kill -TERM $pid
for i in $(seq 1 100); do kill -0 $pid 2>/dev/null || break; sleep 0.2; done
if kill -0 $pid 2>/dev/null; then kill -9 $pid; fail "validate --jobs 2 did not stop within 20 s of SIGTERM"; fi
wait $pid; rc=$?
[ $rc -eq 130 ] || { cat "$work/first.log"; fail "exit $rc after SIGTERM, expected 130"; }
n=$(ls "$work"/out/*/checkpoint.h5 "$work"/out/*/*/checkpoint.h5 2>/dev/null | wc -l)
[ "$n" -ge 1 ] || { cat "$work/first.log"; fail "no run left a checkpoint"; }
"$mpsfem" "${args[@]}" --restart "$work/out" --jobs 2 > "$work/second.log" 2>&1 \
  || { tail -30 "$work/second.log"; fail "--restart --jobs 2 did not finish the validate"; }
grep -q "restarted from" "$work/second.log" || fail "--restart did not continue a checkpoint"
echo "ok: SIGTERM stopped validate --jobs 2 with $n checkpoint(s); --restart finished it"
