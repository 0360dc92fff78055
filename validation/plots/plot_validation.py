#!/usr/bin/python3
"""Renders the figures that `mpsfem validate` / `mpsfem sweep` describe in plot_data.json.

The C++ runner decides what goes in each figure (runs, probes, reference curves, already in the
units of the axis labels); this script only draws. Run it with /usr/bin/python3, which sees
Debian's python3-matplotlib.
"""
import json
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def draw_figure(fig_spec):
    fig, ax = plt.subplots(figsize=(7.0, 4.2), dpi=130)
    # Several reference curves in one figure (e.g. published numerical solutions) get distinct dashes.
    dashes = iter([(5, 2), (2, 2), (6, 2, 1, 2), (1, 1), (8, 3)] * 4)
    for s in fig_spec["series"]:
        if s["style"] == "points":
            ax.plot(s["t"], s["y"], "o", color="k", markerfacecolor="none", label=s["label"])
        elif s["style"] == "reference":
            ax.plot(s["t"], s["y"], color="0.35", dashes=next(dashes), linewidth=1.1, label=s["label"])
        else:
            ax.plot(s["t"], s["y"], linewidth=1.2, label=s["label"])
    ax.set_title(fig_spec["title"], fontsize=10)
    ax.set_xlabel(fig_spec["x_label"])
    ax.set_ylabel(fig_spec["y_label"])
    ax.grid(True, alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        # a reference's label is its source, often a sentence: wrapped, so the legend stays inside the axes
        ax.legend(handles, [textwrap.fill(label, 55) for label in labels], fontsize=7)
    fig.tight_layout()
    fig.savefig(fig_spec["file"])
    plt.close(fig)


def draw_sweep(sweep):
    metrics = sweep["metrics"]
    if not metrics:
        return
    fig, axes = plt.subplots(1, len(metrics), figsize=(4.2 * len(metrics), 3.8), dpi=130, squeeze=False)
    for ax, name in zip(axes[0], metrics):
        pts = [p for p in sweep["points"] if name in p]
        ax.loglog([p["wall_time_s"] for p in pts], [abs(p[name]) for p in pts], "o")
        for p in pts:
            ax.annotate(p["label"], (p["wall_time_s"], abs(p[name])), fontsize=6)
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel(name)
        ax.set_title("what " + name + " costs", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(sweep["file"])
    plt.close(fig)


def draw_envelope(env):
    """`mpsfem sweep --stability`: the class of every variant over the first two varied keys, one
    panel per combination of the others (e.g. per coupling scheme); each point notes its fluid
    solves per step (the scheme's cost)."""
    keys, pts = env["keys"], env["points"]
    if not pts:
        return
    style = {"stable": ("o", "tab:green"), "wrong": ("^", "tab:orange"), "unstable": ("x", "tab:red")}
    x_vals = list(dict.fromkeys(p["values"][0] for p in pts))
    y_vals = list(dict.fromkeys(p["values"][1] for p in pts)) if len(keys) > 1 else [""]
    panels = list(dict.fromkeys(tuple(p["values"][2:]) for p in pts))
    fig, axes = plt.subplots(1, len(panels), figsize=(4.4 * len(panels), 3.9), dpi=130, squeeze=False)
    for ax, panel in zip(axes[0], panels):
        for cls, (marker, colour) in style.items():
            sel = [p for p in pts if tuple(p["values"][2:]) == panel and p["class"] == cls]
            xs = [x_vals.index(p["values"][0]) for p in sel]
            ys = [y_vals.index(p["values"][1]) if len(keys) > 1 else 0 for p in sel]
            ax.scatter(xs, ys, marker=marker, color=colour, s=70, label=cls if sel else None)
            for p, x, y in zip(sel, xs, ys):
                ax.annotate(f"{p['solves_per_step']:.1f}", (x, y), xytext=(6, 4), textcoords="offset points", fontsize=6)
        ax.set_xticks(range(len(x_vals)), x_vals, rotation=30, fontsize=7)
        ax.set_yticks(range(len(y_vals)), y_vals, fontsize=7)
        ax.set_xlabel(keys[0], fontsize=8)
        if len(keys) > 1:
            ax.set_ylabel(keys[1], fontsize=8)
        ax.set_title(", ".join(f"{k.split('.')[-1]} = {v}" for k, v in zip(keys[2:], panel)) or "stability envelope", fontsize=8)
        ax.set_xlim(-0.5, len(x_vals) - 0.5)
        ax.set_ylim(-0.5, len(y_vals) - 0.5)
        ax.grid(True, alpha=0.3)
    handles = {h.get_label(): h for ax in axes[0] for h in ax.get_legend_handles_labels()[0]}
    fig.legend(handles.values(), handles.keys(), fontsize=7, loc="lower center", ncol=3)
    fig.suptitle("stability envelope (numbers: fluid solves per step)", fontsize=9)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(env["file"])
    plt.close(fig)


def draw_snapshots(snap):
    """[validation.snapshots.<name>]: plot_snapshots.py on the run's results.h5."""
    import os

    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import plot_snapshots

    if not os.path.exists(snap["results"]):
        print(f"snapshots {snap['name']} skipped: {snap['results']} not found", file=sys.stderr)
        return
    argv = [snap["results"], "--times", ",".join(str(t) for t in snap["times"]), "--out", snap["out"],
            "--stress", snap["stress"]]
    for key in ("xlim", "ylim"):
        if key in snap:
            argv += [f"--{key}={snap[key][0]},{snap[key][1]}"]
    plot_snapshots.main(argv)


def main(path):
    with open(path) as f:
        data = json.load(f)
    for fig_spec in data.get("figures", []):
        draw_figure(fig_spec)
    for snap in data.get("snapshots", []):
        draw_snapshots(snap)
    if "sweep" in data:
        draw_sweep(data["sweep"])
    if "envelope" in data:
        draw_envelope(data["envelope"])


if __name__ == "__main__":
    main(sys.argv[1])
