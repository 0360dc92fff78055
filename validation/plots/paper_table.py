#!/usr/bin/python3
"""A paper table reproduced from `mpsfem sweep` results, with the paper's values beside ours.

Each table cell is a sweep variant picked by its varied values (row spec + column spec); the paper's
value of the cell is [<table>].<quantity>[row][column] of reference_data/paper_tables.toml, in the
order the --row and --col options are given. Writes <out>/<table>.md (long format: one line per
cell, our value, the paper's, the wall time), <out>/<table>_histories.png (the probe's history of
every cell, one panel per row: Figs. 12-13-like) and <out>/<table>_cost.png (each metric against
wall time over all cells: what accuracy costs).

Example (Table 2 at H/dp = 10, two sweeps):
  paper_table.py --sweep out/hp-sfbi --sweep out/hp-kfbi --paper reference_data/paper_tables.toml \
    --table table2 --quantity fie=fie --quantity rmse=rmse_deflection \
    --row "H/L = 3:structure.plate.element_size=16.6667 mm" ... \
    --col "SFBI:coupling.plate.interpolation=SFBI" \
    --col "KFBI re=dp:coupling.plate.interpolation=KFBI;coupling.plate.kfbi_radius=1" ... \
    --probe deflection --hline=-6.860e-5 --out out/table2
"""
import argparse
import csv
import math
import os
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def parse_spec(text, option, position):
    """'label[@index]:key=value;key=value' -> (label, paper index, {key: value}).

    'label:' matches every variant; the label must not contain ':'. @index is the cell's row/column
    in the paper's table (default:
    the option's position)."""
    if ":" not in text:
        sys.exit(f"paper_table.py: {option} '{text}': expected 'label[@index]:key=value[;key=value]'")
    label, rest = text.split(":", 1)
    index = position
    if "@" in label:
        label, at = label.rsplit("@", 1)
        if not at.strip().isdigit():
            sys.exit(f"paper_table.py: {option} '{text}': '@{at}' is not a table index")
        index = int(at)
    conditions = {}
    for kv in filter(None, rest.split(";")):
        if "=" not in kv:
            sys.exit(f"paper_table.py: {option} '{text}': '{kv}' is not key=value")
        k, v = kv.split("=", 1)
        conditions[k.strip()] = v.strip()
    return label.strip(), index, conditions


def read_sweeps(dirs):
    rows = []
    for d in dirs:
        path = os.path.join(d, "sweep.csv")
        if not os.path.exists(path):
            sys.exit(f"paper_table.py: {path} does not exist (run `mpsfem sweep ... --out {d}` first)")
        with open(path, newline="") as f:
            for k, r in enumerate(csv.DictReader(f)):
                r["_dir"] = os.path.join(d, f"variant_{k}")
                rows.append(r)
    return rows


def matches(row, conditions):
    for k, v in conditions.items():
        if k not in row:
            return False
        if row[k].replace(" ", "") != v.replace(" ", ""):
            return False
    return True


def fmt(x):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—"
    return f"{x:.4g}"


def probe_history(variant_dir, probe):
    path = os.path.join(variant_dir, "probes.csv")
    if not os.path.exists(path):
        return None
    t, y = [], []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r.get(probe, "") not in ("", "nan"):
                t.append(float(r["time"]))
                y.append(float(r[probe]))
    return t, y


def read_reference(spec):
    """'label:style:path' -> (label, style, t, y); style is 'points' or 'line'."""
    parts = spec.split(":", 2)
    if len(parts) != 3 or parts[1] not in ("points", "line"):
        sys.exit(f"paper_table.py: --reference '{spec}': expected 'label:points|line:file.csv'")
    label, style, path = parts
    if not os.path.exists(path):
        sys.exit(f"paper_table.py: --reference '{spec}': {path} does not exist")
    t, y = [], []
    with open(path, newline="") as f:
        for k, r in enumerate(csv.reader(f)):
            if not r or r[0].lstrip().startswith("#"):
                continue
            try:
                t.append(float(r[0]))
                y.append(float(r[1]))
            except (ValueError, IndexError):
                sys.exit(f"paper_table.py: {path}, line {k + 1}: expected two numbers 't, value'")
    return label, style, t, y


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sweep", action="append", required=True, help="a sweep output directory (repeatable)")
    ap.add_argument("--paper", required=True, help="reference_data/paper_tables.toml")
    ap.add_argument("--table", required=True, help="table name in the paper file, e.g. table1")
    ap.add_argument("--quantity", action="append", required=True,
                    help="paper_quantity=sweep_metric, e.g. rmse=rmse_deflection (repeatable)")
    ap.add_argument("--row", action="append", required=True, help="label:key=value[;key=value]")
    ap.add_argument("--col", action="append", required=True, help="label:key=value[;key=value]")
    ap.add_argument("--probe", help="probe whose histories are drawn")
    ap.add_argument("--hline", type=float, help="a reference value drawn in the histories (e.g. d0)")
    ap.add_argument("--reference", action="append", default=[],
                    help="label:style:file.csv (t, value per line; style points or line) drawn in every "
                         "histories panel, e.g. an experiment and published solutions (Fig. 15)")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()

    with open(a.paper, "rb") as f:
        paper = tomllib.load(f)
    if a.table not in paper:
        sys.exit(f"paper_table.py: {a.paper}: no table [{a.table}]")
    table = paper[a.table]
    quantities = [q.split("=", 1) for q in a.quantity]
    for q, _ in quantities:
        if q not in table:
            sys.exit(f"paper_table.py: {a.paper}: [{a.table}] has no '{q}'")
    rows = [parse_spec(r, "--row", k) for k, r in enumerate(a.row)]
    cols = [parse_spec(c, "--col", k) for k, c in enumerate(a.col)]
    variants = read_sweeps(a.sweep)
    os.makedirs(a.out, exist_ok=True)

    header = "| row | column |" + "".join(f" {q} (ours) | {q} (paper) |" for q, _ in quantities) + " wall time [s] |"
    lines = [f"# {table.get('title', a.table)}", "", header, "|---|---|" + "---|---|" * len(quantities) + "---|"]
    cells = []  # (row label, col label, variant row or None, {quantity: ours})
    missing = 0
    for rl, i, rc in rows:
        for cl, j, cc in cols:
            found = [v for v in variants if matches(v, {**rc, **cc})]
            v = found[0] if found else None
            line = f"| {rl} | {cl} |"
            ours = {}
            for q, metric in quantities:
                # a one-row table (Table 3) is a flat list in the paper file
                p = (table[q][i] if isinstance(table[q][0], list) else table[q])[j]
                x = float(v[metric]) if v and v.get(metric, "") not in ("", "nan") else None
                ours[q] = x
                line += f" {fmt(x)} | {fmt(p)} |"
            line += f" {fmt(float(v['wall_time_s'])) if v else 'not run'} |"
            if v and v.get("failed") == "1":
                line += " (run stopped)"
            missing += v is None
            lines.append(line)
            cells.append((rl, cl, v, ours))
    text = "\n".join(lines) + "\n"
    with open(os.path.join(a.out, a.table + ".md"), "w") as f:
        f.write(text)
    print(text)

    references = [read_reference(r) for r in a.reference]
    if a.probe:
        fig, axes = plt.subplots(1, len(rows), figsize=(4.6 * len(rows), 3.8), dpi=130, squeeze=False, sharey=True)
        for ax, (rl, _, _) in zip(axes[0], rows):
            for crl, cl, v, _ in cells:
                if crl != rl or v is None:
                    continue
                h = probe_history(v["_dir"], a.probe)
                if h:
                    ax.plot(h[0], h[1], linewidth=1.0, label=cl)
            if a.hline is not None:
                ax.axhline(a.hline, color="k", linestyle="--", linewidth=1.0, label="reference")
            dashes = iter([(5, 2), (2, 2), (6, 2, 1, 2), (1, 1)] * 4)
            for label, style, t, y in references:
                if style == "points":
                    ax.plot(t, y, "o", color="k", markerfacecolor="none", label=label)
                else:
                    ax.plot(t, y, color="0.4", dashes=next(dashes), linewidth=1.0, label=label)
            ax.set_title(rl, fontsize=9)
            ax.set_xlabel("t [s]")
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7)
        axes[0][0].set_ylabel(a.probe)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, a.table + "_histories.png"))
        plt.close(fig)

    fig, axes = plt.subplots(1, len(quantities), figsize=(4.6 * len(quantities), 3.8), dpi=130, squeeze=False)
    for ax, (q, _) in zip(axes[0], quantities):
        for rl, cl, v, ours in cells:
            if v is None or ours[q] is None:
                continue
            err = abs(ours[q] - 1.0) if q == "fie" else abs(ours[q])  # FIE is a ratio: its error is |FIE - 1|
            ax.plot(float(v["wall_time_s"]), err, "o")
            ax.annotate(f"{rl}, {cl}", (float(v["wall_time_s"]), err), fontsize=6)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel("|FIE - 1|" if q == "fie" else q)
        ax.set_title(f"what {q} costs", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, a.table + "_cost.png"))
    plt.close(fig)
    print(f"table: {os.path.join(a.out, a.table + '.md')}")
    if missing:
        print(f"{missing} cell(s) not run", file=sys.stderr)
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
