#pragma once
// The XDMF sidecars of a dump: small XML files next to run.h5 that tell ParaView (and
// VisIt) how to read the particle frames straight from the HDF5 datasets, so the dump needs
// no conversion to be looked at. They hold no data, only references: a temporal
// collection with one grid per particle frame, each a Polyvertex point cloud whose geometry
// is frame k of /particles/grains/position/value and whose point attributes are radius
// (fixed, by slot), velocity and id (frame k).
//
// Two files, because ParaView's two XDMF readers read "frame k of a [T, N, 3] dataset" in
// forms the other one refuses (both checked with ParaView 5.11, tests/apps/paraview_xdmf.sh):
//   run.xdmf   the XDMF 3 form, an HDF reference with its slab after a pipe
//              ("run.h5:/…/value|k 0 0:1 1 1:1 N 3:T N 3"): ParaView's default readers
//              for .xdmf (Xdmf3ReaderS/T). The legacy reader shows 0 points in it.
//   run.xdmf2  the XDMF 2 form, ItemType="HyperSlab": ParaView's legacy "XDMF Reader"
//              (the only one it offers for .xdmf2) and VisIt. The XDMF 3 readers skip it
//              ("Skipping unrecognized array type [None]").
//
// Empty slots (removed particles) keep their place in every frame, with id -1 and NaN
// position/velocity (docs/dump-format.md): filter on id >= 0 to hide them.
#include <cstddef>
#include <string>
#include <vector>

namespace jam {

struct XdmfFrames {
  std::string h5_file;         // as the XDMF names it: the dump's file name, relative to the sidecar
  std::size_t slots = 0;       // N
  std::vector<double> times;   // one per particle frame [s]
};

enum class XdmfForm { xdmf3_pipe, xdmf2_hyperslab };

// "dir/run.h5" -> "dir/run.xdmf" (any other name: name + ".xdmf"), and the same + "2".
std::string xdmf_path_for(const std::string& h5_path);
std::string xdmf2_path_for(const std::string& h5_path);

// The XML text for the frames.
std::string xdmf_text(const XdmfFrames& frames, XdmfForm form = XdmfForm::xdmf3_pipe);

// Writes the sidecar atomically (path.tmp, then rename), so a viewer that opens it at any
// moment sees a complete file that matches frames already in the dump. Throws IoError.
void write_xdmf(const std::string& path, const XdmfFrames& frames, XdmfForm form);

}  // namespace jam
