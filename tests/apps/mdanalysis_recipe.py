# The MDAnalysis recipe of docs/dump-format.md (docs/examples/mdanalysis_load.py) on a dump:
# every frame's positions and velocities equal the HDF5 file's in MDAnalysis's units, the
# radii and ids come along, an MDAnalysis selection works on them, and string attributes
# read as str. Exit 77 (skipped)
# where MDAnalysis is not installed.
#   python3 mdanalysis_recipe.py RUN.h5
import os
import sys

try:
    import MDAnalysis  # noqa: F401
except ImportError:
    print("SKIP: MDAnalysis is not installed (apt-get install python3-mdanalysis)")
    sys.exit(77)
import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "docs", "examples"))
from mdanalysis_load import ANGSTROM_PER_M, PS_PER_S, load  # noqa: E402

path = sys.argv[1]
u = load(path)
g = h5py.File(path, "r")["particles/grains"]
T, N = g["position/value"].shape[:2]
ok = len(u.trajectory) == T and len(u.atoms) == N
for k, ts in enumerate(u.trajectory):
    # MemoryReader keeps float32 by default: compare at its precision.
    ok &= np.allclose(ts.positions, g["position/value"][k] * ANGSTROM_PER_M, rtol=1e-6, atol=0, equal_nan=True)
    ok &= np.allclose(ts.velocities, g["velocity/value"][k] * ANGSTROM_PER_M / PS_PER_S, rtol=1e-6, atol=1e-9,
                      equal_nan=True)
    ok &= np.allclose(ts.dimensions[:3], g["box/edges/value"][k] * ANGSTROM_PER_M, rtol=1e-6)
ok &= np.allclose(u.atoms.radii, g["radius"][:] * ANGSTROM_PER_M, rtol=1e-6)
ok &= bool(np.all(u.atoms.ids == g["id/value"][0]))
# h5py reads the dump's string attributes as str (variable-length UTF-8), so MDAnalysis's own
# H5MD reader gets past the time unit ("time unit 'b's''" with fixed-length strings) and
# stops only at the metre, which it does not know: the reason for the recipe.
unit = g["position/time"].attrs["unit"]
ok &= isinstance(unit, str) and unit == "s"
try:
    from MDAnalysis.coordinates.H5MD import H5MDReader
    H5MDReader(path)
    direct = "opened"
except Exception as e:  # noqa: BLE001 - the message is what is checked
    direct = str(e)
ok &= "length unit 'm'" in direct
print(f"time unit {unit!r} ({type(unit).__name__}); MDAnalysis's H5MD reader alone: {direct[:60]}")
big = u.select_atoms(f"prop radius > {np.median(u.atoms.radii)}")
ok &= 0 < len(big) < N
print(f"{len(u.trajectory)} frames of {len(u.atoms)} particles; {len(big)} above the median radius")
print("PASS: MDAnalysis reads the dump through the recipe" if ok else "FAIL: the recipe's values differ from the dump")
sys.exit(0 if ok else 1)
