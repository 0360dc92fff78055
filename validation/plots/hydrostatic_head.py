#!/usr/bin/env python3
"""Where a settled water column's weight goes, from a run's results.h5 (plate_3d README, session 18).

Prints, time-averaged over the last frames: the top fluid particle's height, the fluid's
hydrostatic head z + p/(rho g) (row by row over the middle of the span, and its mean), and the
pressure of the wall particles one half spacing below the face the water stands on (z = -dp/2 in
the vertical, last, axis), split into the inner columns and the edge columns beside the side walls
(3D), each against rho g (head + dp/2).

    /usr/bin/python3 validation/plots/hydrostatic_head.py RUN/results.h5 --dp 0.025 --x-range 0.1 0.9 [--width 0.1]
"""
import argparse
import sys

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", help="results.h5 of a run")
    ap.add_argument("--dp", type=float, required=True, help="particle spacing [m]")
    ap.add_argument("--rho", type=float, default=1000.0, help="fluid density [kg/m^3]")
    ap.add_argument("--g", type=float, default=9.81, help="gravity [m/s^2]")
    ap.add_argument("--width", type=float, default=None, help="3D: the span's width in y [m] (edge columns)")
    ap.add_argument("--x-range", type=float, nargs=2, required=True,
                    help="the part of the span averaged, clear of its ends [m] (plate_3d: 0.1 0.9)")
    ap.add_argument("--tail", type=float, default=0.2, help="share of the frames averaged, from the end")
    a = ap.parse_args()
    try:
        f = h5py.File(a.results, "r")
    except OSError as e:
        sys.exit(f"{a.results}: cannot open: {e}")
    g = f["particles/fluid"]
    frames = g["positions"].shape[0]
    first = max(0, int(round(frames * (1 - a.tail))))
    x = g["positions"][first:].mean(axis=0)
    p = g["fields/pressure"][first:, :, 0].mean(axis=0)
    kind = g["fields/type"][-1][:, 0]
    dim = 3 if np.any(np.abs(x[:, 2]) > 0) else 2  # results.h5 holds 3 components in 2D too
    z = x[:, dim - 1]
    dp, rg = a.dp, a.rho * a.g
    span = (x[:, 0] > a.x_range[0]) & (x[:, 0] < a.x_range[1])
    inner = np.ones(len(z), bool)
    if dim == 3:
        if a.width is None:
            sys.exit("--width is needed for a 3D run (the edge columns)")
        inner = (x[:, 1] > dp) & (x[:, 1] < a.width - dp)
    fluid = kind == 0
    print(f"frames {first}..{frames - 1} of {frames}; top fluid particle {z[fluid].max():.4f} m")
    heads = []
    for row in range(int(z[fluid].max() / dp) + 1):
        s = fluid & span & inner & (z >= row * dp) & (z < (row + 1) * dp)
        if s.sum():
            h = (z[s] + p[s] / rg).mean()
            heads.append(h)
            print(f"  row {row:3d}: {s.sum():4d} particles, z {z[s].mean():.4f} m, p {p[s].mean():9.1f} Pa, head {h:.4f} m")
    head = float(np.median(heads[2:-3])) if len(heads) > 6 else float(np.median(heads))
    print(f"head (median of the rows, surface and bottom rows left out) {head:.4f} m")
    walls = (kind == 1) & span & (np.abs(z + 0.5 * dp) < 0.25 * dp)
    if dim == 3:
        walls &= (x[:, 1] > 0) & (x[:, 1] < a.width)
    expect = rg * (head + 0.5 * dp)
    for name, s in [("inner", walls & inner), ("edge", walls & ~inner)]:
        if s.sum():
            pm = p[s].mean()
            print(f"wall particles dp/2 below the face, {name}: {s.sum()} particles, p {pm:.1f} Pa, "
                  f"against rho g (head + dp/2) = {expect:.1f} Pa: {100 * (pm / expect - 1):+.2f} %")


if __name__ == "__main__":
    main()
