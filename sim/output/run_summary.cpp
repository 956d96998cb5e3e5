#include "sim/output/run_summary.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "sim/core/energy.hpp"
#include "sim/schema/atomic_file.hpp"
#include "sim/schema/errors.hpp"

namespace jam {

void WallTrace::record(const World& world) {
  time.push_back(world.time);
  std::vector<Vec3> f;
  for (const Wall& wall : world.walls) f.push_back(wall.force);
  force.push_back(std::move(f));
}

void write_run_summary(const std::string& out_dir, const World& world, const RunStats& st, const WallTrace& trace,
                       double t_rayleigh, const std::string& scene_name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw IoError(out_dir + ": cannot create output directory (" + ec.message() + ")");
  nlohmann::json j;
  j["schema"] = "jamscope.run/1";
  j["scene"] = scene_name;
  j["time"] = world.time;
  j["steps"] = world.step;
  j["time_step"] = world.dt;
  j["rayleigh_time"] = t_rayleigh;
  j["particles"] = world.p.size();
  j["removed"] = world.removed;
  j["removed_ids"] = world.removed_ids;
  j["deep_overlaps"] = {{"threshold", kDeepOverlapFraction},
                        {"deepest", world.overlap.deepest},
                        {"step", world.overlap.step},
                        {"ids", {world.overlap.id_i, world.overlap.id_j}},
                        {"pair_steps", world.overlap.deep_pair_steps}};
  j["wall_seconds"] = st.wall_seconds;
  j["particle_steps_per_second"] = st.wall_seconds > 0 ? st.particle_steps / st.wall_seconds : 0.0;
  j["threads"] = omp_get_max_threads();
  if (!world.rough.empty()) j["base_roughness_ra"] = world.rough.ra;
  const Energy e = energy(world);
  j["kinetic_energy"] = e.kinetic;
  j["rotational_energy"] = e.rotational;
  nlohmann::json walls = nlohmann::json::array();
  for (std::size_t k = 0; k < world.walls.size(); ++k) {
    nlohmann::json f = nlohmann::json::array();
    for (const auto& fr : trace.force) f.push_back({fr[k].x(), fr[k].y(), fr[k].z()});
    walls.push_back({{"name", world.walls[k].name}, {"force", f}});
  }
  j["walls"] = walls;
  j["frame_times"] = trace.time;
  schema::write_file_atomically(fs::path(out_dir) / "summary.json", j.dump(2) + "\n");

  std::string csv = "id,x,y,z,vx,vy,vz,wx,wy,wz,radius\n";
  std::vector<std::size_t> order(world.p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return world.p.id[a] < world.p.id[b]; });
  char line[512];
  for (std::size_t i : order) {
    const Vec3 &x = world.p.x[i], &v = world.p.v[i], &om = world.p.omega[i];
    std::snprintf(line, sizeof line, "%lld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                  static_cast<long long>(world.p.id[i]), x.x(), x.y(), x.z(), v.x(), v.y(), v.z(), om.x(), om.y(), om.z(),
                  world.p.radius[i]);
    csv += line;
  }
  schema::write_file_atomically(fs::path(out_dir) / "particles.csv", csv);
}

}  // namespace jam
