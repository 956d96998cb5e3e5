#include "sim/output/lammps_data.hpp"

#include <cctype>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "sim/schema/errors.hpp"

namespace jam {

namespace {

std::string strip_comment(const std::string& line) {
  const auto hash = line.find('#');
  return hash == std::string::npos ? line : line.substr(0, hash);
}

// Section keywords are words (Atoms, Velocities, Masses, ...); data rows start with a number.
bool is_section(const std::string& s) { return std::isalpha(static_cast<unsigned char>(s[0])) && std::isupper(static_cast<unsigned char>(s[0])); }

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

LammpsData read_lammps_data(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open LAMMPS data file");
  LammpsData d;
  std::string line;
  long lineno = 0;
  const auto fail = [&](const std::string& what) {
    throw IoError(path + ": line " + std::to_string(lineno) + ": " + what);
  };
  std::getline(in, line);  // the first line is a free-form title
  ++lineno;
  long n_atoms = -1;
  // Header: counts and box bounds, up to the first section keyword.
  std::string section;
  while (section.empty() && std::getline(in, line)) {
    ++lineno;
    const std::string s = trimmed(strip_comment(line));
    if (s.empty()) continue;
    if (is_section(s)) {
      section = s;
      break;
    }
    std::istringstream ss(s);
    const auto ends_with = [&](const std::string& tail) {
      return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
    };
    if (ends_with(" atoms")) {
      ss >> n_atoms;
      if (!ss || n_atoms < 0) fail("expected '<count> atoms'");
    } else if (ends_with("xlo xhi")) {
      if (!(ss >> d.lower.x() >> d.upper.x())) fail("expected 'xlo xhi' bounds");
    } else if (ends_with("ylo yhi")) {
      if (!(ss >> d.lower.y() >> d.upper.y())) fail("expected 'ylo yhi' bounds");
    } else if (ends_with("zlo zhi")) {
      if (!(ss >> d.lower.z() >> d.upper.z())) fail("expected 'zlo zhi' bounds");
    }  // other header lines (atom types, tilt factors) do not matter here
  }
  if (n_atoms < 0) fail("no '<count> atoms' line in the header");
  std::unordered_map<std::int64_t, std::size_t> index;
  bool have_atoms = false;
  while (!section.empty()) {
    std::string next;
    long read = 0;
    while (std::getline(in, line)) {
      ++lineno;
      const std::string s = trimmed(strip_comment(line));
      if (s.empty()) {
        continue;
      }
      if (is_section(s)) {
        next = s;
        break;
      }
      std::istringstream ss(s);
      if (section == "Atoms") {
        LammpsAtom a;
        ss >> a.id >> a.type >> a.diameter >> a.density >> a.x.x() >> a.x.y() >> a.x.z();
        if (!ss) fail("expected 'id type diameter density x y z' (atom style sphere)");
        if (a.diameter <= 0.0) fail("diameter must be > 0");
        index[a.id] = d.atoms.size();
        d.atoms.push_back(a);
      } else if (section == "Velocities") {
        std::int64_t id;
        Vec3 v, omega;
        ss >> id >> v.x() >> v.y() >> v.z() >> omega.x() >> omega.y() >> omega.z();
        if (!ss) fail("expected 'id vx vy vz wx wy wz'");
        const auto it = index.find(id);
        if (it == index.end()) fail("velocity for unknown atom id " + std::to_string(id));
        d.atoms[it->second].v = v;
        d.atoms[it->second].omega = omega;
      }
      ++read;
    }
    if (section == "Atoms") {
      have_atoms = true;
      if (read != n_atoms)
        fail("Atoms section holds " + std::to_string(read) + " atoms, the header says " + std::to_string(n_atoms));
    }
    section = next;
  }
  if (!have_atoms) throw IoError(path + ": no Atoms section");
  return d;
}

void append_particles(Scene& scene, const LammpsData& data, const std::string& material) {
  for (const LammpsAtom& a : data.atoms) {
    ParticleSpec p;
    p.id = a.id;
    p.position = a.x;
    p.velocity = a.v;
    p.angular_velocity = a.omega;
    p.radius = 0.5 * a.diameter;
    p.material = material;
    scene.particles.push_back(p);
  }
}

}  // namespace jam
