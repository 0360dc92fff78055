#!/usr/bin/python3
"""The added-mass gain of the serial staggered (CSS) step for a clamped-clamped plate under a water
column, the estimate the measured stability envelope is compared with (issue #19;
cases/hydrostatic_plate/README.md "Stability envelope").

A staggered step loads the structure with the fluid's reaction to the interface motion of the step
before. With modal added mass m_a, the error of the interface acceleration is multiplied every step
by -G, G = m_a / (m_s + gamma dt c + beta dt^2 k): the Newmark step's effective mass (m_s = rho_s e;
k, c = beta_R k: the first mode's modal stiffness and Rayleigh damping). G > 1: unstable, the
classic result of Causin, Gerbeau & Nobile (2005, CMAME 194:4506), whose limit dt -> 0 is
m_a / m_s > 1 whatever the step; the stiffness and damping terms are what a finite Newmark step adds.

m_a: potential flow over the plate's first dry mode (Euler-Bernoulli, clamped-clamped), in a tank
as wide as the plate (rigid side walls: a cosine series), depth H, free surface p = 0 on top:
m_a = rho_f [H (mean w)^2 S + sum_n tanh(k_n H) / k_n w_n^2 S/2] / int w^2, k_n = n pi / S. The n = 0
term (the whole column pushed up and down: incompressible water, rigid walls) is 97 % of it.

  added_mass_gain.py [--rho-s 2700,8100] [--dt 0.5e-3,1e-3] [--rayleigh-beta 1e-3] ...
"""
import argparse

import numpy as np


def modal_added_mass(S, H, rho_f, n_terms=400):
    bl = 4.730040745  # clamped-clamped first mode: cosh(bl) cos(bl) = 1
    sig = (np.cosh(bl) - np.cos(bl)) / (np.sinh(bl) - np.sin(bl))
    x = np.linspace(0.0, S, 20001)
    b = bl / S
    w = np.cosh(b * x) - np.cos(b * x) - sig * (np.sinh(b * x) - np.sin(b * x))
    w /= np.abs(w).max()
    total = rho_f * H * np.trapz(w, x) ** 2 / S
    for n in range(1, n_terms):
        k = n * np.pi / S
        c = np.cos(k * x)
        wn = np.trapz(w * c, x) / np.trapz(c * c, x)
        total += rho_f * np.tanh(k * H) / k * wn ** 2 * np.trapz(c * c, x)
    return total / np.trapz(w * w, x), bl


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--span", type=float, default=1.0, help="plate span S [m]")
    ap.add_argument("--thickness", type=float, default=0.05, help="plate thickness e [m]")
    ap.add_argument("--depth", type=float, default=2.0, help="water depth H [m]")
    ap.add_argument("--rho-f", type=float, default=1000.0)
    ap.add_argument("--E", type=float, default=67.5e9)
    ap.add_argument("--nu", type=float, default=0.34)
    ap.add_argument("--rayleigh-beta", type=float, default=1e-3, help="stiffness-proportional damping [s]")
    ap.add_argument("--newmark-gamma", type=float, default=0.5)
    ap.add_argument("--newmark-beta", type=float, default=0.25)
    ap.add_argument("--rho-s", default="2700,8100,16200,27000,54000")
    ap.add_argument("--dt", default="0.5e-3,1e-3,2e-3")
    a = ap.parse_args()
    m_a, bl = modal_added_mass(a.span, a.depth, a.rho_f)
    D = a.E * a.thickness ** 3 / (12 * (1 - a.nu ** 2))  # plane strain
    dts = [float(v) for v in a.dt.split(",")]
    print(f"modal added mass m_a = {m_a:.0f} kg/m^2 (S = {a.span} m, H = {a.depth} m)")
    print("| rho_s [kg/m^3] | m_a / m_s | dry f1 [Hz] | " + " | ".join(f"G at dt = {dt * 1e3:g} ms" for dt in dts) + " |")
    print("|---|---|---|" + "---|" * len(dts))
    for rho_s in [float(v) for v in a.rho_s.split(",")]:
        m_s = rho_s * a.thickness
        omega = bl ** 2 / a.span ** 2 * np.sqrt(D / m_s)
        k = m_s * omega ** 2  # modal stiffness per unit modal mass area: independent of rho_s
        gains = [m_a / (m_s + (a.newmark_gamma * dt * a.rayleigh_beta + a.newmark_beta * dt * dt) * k) for dt in dts]
        print(f"| {rho_s:g} | {m_a / m_s:.2f} | {omega / (2 * np.pi):.1f} | " + " | ".join(f"{g:.2f}" for g in gains) + " |")


if __name__ == "__main__":
    main()
