# Run by tests/apps/paraview_xdmf.sh under pvbatch: opens a dump's two XDMF sidecars with
# ParaView's readers and compares what they show with the HDF5 file itself.
#   pvbatch paraview_xdmf.py RUN.h5
import math
import sys

import h5py
import numpy as np
from paraview import servermanager as sm
from paraview.simple import OpenDataFile, XDMFReader, Xdmf3ReaderS, Xdmf3ReaderT
from vtkmodules.util.numpy_support import vtk_to_numpy

h5_path = sys.argv[1]
xdmf3 = h5_path[:-3] + ".xdmf"
xdmf2 = xdmf3 + "2"
h5 = h5py.File(h5_path, "r")
g = h5["particles/grains"]
times = g["position/time"][:]
position, velocity, ids, radius = g["position/value"], g["velocity/value"], g["id/value"], g["radius"][:]
T, N = position.shape[0], position.shape[1]
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def same(a, b):
    a, b = np.asarray(a, dtype=float).ravel(), np.asarray(b, dtype=float).ravel()
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


def first_block(d):
    if d.IsA("vtkMultiBlockDataSet"):
        it = d.NewIterator()
        it.InitTraversal()
        return it.GetCurrentDataObject()
    return d


for label, reader in [("run.xdmf, Xdmf3ReaderS", Xdmf3ReaderS(FileName=[xdmf3])),
                      ("run.xdmf, Xdmf3ReaderT", Xdmf3ReaderT(FileName=[xdmf3])),
                      ("run.xdmf2, XDMF Reader (legacy)", XDMFReader(FileNames=[xdmf2]))]:
    reader.UpdatePipelineInformation()
    steps = list(reader.TimestepValues)
    check(len(steps) == T and all(math.isclose(s, t, rel_tol=0, abs_tol=0) for s, t in zip(steps, times)),
          f"{label}: {len(steps)} time steps, the dump has {T}")
    for k in sorted({0, T // 2, T - 1}):
        reader.UpdatePipeline(times[k])
        d = first_block(sm.Fetch(reader))
        pd = d.GetPointData()
        check(d.GetNumberOfPoints() == N, f"{label}, frame {k}: {d.GetNumberOfPoints()} points of {N}")
        if d.GetNumberOfPoints() != N:
            continue
        check(same(vtk_to_numpy(d.GetPoints().GetData()), position[k]), f"{label}, frame {k}: positions bit-equal")
        for name, want in [("velocity", velocity[k]), ("id", ids[k]), ("radius", radius)]:
            a = pd.GetArray(name)
            check(a is not None and same(vtk_to_numpy(a), want), f"{label}, frame {k}: {name} bit-equal")

# What ParaView opens each file with when the user does not choose.
for path, want in [(xdmf3, ("Xdmf3ReaderS", "Xdmf3ReaderT")), (xdmf2, ("XdmfReader",))]:
    name = OpenDataFile(path).GetXMLName()
    check(name in want, f"{path.rsplit('/', 1)[-1]} opens by default with {name}")

print("PASS: ParaView reads both sidecars" if not failures else f"FAIL: {len(failures)} checks")
sys.exit(1 if failures else 0)
