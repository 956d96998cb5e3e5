# A LAMMPS text dump (dump custom: id type x y z vx vy vz radius) of a heap at rest with a
# known angle, for the tests of `jamscope repose` (tests/apps/repose_cli.sh,
# tests/browser/report_in_browser.sh): centres uniform inside a cone of the given angle and
# base radius, the paper's 13 sand sizes (log-normal number fractions about 138 um,
# docs/model-notes.md), each kept when its top lies under the cone.
#   python3 synthetic_heap.py OUT.dump ANGLE_DEG BASE_RADIUS_M PARTICLES [SEED]
import math
import random
import sys


def heap(angle_deg, base_radius, n, seed, centre=(2e-3, -1e-3)):
    random.seed(seed)
    sizes = [10 ** (1.90 + 0.06 * i) * 1e-6 for i in range(13)]
    weights = [math.exp(-0.5 * (math.log(s / 138e-6) / 0.27) ** 2) for s in sizes]
    t = math.tan(math.radians(angle_deg))
    height = base_radius * t
    rows = []
    while len(rows) < n:
        x, y = random.uniform(-base_radius, base_radius), random.uniform(-base_radius, base_radius)
        d = random.choices(sizes, weights)[0]
        z = random.uniform(0, height) + d / 2
        if z + d / 2 <= height - math.hypot(x, y) * t:
            rows.append((x + centre[0], y + centre[1], z, d / 2))
    return rows


def write(path, rows):
    with open(path, "w") as f:
        f.write(f"ITEM: TIMESTEP\n5000\nITEM: NUMBER OF ATOMS\n{len(rows)}\nITEM: BOX BOUNDS ff ff ff\n"
                "-8e-3 8e-3\n-8e-3 8e-3\n0 8e-3\nITEM: ATOMS id type x y z vx vy vz radius\n")
        for i, (x, y, z, r) in enumerate(rows):
            f.write(f"{i + 1} 1 {x:.9g} {y:.9g} {z:.9g} 0 0 0 {r:.9g}\n")


if __name__ == "__main__":
    out, angle, radius, n = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
    seed = int(sys.argv[5]) if len(sys.argv) > 5 else 1
    write(out, heap(angle, radius, n, seed) if n > 3 else
          [(0, 0, 7e-5, 7e-5), (2e-4, 0, 7e-5, 7e-5), (1e-4, 0, 2e-4, 7e-5)][:n])
