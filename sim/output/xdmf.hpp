#pragma once
// The XDMF (v3) sidecar of a dump: a small XML file next to run.h5 (run.xdmf) that tells
// ParaView (and VisIt) how to read the particle frames straight from the HDF5 datasets,
// so the dump needs no conversion to be looked at. It holds no data, only references:
// a temporal collection with one grid per particle frame, each a Polyvertex point cloud
// whose geometry is the hyperslab [k, :, :] of /particles/grains/position/value and whose
// point attributes are radius (fixed, by slot), velocity and id (hyperslabs of frame k).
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

// "dir/run.h5" -> "dir/run.xdmf" (any other name: name + ".xdmf").
std::string xdmf_path_for(const std::string& h5_path);

// The XML text for the frames.
std::string xdmf_text(const XdmfFrames& frames);

// Writes the sidecar atomically (path.tmp, then rename), so a viewer that opens it at any
// moment sees a complete file that matches frames already in the dump. Throws IoError.
void write_xdmf(const std::string& path, const XdmfFrames& frames);

}  // namespace jam
