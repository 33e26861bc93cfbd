// SPDX-License-Identifier: MIT
#include "dem/io/xdmf.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

#include "dem/error.hpp"

namespace dem::io {
namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

/// Writes the XML of one grid into a stream; `file` is the HDF5 file name as the sidecar sees it.
class Writer {
 public:
  Writer(std::ostringstream& out, std::string file) : out_(out), file_(std::move(file)) {}

  void data(const std::string& indent, const std::string& dims, bool integer, const std::string& path) {
    out_ << indent << "<DataItem Dimensions=\"" << dims << "\" NumberType=\"" << (integer ? "Int" : "Float")
         << "\" Precision=\"8\" Format=\"HDF\">" << file_ << ':' << path << "</DataItem>\n";
  }
  void attribute(const std::string& indent, const std::string& name, bool vector, bool integer, bool cell,
                 std::size_t n, const std::string& path) {
    out_ << indent << "<Attribute Name=\"" << name << "\" AttributeType=\"" << (vector ? "Vector" : "Scalar")
         << "\" Center=\"" << (cell ? "Cell" : "Node") << "\">\n";
    data(indent + "  ", std::to_string(n) + (vector ? " 3" : ""), integer, path);
    out_ << indent << "</Attribute>\n";
  }
  void geometry(const std::string& indent, std::size_t n, const std::string& path) {
    out_ << indent << "<Geometry GeometryType=\"XYZ\">\n";
    data(indent + "  ", std::to_string(n) + " 3", false, path);
    out_ << indent << "</Geometry>\n";
  }
  void points(const std::string& indent, std::size_t n) {
    out_ << indent << "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
         << "\" NodesPerElement=\"1\"/>\n";
  }
  /// Particles at the state stored in `group` ("/particles" or a snapshot).
  void particles(const std::string& indent, const std::string& name, const XdmfLayout& l, const std::string& group,
                 const XdmfLayout::Snapshot* time) {
    const std::size_t n = l.particles;
    out_ << indent << "<Grid Name=\"" << name << "\" GridType=\"Uniform\">\n";
    const std::string in = indent + "  ";
    if (time != nullptr) out_ << in << "<Time Value=\"" << number(time->time_s) << "\"/>\n";
    points(in, n);
    geometry(in, n, group + "/position_m");
    attribute(in, "radius_m", false, false, false, n, "/particles/radius_m");
    attribute(in, "velocity_mps", true, false, false, n, group + "/velocity_mps");
    attribute(in, "displacement_m", true, false, false, n, group + "/displacement_m");
    attribute(in, "broken_bonds", false, true, false, n, group + "/broken_bonds");
    out_ << indent << "</Grid>\n";
  }
  /// Bonds as two-point polylines between the particle centres of `group`, status per line.
  void bonds(const std::string& indent, const std::string& name, const XdmfLayout& l, const std::string& group,
             const std::string& status_path, const XdmfLayout::Snapshot* time) {
    out_ << indent << "<Grid Name=\"" << name << "\" GridType=\"Uniform\">\n";
    const std::string in = indent + "  ";
    if (time != nullptr) out_ << in << "<Time Value=\"" << number(time->time_s) << "\"/>\n";
    out_ << in << "<Topology TopologyType=\"Polyline\" NumberOfElements=\"" << l.bonds
         << "\" NodesPerElement=\"2\">\n";
    data(in + "  ", std::to_string(l.bonds) + " 2", true, "/bonds/ends");
    out_ << in << "</Topology>\n";
    geometry(in, l.particles, group + "/position_m");
    attribute(in, "status", false, true, true, l.bonds, status_path);
    out_ << indent << "</Grid>\n";
  }
  void breaks(const std::string& indent, const XdmfLayout& l) {
    out_ << indent << "<Grid Name=\"breaks\" GridType=\"Uniform\">\n";
    const std::string in = indent + "  ";
    points(in, l.breaks);
    geometry(in, l.breaks, "/breaks/position_m");
    attribute(in, "mode", false, true, false, l.breaks, "/breaks/mode");
    attribute(in, "time_s", false, false, false, l.breaks, "/breaks/time_s");
    out_ << indent << "</Grid>\n";
  }

 private:
  static std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
  }
  std::ostringstream& out_;
  std::string file_;
};

}  // namespace

std::string snapshot_group(std::size_t i) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%04zu", i);
  return buf;
}

std::filesystem::path xdmf_path(const std::filesystem::path& h5_path) {
  std::filesystem::path p = h5_path;
  return p.replace_extension(".xdmf");
}

std::string xdmf_text(const std::filesystem::path& h5_path, const XdmfLayout& l) {
  std::ostringstream out;
  Writer w(out, xml_escape(h5_path.filename().string()));
  out << "<?xml version=\"1.0\" ?>\n"
      << "<!-- demcal: datasets of " << xml_escape(h5_path.filename().string())
      << " (docs/visualisation.md); open with `paraview " << xml_escape(xdmf_path(h5_path).filename().string())
      << "` -->\n"
      << "<Xdmf Version=\"2.0\">\n  <Domain>\n";
  w.particles("    ", "particles", l, "/particles", nullptr);
  if (l.bonds > 0) w.bonds("    ", "bonds", l, "/particles", "/bonds/status", nullptr);
  if (l.breaks > 0) w.breaks("    ", l);
  if (!l.snapshots.empty()) {
    out << "    <Grid Name=\"particles over time\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t i = 0; i < l.snapshots.size(); ++i) {
      w.particles("      ", "particles " + snapshot_group(i), l, l.snapshots[i].group, &l.snapshots[i]);
    }
    out << "    </Grid>\n";
    if (l.bonds > 0) {
      out << "    <Grid Name=\"bonds over time\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
      for (std::size_t i = 0; i < l.snapshots.size(); ++i) {
        w.bonds("      ", "bonds " + snapshot_group(i), l, l.snapshots[i].group, l.snapshots[i].group + "/status",
                &l.snapshots[i]);
      }
      out << "    </Grid>\n";
    }
  }
  out << "  </Domain>\n</Xdmf>\n";
  return out.str();
}

void write_xdmf(const std::filesystem::path& h5_path, const XdmfLayout& layout) {
  if (layout.particles == 0) return;
  const std::filesystem::path target = xdmf_path(h5_path);
  std::filesystem::path tmp = target;
  tmp += ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << xdmf_text(h5_path, layout);
    f.close();
    if (!f) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw InputError(target.string() + ": cannot write the XDMF sidecar");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(target.string() + ": cannot write the XDMF sidecar: " + ec.message());
  }
}

}  // namespace dem::io
