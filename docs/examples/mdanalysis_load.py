"""Load a jamscope dump into MDAnalysis (tested with Debian's python3-mdanalysis 2.4.2).

    python3 docs/examples/mdanalysis_load.py run.h5

jamscope writes SI units (m, s, m s-1) and its box edges per frame as [T, 3]. MDAnalysis's
H5MD reader knows no metre and reads edges as [T, 3, 3], so it stops at "length unit 'm'
is not recognized". The dump itself is not bent for it (docs/dump-format.md): instead this
reads the datasets with h5py, converts to MDAnalysis's units (Angstrom, ps) here, in one
place, and hands them to MDAnalysis's MemoryReader. Everything MDAnalysis does with a
trajectory then works (selections, RDFs, MSDs, writers); the radius is the topology's
`radii`, the particle id its `ids`, and the exact frame times (s) are in `u.jamscope_times`.
"""
import sys

import h5py
import MDAnalysis as mda
import numpy as np
from MDAnalysis.coordinates.memory import MemoryReader

ANGSTROM_PER_M = 1e10
PS_PER_S = 1e12


def load(path):
    with h5py.File(path, "r") as f:
        g = f["particles/grains"]
        pos = g["position/value"][:] * ANGSTROM_PER_M                 # [T, N, 3]
        vel = g["velocity/value"][:] * (ANGSTROM_PER_M / PS_PER_S)    # Angstrom/ps
        times = g["position/time"][:]                                  # s
        edges = g["box/edges/value"][:] * ANGSTROM_PER_M               # [T, 3]
        radius = g["radius"][:] * ANGSTROM_PER_M
        ids = g["id/value"][0]
    u = mda.Universe.empty(pos.shape[1], trajectory=False)
    dims = np.zeros((len(times), 6))
    dims[:, :3] = edges
    dims[:, 3:] = 90.0
    # MemoryReader takes one time step: the mean spacing of the frames (exact times kept below).
    dt = float(np.mean(np.diff(times))) * PS_PER_S if len(times) > 1 else 1.0
    u.load_new(pos, format=MemoryReader, velocities=vel, dimensions=dims, dt=dt)
    u.add_TopologyAttr("radii", radius)
    u.add_TopologyAttr("ids", ids)
    u.jamscope_times = times
    return u


if __name__ == "__main__":
    u = load(sys.argv[1])
    u.trajectory[-1]
    present = u.atoms[~np.isnan(u.atoms.positions[:, 0])]
    print(f"{len(u.trajectory)} frames, {len(u.atoms)} particles; last frame t = {u.jamscope_times[-1]:.6g} s, "
          f"{len(present)} particles present, centre of mass "
          f"{np.round(present.center_of_geometry() / ANGSTROM_PER_M * 1e3, 4)} mm")
