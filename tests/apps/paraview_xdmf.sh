# ParaView's XDMF readers on a dump's sidecars (issue 15): the XDMF 3 readers on RUN.xdmf,
# the legacy XDMF Reader on RUN.xdmf2, each showing the frames, points and arrays of the
# HDF5 file bit for bit. Skipped (exit 77) where ParaView is not installed: Debian's
# paraview + python3-paraview + xvfb, which scripts/deps.sh leaves out (about 1 GB).
#   paraview_xdmf.sh RUN.h5
set -u
dump=$1
pvbatch=$(command -v pvbatch || command -v pvbatch3.11 || ls /usr/bin/pvbatch3.* 2>/dev/null | head -1 || true)
if [ -z "$pvbatch" ] || ! command -v xvfb-run > /dev/null; then
  echo "SKIP: ParaView's pvbatch or xvfb-run is not installed (apt-get install paraview python3-paraview xvfb)"
  exit 77
fi
[ -e "${dump%.h5}.xdmf" ] && [ -e "${dump%.h5}.xdmf2" ] || { echo "FAIL: no ${dump%.h5}.xdmf or .xdmf2"; exit 1; }
# pvbatch's Python is Debian's, which has h5py (scripts/deps.sh installs python3-h5py).
PATH=/usr/bin:$PATH timeout 240 xvfb-run -a "$pvbatch" "$(dirname "$0")/paraview_xdmf.py" "$dump" 2>&1 |
  grep -v "^$" | grep -E "^(ok|FAIL|PASS|SKIP|Traceback|  File|[A-Za-z]*Error)"
exit "${PIPESTATUS[0]}"
