#!/usr/bin/env python3
"""Writes the small LIGGGHTS-format example of docs/import.md (run once; the files are
committed). Six particles resting on a base (z = 0), a blade (mesh 1) passing at 5 mm/s,
dt = 1e-5 s, 0.12 s; the wall-force table carries one short (~1.5 ms) and one long
(~12 ms) force peak over a noisy baseline, as a jam would leave in the base force."""
import math
import random

DT = 1e-5
STEPS = [0, 6000, 12000]
BOX = "ITEM: BOX BOUNDS ff pp ff\n0 0.004\n0 0.001\n0 0.0015\n"
P = [  # id, type, x, y, r
    (1, 1, 0.00101234, 0.00021357, 50e-6), (2, 1, 0.00111234, 0.00021357, 50e-6), (3, 1, 0.00163579, 0.00061113, 65e-6),
    (4, 1, 0.00224681, 0.00042468, 40e-6), (5, 1, 0.00281357, 0.00080246, 80e-6), (6, 1, 0.00342468, 0.00031357, 60e-6)]
F_PAIR = 2e-4  # N, the 1-2 contact
with open("particles.dump", "w") as f:
    for s in STEPS:
        f.write(f"ITEM: TIMESTEP\n{s}\nITEM: NUMBER OF ATOMS\n{len(P)}\n{BOX}")
        f.write("ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius\n")
        for i, t, x, y, r in reversed(P):  # LIGGGHTS does not sort by id
            f.write(f"{i} {t} {x:.6g} {y:.6g} {r:.6g} 0 0 0 0 0 0 {r:.6g}\n")
def local_header(compute):
    # The 19 columns of a LIGGGHTS pair/gran/local or wall/gran/local compute.
    return "ITEM: ENTRIES " + " ".join(f"c_{compute}[{k}]" for k in range(1, 20)) + "\n"
with open("pairs.dump", "w") as f:
    for s in STEPS:
        f.write(f"ITEM: TIMESTEP\n{s}\nITEM: NUMBER OF ENTRIES\n1\n{BOX}")
        f.write(local_header("pl"))
        f.write(f"0.00101234 0.00021357 5e-05 0.00111234 0.00021357 5e-05 1 2 0 {-F_PAIR} 0 0 {-F_PAIR} 0 0 0 0 0 0\n")
with open("walls.dump", "w") as f:
    for s in STEPS:
        f.write(f"ITEM: TIMESTEP\n{s}\nITEM: NUMBER OF ENTRIES\n{len(P)}\n{BOX}")
        f.write(local_header("wl"))
        for i, t, x, y, r in P:
            w = 2650 * 4 / 3 * math.pi * r**3 * 9.81  # the weight, carried by the base
            f.write(f"{x:.6g} {y:.6g} 0 {x:.6g} {y:.6g} {r:.6g} 0 {i} {i} 0 0 {w:.6g} 0 0 {w:.6g} 0 0 0 1e-07\n")
rng = random.Random(1)
LEVEL, SIGMA = 20e-3, 0.4e-3
def bump(t, t0, rise, fall, h):
    if t < t0:
        return 0.0
    return h * (1 - math.exp(-(t - t0) / rise)) * math.exp(-(t - t0) / fall)
with open("walls.txt", "w") as f:
    f.write("# Fix print output for fix out\n")
    f.write("# step base_fx base_fy base_fz blade_fx blade_fy blade_fz blade_x blade_z\n")
    for s in range(0, 12001, 10):
        t = s * DT
        jam = bump(t, 0.050, 2e-4, 6e-4, 0.05) + bump(t, 0.080, 1e-3, 6e-3, 0.04)
        fz = LEVEL + jam + rng.gauss(0, SIGMA)
        fx = 0.5 * (LEVEL + jam) + rng.gauss(0, SIGMA)
        x = 1e-4 + 5e-3 * max(0.0, t - 0.002)
        f.write(f"{s} {fx:.6g} 0 {-fz:.6g} {-fx:.6g} 0 {0.3 * fz:.6g} {x:.6g} 0.0001\n")
