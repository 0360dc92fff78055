#!/usr/bin/python3
"""The reproduce script's step model (scripts/reproduce.py steps_model), on the runs it was built from.

Adaptive steps scale as end / dp from the measured runs: antoci_gate's ci run (1.5 mm, 0.4 s, 2 372
steps) predicts 2 372 * 1.5 / 1 = 3 558 steps at 1 mm, where the measured 1 mm run took 3 589 (0.9 %:
session 22). A fixed step takes end / dt times the fixed runs' excess; plans written before dp was
reported keep the old rule (steps per nominal step). Exact arithmetic: every comparison to 1e-9.
"""
import importlib.util
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
spec = importlib.util.spec_from_file_location("reproduce", os.path.join(ROOT, "scripts", "reproduce.py"))
reproduce = importlib.util.module_from_spec(spec)
spec.loader.exec_module(reproduce)

failures = []


def check(what, got, want):
    if abs(got - want) > 1e-9 * max(1.0, abs(want)):
        failures.append(f"{what}: {got} (expected {want})")


def run(end, dt, dp, fixed):
    return {"end_time_s": end, "dt_ceiling_s": dt, "particle_spacing_m": dp, "dt_fixed": fixed}


ci = run(0.4, 5e-4, 1.5e-3, False)
steps = reproduce.steps_model([(ci, {"steps": 2372.0})])
check("antoci_gate at 1 mm from its ci run", steps(run(0.4, 5e-4, 1e-3, False)), 2372 * 1.5)
check("the same dp and span: the measured count", steps(ci), 2372)
check("twice the span: twice the steps", steps(run(0.8, 5e-4, 1.5e-3, False)), 2 * 2372)
check("never fewer than end / dt_max", steps(run(0.4, 1e-5, 1.5e-3, False)), 0.4 / 1e-5)
check("a fixed step: end / dt", steps(run(4.0, 1e-4, 1e-3, True)), 4.0 / 1e-4)

fixed = reproduce.steps_model([(run(1.0, 1e-3, 2e-3, True), {"steps": 1010.0})])
check("a fixed step: the measured fixed runs' excess (retried steps)", fixed(run(4.0, 1e-4, 1e-3, True)), 40000 * 1.01)

old = dict(ci)
del old["particle_spacing_m"]
legacy = reproduce.steps_model([(old, {"steps": 2372.0})])
check("a plan without dp: steps per nominal step, as before", legacy(run(0.4, 5e-4, 1e-3, False)), 2372)

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("steps model: 7 checks passed")
