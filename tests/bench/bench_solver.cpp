// Solver speed in particle-steps per second, on settled beds of the paper's
// size distribution with the full contact law (JKR + Mindlin + EPSD2 rolling).
// Settled10k is ../shared/bench/settled10k.data, the bed LIGGGHTS 3.8 was timed
// on (8 mm x 3 mm, periodic y, walls at x = 0 and 8 mm, base at z = 0,
// dt = 3e-7 s). Bed/N tiles that bed along x (5k: its first half) so the cost
// per particle-step can be compared across sizes.
//   JAMSCOPE_BENCH_DATA=path overrides the data file.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cstdlib>
#include <string>

#include "sim/core/integrate.hpp"
#include "sim/output/lammps_data.hpp"
#include "sim/core/neighbor_update.hpp"
#include "sim/core/world.hpp"

using namespace jam;

namespace {

std::string data_path() {
  const char* env = std::getenv("JAMSCOPE_BENCH_DATA");
  return env ? env : JAMSCOPE_BENCH_DATA;
}

const LammpsData& bed() {
  static const LammpsData d = read_lammps_data(data_path());
  return d;
}

enum class Law { full, hertz_friction };

// copies: the bed tiled that many times along x; half: only its first half.
Scene bed_scene(int copies, bool half, Law law) {
  const LammpsData& d = bed();
  const double lx = d.upper.x() - d.lower.x();
  const double length = half ? 0.5 * lx : copies * lx;
  Scene s;
  s.source_file = "<bench>";
  s.domain.lower = Vec3(d.lower.x(), d.lower.y(), d.lower.z());
  s.domain.upper = Vec3(d.lower.x() + length, d.upper.y(), d.upper.z());
  s.materials.push_back({"sand", 2650.0, 50e6, 0.3});
  s.default_interaction = InteractionSpec{"", "", 0.65, 0.7, 0.8, 0.3, 8.0e-3};
  // The law of ../shared/bench/lammps (jkr gamma 0.008: w = 2 gamma) and of every
  // figure this bench has given, whatever the scene defaults become.
  s.contact = ContactModelSpec{AdhesionConvention::edem, FrictionLimit::net, RollingLimit::net, 3.0};
  if (law == Law::hertz_friction) {
    s.default_interaction.surface_energy = 0.0;
    s.default_interaction.rolling_friction = 0.0;
  }
  s.run.time_step = 3e-7;
  s.run.duration = 1.0;
  const auto plane = [&](const char* name, const Vec3& p, const Vec3& n) {
    WallSpec w;
    w.name = name;
    w.material = "sand";
    w.point = p;
    w.normal = n;
    s.walls.push_back(w);
  };
  plane("base", Vec3(0, 0, 0), Vec3(0, 0, 1));
  plane("left", s.domain.lower, Vec3(1, 0, 0));
  plane("right", s.domain.upper, Vec3(-1, 0, 0));
  for (int c = 0; c < (half ? 1 : copies); ++c)
    for (const LammpsAtom& a : d.atoms) {
      if (half && a.x.x() + 0.5 * a.diameter > length) continue;  // keep the ones inside the new wall
      ParticleSpec p;
      p.id = a.id + static_cast<std::int64_t>(c) * 1000000;
      p.position = a.x + Vec3(c * lx, 0, 0);
      p.velocity = a.v;
      p.angular_velocity = a.omega;
      p.radius = 0.5 * a.diameter;
      p.material = "sand";
      s.particles.push_back(p);
    }
  return s;
}

void run(benchmark::State& state, const Scene& scene) {
  const int threads = static_cast<int>(state.range(0));
  omp_set_num_threads(threads);
  World w = make_world(scene);
  advance(w, 200);  // let the list and histories settle into the new law
  const Timers t0 = w.timers;
  const std::int64_t steps_per_iter = 500;
  std::int64_t steps = 0;
  for (auto _ : state) {
    advance(w, steps_per_iter);
    steps += steps_per_iter;
  }
  const double n = static_cast<double>(w.p.size());
  const double ps = n * static_cast<double>(steps);
  state.SetItemsProcessed(static_cast<std::int64_t>(ps));
  state.counters["particles"] = n;
  state.counters["psteps_per_s"] = benchmark::Counter(ps, benchmark::Counter::kIsRate);
  state.counters["psteps_per_s_core"] = benchmark::Counter(ps / threads, benchmark::Counter::kIsRate);
  const double tn = w.timers.neighbor - t0.neighbor, tf = w.timers.force - t0.force,
               ti = w.timers.integrate - t0.integrate, tt = tn + tf + ti;
  state.counters["frac_neighbor"] = tn / tt;
  state.counters["frac_force"] = tf / tt;
  state.counters["frac_integrate"] = ti / tt;
  state.counters["rebuilds"] = static_cast<double>(w.timers.rebuilds - t0.rebuilds);
  std::size_t contacts = 0;
  for (auto a : w.nl.active) contacts += a;
  state.counters["contacts_per_particle"] = static_cast<double>(contacts) / n;
  state.counters["list_per_particle"] = static_cast<double>(w.nl.entries()) / n;
  // How settled the bed is: fast particles force frequent list rebuilds.
  double v_max = 0.0;
  std::size_t fast = 0;
  for (const Vec3& v : w.p.v) {
    v_max = std::max(v_max, v.norm());
    fast += v.norm() > 0.01 ? 1 : 0;
  }
  state.counters["v_max"] = v_max;
  state.counters["n_faster_1cm_s"] = static_cast<double>(fast);
}

// Like for like with the LAMMPS deck of ../shared/bench/lammps (and LIGGGHTS before it):
// the bed as read, no warm-up, one uninterrupted run of JAMSCOPE_BENCH_STEPS (default
// 20,000) steps, timed whole. The bed compacts under JKR as it runs, so a window after a
// warm-up reads high; this is the figure scripts/bench-compare sets beside LAMMPS.
void BM_Settled10kFullRun(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  omp_set_num_threads(threads);
  const char* env = std::getenv("JAMSCOPE_BENCH_STEPS");
  const std::int64_t steps = env ? std::atoll(env) : 20000;
  std::size_t n = 0, contacts = 0, rebuilds = 0;
  for (auto _ : state) {
    state.PauseTiming();
    World w = make_world(bed_scene(1, false, Law::full));
    state.ResumeTiming();
    advance(w, steps);
    state.PauseTiming();
    n = w.p.size();
    contacts = 0;
    for (auto a : w.nl.active) contacts += a;
    rebuilds = static_cast<std::size_t>(w.timers.rebuilds);
    state.ResumeTiming();
  }
  const double ps = static_cast<double>(n) * static_cast<double>(steps) * static_cast<double>(state.iterations());
  state.counters["particles"] = static_cast<double>(n);
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["psteps_per_s"] = benchmark::Counter(ps, benchmark::Counter::kIsRate);
  state.counters["contacts_at_end"] = static_cast<double>(contacts);
  state.counters["rebuilds"] = static_cast<double>(rebuilds);
}

void BM_Settled10k(benchmark::State& state) { run(state, bed_scene(1, false, Law::full)); }
void BM_Settled10k_NoCohesionNoRolling(benchmark::State& state) {
  run(state, bed_scene(1, false, Law::hertz_friction));
}
void BM_Bed5k(benchmark::State& state) { run(state, bed_scene(1, true, Law::full)); }
void BM_Bed20k(benchmark::State& state) { run(state, bed_scene(2, false, Law::full)); }
void BM_Bed30k(benchmark::State& state) { run(state, bed_scene(3, false, Law::full)); }  // the paper case's size
void BM_Bed80k(benchmark::State& state) { run(state, bed_scene(8, false, Law::full)); }

// One neighbour-list rebuild of the 10k bed (sort, list, history carry-over).
void BM_Rebuild10k(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  World w = make_world(bed_scene(1, false, Law::full));
  for (auto _ : state) rebuild_neighbors(w);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(w.p.size()));
}

}  // namespace

BENCHMARK(BM_Rebuild10k)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Settled10kFullRun)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Settled10k)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(6);
BENCHMARK(BM_Settled10k_NoCohesionNoRolling)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(6);
BENCHMARK(BM_Bed5k)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(6);
BENCHMARK(BM_Bed20k)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(6);
BENCHMARK(BM_Bed30k)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(6);
BENCHMARK(BM_Bed80k)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(6);

BENCHMARK_MAIN();
