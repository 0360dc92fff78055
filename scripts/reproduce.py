#!/usr/bin/python3
"""Reproduce the paper: every case at one tier (default full), one report folder.

    /usr/bin/python3 scripts/reproduce.py [--tier full] [--cases cantilever,antoci_gate] [--out report]
                                          [--estimate-only] [--any-revision] [--checkpoint-every "10 min"]

1. Plans: `mpsfem validate CASE --tier T --check --plan-json` builds every run of every case (bad
   input stops here, before anything runs) and reports its size (particles, FE dofs) and time span.
2. Estimates the cost of each case and the total from a cost model, and prints it:
       wall time of a run = c * (fluid + boundary particles + FE dofs) * steps * k,
       steps = (end time / dt ceiling) * s
   c: seconds per unit and fluid solve (one fluid step solved: a sub-iteration or a halved step's
   try counts as one), k: fluid solves per step (the sub-iterations; 1 without coupling or for the
   structure alone, whose "solve" is its step), s >= 1: steps per nominal step (the Courant limit's
   extra steps: a fixed step has none; an adaptive one's count scales as end / dp from the measured
   runs, steps_model()). All three are calibrated per case on its own finished runs in the report folder
   (any tier; --calibrate-tier ci runs the ci tier first where there are none), else taken from the
   fallback constants below (measured in sessions 10-11, 2 threads). The report sets every estimate
   beside the measured wall time.
3. Runs each case with `mpsfem validate CASE --tier T --restart report/CASE-T`: runs that finished
   before (same resolved parameters and code revision, checked by mpsfem) are taken as they are,
   interrupted ones continue from their checkpoints (bit for bit), the others run. So an interrupted
   reproduce continues where it stopped: run the same command again. A run checkpoints every 30 min
   of wall time by default (the case's time.checkpoint_wall_interval), and when interrupted by
   SIGINT or SIGTERM; a machine that may be switched off gets a shorter interval, --checkpoint-every.
4. Writes report/index.md: per case the gates (pass/fail), every figure the case's validate drew
   (the paper's Figs. as they exist), its metrics and tables (metrics.md, the paper's tables beside
   the resolved parameters where the case prints them), the wall time beside its estimate; for
   every case with a convergence study the accuracy-cost front (each metric against wall time,
   report/CASE_front.png) and one summary table across cases (error, wall time, particles, steps).
"""
import argparse
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAPER_CASES = ["cantilever", "hydrostatic_plate", "antoci_gate", "sloshing_baffle", "liao_2d", "liao_3d"]
VERIFICATION_CASES = ["still_water", "dam_break"]
PAPER_SECTION = {"cantilever": "§4.1, Fig. 9", "hydrostatic_plate": "§4.2, Tables 1-2, Figs. 11-13",
                 "antoci_gate": "§4.3, Table 3, Figs. 15-17", "sloshing_baffle": "§4.4, Table 4, Figs. 19-22",
                 "liao_2d": "§4.5, Figs. 24-26", "liao_3d": "§4.6, Figs. 27-28",
                 "still_water": "fluid verification", "dam_break": "fluid validation (Lobovsky et al. 2014)"}
# Seconds per unit-step (c) and the Courant factor (s) when a case has no measured run here:
# antoci_gate's ci run, 302.7 s for 2 373 steps (800 nominal: s = 2.97) of 8 968 particles + 1 926
# dofs (session 10, 2 threads) for the coupled cases; the dam break's bench (~390 k particle-steps/s,
# s taken as 1) for the fluid alone; the cantilever's ci base run (2.4 s, 1 000 fixed steps, 1 458
# dofs) for the structure alone.
# (c, s, k): antoci_gate's 5.09 fluid solves per step give c = 302.7 / (10 894 * 2 373 * 5.09).
FALLBACK = {"coupled": (2.30e-6, 2.97, 5.09), "fluid": (2.6e-6, 1.0, 1.0), "structure": (1.6e-6, 1.0, 1.0)}


def kind_of(run):
    if run["fluid_particles"] > 0 and run["structure_dofs"] > 0:
        return "coupled"
    return "fluid" if run["fluid_particles"] > 0 else "structure"


def units_of(run):
    return run["fluid_particles"] + run["boundary_particles"] + run["structure_dofs"]


def nominal_steps(run):
    return run["end_time_s"] / run["dt_ceiling_s"] if run["dt_ceiling_s"] > 0 else 0.0


def plan_case(mpsfem, case, tier, env, work):
    path = os.path.join(work, f"{case}-{tier}.plan.json")
    cmd = [mpsfem, "validate", os.path.join(ROOT, "cases", case), "--tier", tier, "--check", "--plan-json", path]
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if p.returncode != 0:
        sys.exit(f"reproduce: {case}: the plan failed (exit {p.returncode}):\n{p.stderr.strip()}")
    with open(path) as f:  # a twin is not run (validate takes an earlier run's results for it)
        return [r for r in json.load(f)["runs"] if "twin" not in r]


def measured_runs(out_dir, case):
    """Finished runs of this case in the report folder, any tier: (plan entry, run.toml values)."""
    found = []
    for tier_dir in sorted(d for d in os.listdir(out_dir) if d.startswith(case + "-") and not d.endswith(".json")):
        folder = os.path.join(out_dir, tier_dir)
        plan_file = os.path.join(out_dir, tier_dir + ".plan.json")
        if not os.path.isfile(plan_file):
            continue
        with open(plan_file) as f:
            plan = {r["name"]: r for r in json.load(f)["runs"] if "twin" not in r}
        for name, run in plan.items():
            summary = os.path.join(folder, name, "run.toml")
            if not os.path.isfile(summary) or os.path.exists(os.path.join(folder, name, "checkpoint.h5")):
                continue
            values = {}
            with open(summary) as f:
                for line in f:
                    if "=" in line:
                        k, v = (x.strip() for x in line.split("=", 1))
                        values[k] = v.strip('"')
            if values.get("failed") == "true" or "wall_time_s" not in values:
                continue
            steps = float(values["steps"])
            solves = float(values.get("fluid_solves", 0)) or steps  # the structure alone: one solve a step
            found.append((run, {"wall_time_s": float(values["wall_time_s"]), "steps": steps, "solves": solves}))
    return found


def calibrate(out_dir, case, runs):
    """c (s per unit-solve), a steps model, k (solves per step), and how obtained."""
    measured = measured_runs(out_dir, case)
    if measured:
        work = sum(units_of(r) * m["solves"] for r, m in measured)
        c = sum(m["wall_time_s"] for _, m in measured) / work if work > 0 else 0.0
        steps = sum(m["steps"] for _, m in measured)
        k = sum(m["solves"] for _, m in measured) / steps if steps > 0 else 1.0
        return c, steps_model(measured), k, f"{len(measured)} measured run(s) of this case on this machine"
    c, s, k = FALLBACK[kind_of(runs[0])]
    fallback = lambda run: nominal_steps(run) * (1.0 if run.get("dt_fixed") else s)
    return c, fallback, k, f"fallback constants ({kind_of(runs[0])}: no run of this case measured here yet)"


def steps_model(measured):
    """Steps of a run, from the measured runs of its case. A fixed step: end / dt, times the measured
    fixed runs' excess (retried steps). An adaptive one: the larger of end / dt_max and the Courant
    limit's count. That count goes as end / dp, since dt = C dp / U and the flow speed U is the
    case's at any dp. It is scaled from the measured adaptive runs by the sum of steps * dp / end.
    Plans written before dp was reported: the measured runs' steps per nominal step, as before."""
    def ratio(group):
        nominal = sum(nominal_steps(r) for r, _ in group)
        return max(sum(m["steps"] for _, m in group) / nominal, 1.0) if nominal > 0 else 1.0
    if any("particle_spacing_m" not in r for r, _ in measured):
        s = ratio(measured)
        return lambda run: nominal_steps(run) * s
    fixed = [(r, m) for r, m in measured if r["dt_fixed"]]
    adaptive = [(r, m) for r, m in measured if not r["dt_fixed"] and r["particle_spacing_m"] > 0]
    s_fixed = ratio(fixed) if fixed else 1.0
    courant = (sum(m["steps"] * r["particle_spacing_m"] for r, m in adaptive) / sum(r["end_time_s"] for r, _ in adaptive)
               if adaptive else None)  # steps * dp per second simulated [m/s]

    s_all = ratio(measured)

    def steps(run):
        if run.get("dt_fixed"):
            return nominal_steps(run) * s_fixed
        if courant is None or run.get("particle_spacing_m", 0) <= 0:  # no adaptive run measured, or no fluid
            return nominal_steps(run) * s_all
        return max(nominal_steps(run), courant * run["end_time_s"] / run["particle_spacing_m"])
    return steps


def estimate(runs, c, steps, k):
    return sum(c * units_of(r) * steps(r) * k for r in runs)


def hms(seconds):
    seconds = int(round(seconds))
    return f"{seconds // 3600}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


def plot_front(case, metrics, png):
    """Each convergence metric (|error|) against wall time: what each digit costs."""
    conv = metrics.get("convergence") or {}
    rows = list(conv.get("rows", []))
    if conv.get("finest"):
        rows.append(dict(conv["finest"], run=conv["finest"].get("label", "finest")))
    names = [k for k in (rows[0] if rows else {}) if k.endswith("_error") or k.endswith("_percent")]
    names = [n for n in names if all(isinstance(r.get(n), (int, float)) for r in rows if n in r)]
    if not rows or not names:
        return False
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for n in names:
        pts = sorted((r["wall_time_s"], abs(r[n])) for r in rows if n in r and r.get("wall_time_s", 0) > 0)
        if pts:
            ax.loglog([p[0] for p in pts], [max(p[1], 1e-16) for p in pts], "o-", label=n)
    ax.set_xlabel("wall time of the run [s]")
    ax.set_ylabel("|metric| (relative error or %)")
    ax.set_title(f"{case}: accuracy against cost ({conv.get('parameter', '')})")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    plt.close(fig)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tier", default="full")
    ap.add_argument("--cases", default=",".join(PAPER_CASES), help="comma-separated (default: the paper's cases)")
    ap.add_argument("--with-verification", action="store_true", help="also still_water and dam_break")
    ap.add_argument("--out", default=os.path.join(ROOT, "report"))
    ap.add_argument("--mpsfem", default=os.path.join(ROOT, "build", "release", "app", "mpsfem"))
    ap.add_argument("--reference-dir", default=os.environ.get("MPSFEM_REFERENCE_DIR", ""))
    ap.add_argument("--estimate-only", action="store_true", help="plan and estimate, run nothing")
    ap.add_argument("--calibrate-tier", default="", help="run this tier first for cases never measured here (e.g. ci)")
    ap.add_argument("--any-revision", action="store_true", help="take finished runs and checkpoints of another revision")
    ap.add_argument("--no-plots", action="store_true")
    ap.add_argument("--checkpoint-every", default="",
                    help='wall-clock time between checkpoints of every run, e.g. "10 min" (validate --checkpoint-every; '
                         "default: each case's time.checkpoint_wall_interval, 30 min)")
    ap.add_argument("--jobs", type=int, default=1,
                    help="each case's runs this many at a time (validate --jobs; the estimates assume one at a time)")
    a = ap.parse_args()
    if not a.reference_dir:
        sys.exit("reproduce: no reference directory: pass --reference-dir or set MPSFEM_REFERENCE_DIR")
    if not os.access(a.mpsfem, os.X_OK):
        sys.exit(f"reproduce: {a.mpsfem} is not an executable: build first (bash scripts/setup.sh)")
    env = dict(os.environ, MPSFEM_REFERENCE_DIR=os.path.abspath(a.reference_dir))
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)
    cases = [c for c in a.cases.split(",") if c] + (VERIFICATION_CASES if a.with_verification else [])

    # 1. Plan every case (input errors stop here), 2. estimate.
    plans, missing = {}, []
    for case in cases:
        if not os.path.isfile(os.path.join(ROOT, "cases", case, "case.toml")):
            missing.append(case)
            continue
        plans[case] = plan_case(a.mpsfem, case, a.tier, env, out)
    if a.calibrate_tier and not a.estimate_only:
        for case in plans:
            if not measured_runs(out, case):
                print(f"== calibration: {case} at tier {a.calibrate_tier}", flush=True)
                plan_case(a.mpsfem, case, a.calibrate_tier, env, out)
                run_case(a, case, a.calibrate_tier, env, out)
    estimates = {}
    print(f"\nestimated cost at tier {a.tier} (model: c * units * steps * k; units = particles + FE dofs):")
    print(f"| case | runs | units (largest run) | nominal steps (largest) | calibration | estimate |\n|---|---|---|---|---|---|")
    for case, runs in plans.items():
        c, steps, k, how = calibrate(out, case, runs)
        big = max(runs, key=lambda r: units_of(r) * nominal_steps(r))
        s = steps(big) / nominal_steps(big) if nominal_steps(big) > 0 else 1.0  # of the largest run, for the table
        estimates[case] = {"estimate_s": estimate(runs, c, steps, k), "c": c, "s": s, "k": k, "calibration": how}
        print(f"| {case} | {len(runs)} | {units_of(big)} | {nominal_steps(big):.0f} | c = {c:.3g} s per unit-solve, "
              f"s = {s:.2f}, k = {k:.2f} solves/step ({how}) | {hms(estimates[case]['estimate_s'])} |")
    total = sum(e["estimate_s"] for e in estimates.values())
    print(f"| **total** | {sum(len(r) for r in plans.values())} | | | | **{hms(total)}** |")
    for case in missing:
        print(f"{case}: not built (no cases/{case}/case.toml): left out")
    if a.estimate_only:
        return 0

    # 3. Run (continuing whatever was interrupted), 4. report.
    results = {}
    start = time.time()
    for k, case in enumerate(plans, 1):
        print(f"\n== [{k}/{len(plans)}] {case} ({PAPER_SECTION.get(case, '')}): estimated {hms(estimates[case]['estimate_s'])}, "
              f"{hms(time.time() - start)} elapsed of an estimated {hms(total)}", flush=True)
        t0 = time.time()
        rc = run_case(a, case, a.tier, env, out)
        results[case] = {"rc": rc, "wall_s": time.time() - t0}
        write_report(out, a.tier, plans, estimates, results, missing)
    write_report(out, a.tier, plans, estimates, results, missing)
    print(f"\nreport: {os.path.join(out, 'index.md')} (total {hms(time.time() - start)})")
    return 0 if all(r["rc"] == 0 for r in results.values()) else 1


def run_case(a, case, tier, env, out):
    folder = os.path.join(out, f"{case}-{tier}")
    cmd = [a.mpsfem, "validate", os.path.join(ROOT, "cases", case), "--tier", tier, "--restart", folder]
    if a.any_revision:
        cmd.append("--any-revision")
    if a.no_plots:
        cmd.append("--no-plots")
    if a.jobs > 1:
        cmd += ["--jobs", str(a.jobs)]
    if a.checkpoint_every:
        cmd += ["--checkpoint-every", a.checkpoint_every]
    with open(folder + ".log", "a") as log:
        log.write(f"\n$ {' '.join(cmd)}\n")
        log.flush()
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env, text=True)
        for line in p.stdout:  # everything to the log; the runs' progress and verdicts to the terminal too
            log.write(line)
            if line.startswith("== run") or "% )" in line or "%)" in line or "finished before" in line or "restarted from" in line:
                print("   " + line.rstrip()[:160], flush=True)
        p.wait()
    if p.returncode == 130:
        sys.exit(f"reproduce: interrupted in {case}: run the same command again to continue")
    if p.returncode == 2:
        sys.exit(f"reproduce: {case}: input error (see {folder}.log)")
    print(f"   {case}: exit {p.returncode} ({'every gate passed' if p.returncode == 0 else 'a gate failed or a run stopped'}); "
          f"log {folder}.log", flush=True)
    return p.returncode


def write_report(out, tier, plans, estimates, results, missing):
    lines = [f"# Reproduction report (tier {tier})", "",
             "Written by `scripts/reproduce.py`; every figure and table below comes from `mpsfem validate` "
             "in the case's folder. Wall times are measured; estimates come from the cost model in the "
             "script's docstring, calibrated as stated.", "",
             "| case | paper | status | wall time (runs, measured) | estimate | calibration |", "|---|---|---|---|---|---|"]
    fronts = []
    for case in plans:
        folder = os.path.join(out, f"{case}-{tier}")
        mfile = os.path.join(folder, "metrics.json")
        m = json.load(open(mfile)) if os.path.isfile(mfile) else None
        status = "not run" if case not in results else ("passed" if results[case]["rc"] == 0 else "**failed**")
        # the runs' own wall times (run.toml: every part of a restarted run), not this invocation's
        wall = hms(sum(r.get("wall_time_s", 0) for r in m.get("runs", {}).values())) if m else "—"
        lines.append(f"| [{case}](#{case}) | {PAPER_SECTION.get(case, '')} | {status} | {wall} | "
                     f"{hms(estimates[case]['estimate_s'])} | {estimates[case]['calibration']} |")
    for case in missing:
        lines.append(f"| {case} | {PAPER_SECTION.get(case, '')} | not built | — | — | — |")
    for case in plans:
        folder = os.path.join(out, f"{case}-{tier}")
        mfile = os.path.join(folder, "metrics.json")
        lines += ["", f"## {case}", ""]
        if not os.path.isfile(mfile):
            lines.append("not run yet.")
            continue
        m = json.load(open(mfile))
        gates = [x for x in m.get("metrics", {}).values() if isinstance(x, dict) and "pass" in x]
        lines.append(f"Gates: {sum(1 for g in gates if g['pass'])} of {len(gates)} pass; revision {m.get('revision', '?')}; "
                     f"runs: " + ", ".join(f"{n} {hms(r.get('wall_time_s', 0))}" for n, r in m.get("runs", {}).items()))
        for png in sorted(f for f in os.listdir(folder) if f.endswith(".png")):
            lines += ["", f"![{case}: {png}]({case}-{tier}/{png})"]
        front = os.path.join(out, f"{case}_front.png")
        if plot_front(case, m, front):
            lines += ["", f"Accuracy against cost: ![{case} front]({case}_front.png)"]
            fronts.append((case, m["convergence"]))
        md = os.path.join(folder, "metrics.md")
        if os.path.isfile(md):
            lines += ["", "<details><summary>metrics.md (every metric, gate and table)</summary>", "",
                      open(md).read(), "</details>"]
    if fronts:
        lines += ["", "## What accuracy costs: every convergence run", "",
                  "| case | run | metric | value | wall time [s] | particles | steps |", "|---|---|---|---|---|---|---|"]
        for case, conv in fronts:
            for r in conv.get("rows", []):
                for k, v in r.items():
                    if (k.endswith("_error") or k.endswith("_percent")) and isinstance(v, (int, float)):
                        lines.append(f"| {case} | {r.get('run')} | {k} | {v:.4g} | {r.get('wall_time_s', 0):.1f} | "
                                     f"{r.get('fluid_particles', 0)} | {r.get('steps', 0)} |")
    with open(os.path.join(out, "index.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
