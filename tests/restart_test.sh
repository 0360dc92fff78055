#!/usr/bin/env bash
# A run continued from its checkpoint gives the run it would have been: a run of 2N steps, and a
# run stopped at N steps (or interrupted, or killed after an interval checkpoint) and continued
# with --restart, must write the same probes.csv, byte for byte, and the same results.h5 records.
# Bit-for-bit because the checkpoint holds every state a step reads (lib/scene/scene_simulation.cpp,
# archive()), the AMG hierarchy's matrix and the FE tangent's factorization included, and the runs
# use the same thread count (another count reorders the OpenMP sums: round-off, not checked here).
# Then the refusals: a restart with other parameters, of another case, of another code revision
# (unless --any-revision), of a folder without a checkpoint, and a fresh run over a checkpoint.
#   restart_test.sh MPSFEM PYTHON CASE OUT N [--refusals]
set -u
mpsfem=$1 python=$2 case=$3 out=$4 n=$5 refusals=${6:-}
export OMP_NUM_THREADS=2
twice=$((2 * n))
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }

same() {  # same probes.csv and results.h5 records as the reference run
  cmp -s "$out/ref/probes.csv" "$1/probes.csv" || { diff "$out/ref/probes.csv" "$1/probes.csv" | head -5; fail "$2: probes.csv differs from the uninterrupted run"; }
  "$python" - "$out/ref/results.h5" "$1/results.h5" "$2" <<'PY' || fail "$2: results.h5 differs"
import sys, h5py, numpy as np
a, b, what = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r"), sys.argv[3]
names = []
a.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
for n in names:
    x, y = a[n][()], b[n][()]
    assert x.shape == y.shape, f"{n}: {x.shape} vs {y.shape}"
    assert np.array_equal(x, y, equal_nan=True), f"{n}: max |difference| {np.nanmax(np.abs(x - y))}"
assert a.attrs["parameters_toml"] == b.attrs["parameters_toml"]
print(f"ok: {what}: {len(names)} datasets identical, {len(a['probes/time'])} probe rows")
PY
}

run() { "$mpsfem" run "$case" --tier ci "$@"; }

# the reference: 2N steps in one go
run --max-steps "$twice" --out "$out/ref" > "$out/ref.log" 2>&1 || { tail -5 "$out/ref.log"; fail "reference run"; }
# The signals below arrive once the time loop runs: when its first interval checkpoint appears.
wait_for_checkpoint() { for _ in $(seq 1 1200); do [ -f "$1/checkpoint.h5" ] && return 0; sleep 0.05; done; return 1; }
[ -f "$out/ref/checkpoint.h5" ] || fail "a run stopped by --max-steps leaves a checkpoint"

# 1. stopped at N steps, continued to 2N
run --max-steps "$n" --out "$out/stopped" > "$out/stopped.log" 2>&1 || fail "first half"
run --max-steps "$twice" --restart "$out/stopped" > "$out/stopped2.log" 2>&1 || { tail -5 "$out/stopped2.log"; fail "restart"; }
grep -q "restarted from" "$out/stopped2.log" || fail "the restart does not say where it continued"
same "$out/stopped" "stopped at step $n and restarted"

# 2. interrupted (SIGTERM) mid-run: the checkpoint is written as it stops
"$mpsfem" run "$case" --tier ci --max-steps "$twice" --checkpoint-every "0.1 s" --out "$out/term" > "$out/term.log" 2>&1 &  # not the function: $! must be mpsfem
pid=$!
wait_for_checkpoint "$out/term"
kill -TERM "$pid"
wait "$pid"
rc=$?
[ "$rc" -eq 130 ] || { tail -3 "$out/term.log"; fail "SIGTERM: exit $rc, expected 130 (did the run end before the signal? raise N)"; }
grep -q "continue with: mpsfem run" "$out/term.log" || fail "SIGTERM: no 'continue with' hint"
at=$(grep -o "interrupted at step [0-9]*" "$out/term.log" | grep -o "[0-9]*$")
run --max-steps "$twice" --restart "$out/term" > "$out/term2.log" 2>&1 || { tail -5 "$out/term2.log"; fail "restart after SIGTERM"; }
grep -q "restarted from .*: step $at," "$out/term2.log" || fail "SIGTERM at step $at: the restart did not continue from that step"
same "$out/term" "SIGTERM at step $at and restarted"

# 3. killed (SIGKILL) after an interval checkpoint: the records written after it are dropped
"$mpsfem" run "$case" --tier ci --max-steps "$twice" --checkpoint-every "0.2 s" --out "$out/kill" > "$out/kill.log" 2>&1 &
pid=$!
wait_for_checkpoint "$out/kill" || fail "no interval checkpoint"
sleep 0.5  # a few checkpoints in, and records written after the last one
kill -KILL "$pid"
wait "$pid"
rc=$?
[ "$rc" -eq 137 ] || fail "SIGKILL: exit $rc, expected 137 (did the run end before the signal? raise N)"
run --max-steps "$twice" --restart "$out/kill" > "$out/kill2.log" 2>&1 || { tail -5 "$out/kill2.log"; fail "restart after SIGKILL"; }
grep "restarted from" "$out/kill2.log"
same "$out/kill" "SIGKILL after an interval checkpoint and restarted"

[ "$refusals" = "--refusals" ] || { echo "ok: $case: 3 restarts identical to the uninterrupted run"; exit 0; }

# Refusals: exit 2, naming the checkpoint, nothing touched.
refused() {  # refused WHAT PATTERN -- command...
  local what=$1 pattern=$2
  shift 3
  local before
  before=$(md5sum "$out/refuse/results.h5" "$out/refuse/checkpoint.h5" 2>/dev/null)
  "$@" > "$out/refused.log" 2>&1
  local rc=$?
  [ "$rc" -eq 2 ] || { cat "$out/refused.log"; fail "$what: exit $rc, expected 2"; }
  grep -q "$pattern" "$out/refused.log" || { cat "$out/refused.log"; fail "$what: message lacks '$pattern'"; }
  [ "$before" = "$(md5sum "$out/refuse/results.h5" "$out/refuse/checkpoint.h5" 2>/dev/null)" ] || fail "$what: files were changed"
  echo "ok: refused: $what: $(tail -1 "$out/refused.log" | cut -c1-160)"
}
run --max-steps "$n" --out "$out/refuse" > /dev/null 2>&1 || fail "set-up of the refusals"
refused "other parameters" "parameters_toml" -- run --max-steps "$twice" --restart "$out/refuse" --set "fluid.kinematic_viscosity=2e-6 m^2/s"
refused "fresh run over a checkpoint" "continue it with --restart" -- run --max-steps "$twice" --out "$out/refuse"
refused "no checkpoint" "no checkpoint here" -- run --max-steps "$twice" --restart "$out/ref_none"
refused "another case" "written by case" -- "$mpsfem" run "$(dirname "$case")/cantilever" --tier ci --restart "$out/refuse"
cp "$out/refuse/checkpoint.h5" "$out/refuse.checkpoint.h5"
"$python" - "$out/refuse/checkpoint.h5" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1], "r+") as f:
    f.attrs["revision"] = "0000000-another"
    # [validation] lines that were not there when the run started (one of them a value over several
    # lines) and another checkpoint interval: no physics, so no refusal
    p = f.attrs["parameters_toml"]
    p = p.decode() if isinstance(p, bytes) else p
    p = p.replace("time.checkpoint_wall_interval = ", "time.checkpoint_wall_interval = 1")
    f.attrs["parameters_toml"] = (p + "validation.metrics.added_later.why = 'a gate added while the run was stopped'\n"
                                  + "validation.variants.added_later.set = [\n    'fluid.density=998',\n    'time.end=1'\n]\n")
PY
refused "another code revision" "any-revision" -- run --max-steps "$twice" --restart "$out/refuse"
run --max-steps "$twice" --restart "$out/refuse" --any-revision > "$out/any.log" 2>&1 || { tail -3 "$out/any.log"; fail "--any-revision"; }
same "$out/refuse" "restarted with --any-revision"

# A checkpoint of an older revision that did not have one of today's keys (its line is missing):
# refused without --any-revision; continued with it, the new line said; a changed value is refused
# even with --any-revision.
rm -rf "$out/refuse"
run --max-steps "$n" --out "$out/refuse" > /dev/null 2>&1 || fail "set-up of the older-revision checkpoint"
older() {  # older MODE: the checkpoint as another revision wrote it, without (drop) or with a changed (change) line
  "$python" - "$out/refuse/checkpoint.h5" "$1" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1], "r+") as f:
    f.attrs["revision"] = "0000000-older"
    p = f.attrs["parameters_toml"]
    p = p.decode() if isinstance(p, bytes) else p
    lines = p.splitlines(keepends=True)
    k = next(i for i, l in enumerate(lines) if l.startswith("fluid.collision_pairs = "))
    if sys.argv[2] == "drop": del lines[k]
    else: lines[k] = "fluid.collision_pairs = 'walls'\n"
    f.attrs["parameters_toml"] = "".join(lines)
PY
}
cp "$out/refuse/checkpoint.h5" "$out/refuse.fresh.h5"
older change
refused "a changed value, even with --any-revision" "parameters_toml" -- run --max-steps "$twice" --restart "$out/refuse" --any-revision
cp "$out/refuse.fresh.h5" "$out/refuse/checkpoint.h5"
older drop
refused "a key the older revision lacked, without --any-revision" "parameters_toml" -- run --max-steps "$twice" --restart "$out/refuse"
run --max-steps "$twice" --restart "$out/refuse" --any-revision > "$out/older.log" 2>&1 || { tail -3 "$out/older.log"; fail "--any-revision over a key the older revision lacked"; }
grep -q "which did not have 1 of this revision's parameters" "$out/older.log" || { cat "$out/older.log"; fail "the new key is not said"; }
grep -q "^  fluid.collision_pairs = 'all'" "$out/older.log" || fail "the new key's line is not shown"
same "$out/refuse" "restarted over a key the older revision lacked"
echo "ok: $case: 3 restarts identical to the uninterrupted run, 7 refusals, a [validation] change and a new key accepted"
