#include "sim/output/xdmf.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "sim/schema/errors.hpp"
#include "sim/schema/markup.hpp"
#include "sim/schema/schema.hpp"
#include "sim/schema/atomic_file.hpp"

namespace jam {

namespace {

namespace sc = jam::schema;

// Times with all 17 digits: a viewer's time must select the frame the dump holds.
std::string time_text(double t) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", t);
  return buf;
}

// Frame k of a [T, N, c] dataset (c = 0: [T, N]): start (k, 0, 0), stride 1, count
// (1, N, c), shaped [N, c] (what a plain per-point array would be). XDMF 3 writes the slab
// after a pipe in the reference; XDMF 2 as a HyperSlab item around the whole dataset.
void frame_of(std::ostringstream& x, const XdmfFrames& f, std::size_t k, const std::string& dataset,
              std::size_t components, const char* number_type, const char* indent, XdmfForm form) {
  const std::size_t T = f.times.size(), N = f.slots;
  const std::string ref = sc::markup_escape(f.h5_file) + ":" + dataset;
  if (form == XdmfForm::xdmf3_pipe) {
    x << indent << "<DataItem Dimensions=\"" << N;
    if (components > 0) x << ' ' << components;
    x << "\" NumberType=\"" << number_type << "\" Precision=\"8\" Format=\"HDF\">" << ref << '|';
    if (components > 0) {
      x << k << " 0 0:1 1 1:1 " << N << ' ' << components << ':' << T << ' ' << N << ' ' << components;
    } else {
      x << k << " 0:1 1:1 " << N << ':' << T << ' ' << N;
    }
    x << "</DataItem>\n";
    return;
  }
  if (components > 0) {
    x << indent << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << N << ' ' << components
      << "\" Type=\"HyperSlab\">\n"
      << indent << "  <DataItem Dimensions=\"3 3\" Format=\"XML\">" << k << " 0 0 1 1 1 1 " << N << ' '
      << components << "</DataItem>\n"
      << indent << "  <DataItem Dimensions=\"" << T << ' ' << N << ' ' << components << "\" NumberType=\""
      << number_type << "\" Precision=\"8\" Format=\"HDF\">" << ref << "</DataItem>\n";
  } else {
    x << indent << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << N << "\" Type=\"HyperSlab\">\n"
      << indent << "  <DataItem Dimensions=\"3 2\" Format=\"XML\">" << k << " 0 1 1 1 " << N << "</DataItem>\n"
      << indent << "  <DataItem Dimensions=\"" << T << ' ' << N << "\" NumberType=\"" << number_type
      << "\" Precision=\"8\" Format=\"HDF\">" << ref << "</DataItem>\n";
  }
  x << indent << "</DataItem>\n";
}

}  // namespace

std::string xdmf_path_for(const std::string& h5_path) {
  const std::filesystem::path p(h5_path);
  if (p.extension() == ".h5") return std::filesystem::path(p).replace_extension(".xdmf").string();
  return h5_path + ".xdmf";
}

std::string xdmf2_path_for(const std::string& h5_path) { return xdmf_path_for(h5_path) + "2"; }

std::string xdmf_text(const XdmfFrames& f, XdmfForm form) {
  std::ostringstream x;
  const std::size_t N = f.slots;
  x << "<?xml version=\"1.0\" ?>\n"
    << "<!-- Written by jamscope next to its dump; references " << sc::markup_escape(f.h5_file)
    << (form == XdmfForm::xdmf3_pipe ? ". For ParaView's XDMF 3 readers (its default for .xdmf); the legacy XDMF Reader "
                                        "and VisIt read the .xdmf2 beside it"
                                      : ". For ParaView's legacy XDMF Reader and VisIt; ParaView's XDMF 3 readers read "
                                        "the .xdmf beside it")
    << " (docs/dump-format.md). Empty slots: id -1, NaN position. -->\n"
    << "<Xdmf Version=\"" << (form == XdmfForm::xdmf3_pipe ? "3.0" : "2.0") << "\">\n"
    << "  <Domain>\n"
    << "    <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  const std::string position = std::string(sc::position) + "/" + sc::value;
  const std::string velocity = std::string(sc::velocity) + "/" + sc::value;
  const std::string id = std::string(sc::id) + "/" + sc::value;
  for (std::size_t k = 0; k < f.times.size(); ++k) {
    x << "      <Grid Name=\"frame " << k << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << time_text(f.times[k]) << "\"/>\n"
      << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << N << "\" NodesPerElement=\"1\"/>\n"
      << "        <Geometry GeometryType=\"XYZ\">\n";
    frame_of(x, f, k, position, 3, "Float", "          ", form);
    x << "        </Geometry>\n"
      << "        <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      << "          <DataItem Dimensions=\"" << N << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
      << sc::markup_escape(f.h5_file) << ":" << sc::radius << "</DataItem>\n"
      << "        </Attribute>\n"
      << "        <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n";
    frame_of(x, f, k, velocity, 3, "Float", "          ", form);
    x << "        </Attribute>\n"
      << "        <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">\n";
    frame_of(x, f, k, id, 0, "Int", "          ", form);
    x << "        </Attribute>\n"
      << "      </Grid>\n";
  }
  x << "    </Grid>\n"
    << "  </Domain>\n"
    << "</Xdmf>\n";
  return x.str();
}

void write_xdmf(const std::string& path, const XdmfFrames& frames, XdmfForm form) {
  schema::write_file_atomically(path, xdmf_text(frames, form), "sidecar");
}

}  // namespace jam
