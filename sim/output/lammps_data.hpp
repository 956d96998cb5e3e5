#pragma once
// Reader for LAMMPS/LIGGGHTS data files of atom style sphere (write_data):
// header counts and box, an "Atoms" section (id type diameter density x y z
// [ix iy iz]) and an optional "Velocities" section (id vx vy vz wx wy wz).
// Lets jamscope start from beds settled by other codes, for like-for-like
// benchmarks.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/scene/scene.hpp"
#include "sim/geometry/vec.hpp"

namespace jam {

struct LammpsAtom {
  std::int64_t id = 0;
  int type = 1;
  double diameter = 0.0;  // [m]
  double density = 0.0;   // [kg m-3]
  Vec3 x = Vec3::Zero(), v = Vec3::Zero(), omega = Vec3::Zero();
};

struct LammpsData {
  Vec3 lower = Vec3::Zero(), upper = Vec3::Zero();
  std::vector<LammpsAtom> atoms;  // in file order
};

// Throws IoError naming the file and line on anything malformed.
LammpsData read_lammps_data(const std::string& path);

// Appends the atoms to the scene as particles of one material (ids kept).
void append_particles(Scene& scene, const LammpsData& data, const std::string& material);

}  // namespace jam
