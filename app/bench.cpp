// bench: speed of the solver, in particle-steps per second, one machine-readable line per
// configuration. Not a test: nothing here passes or fails.
//
//   bench=dem N=<N> threads=<t> particle_steps_per_s=<value>
//   bench=spa m=<m> cohesion=<name> N=<N> threads=<t> particle_steps_per_s=<value>
//   bench=cfd_dem N=<N> bandwidth=<m> threads=<t> particle_steps_per_s=<value> fluid_share=<fraction>
//   bench=nightly scenario=<name> m=1 N=<N> from=<s> threads=<t> steps_per_s=<DEM steps> particle_steps_per_s=<value> fluid_share=<fraction>
//   bench=pour N=<N> threads=<t> seconds=<wall time> t_settled=<simulated s> phi=<area fraction>
//   bench=bubbles snapshots=50 nx=100 ny=300 levels=3 bubbles=<found> seconds=<wall time>
//
// DEM rows step settled beds of the paper's Group D sizes in 0.5 m x 1.5 m (k = 800 N/m,
// e = 0.9, μ = 0.3, ρ_p = 2650 kg/m^3, dt = t_c/20): N = 7,500 (d = 6 mm), 30,000 (3 mm)
// and 270,000 (1 mm). Settling the 270,000 bed takes minutes, so settled beds are kept as
// checkpoints in --bed-cache and reused. SPA rows step the paper's Group D beds at m = 3
// and 6 (k' = m³ k, dt = t_c/20 of the original), dry and with liquid bridges. The cfd_dem
// rows fluidize the --sizes beds, 7,500 (the m = 6 SPA bed) and 30,000 on a 12 mm gas grid
// (42 x 125) and 270,000 on the paper preset's 7 mm grid (71 x 214), at 1.5 u_mf (Wen & Yu
// of the original d) with 20 DEM sub-steps per gas
// step, and report the share of the wall time spent on the gas (exchange, gas step,
// interpolation), once with the footprint alone (bandwidth=0) and once with the Group D
// scenarios' averaging length (bandwidth=0.015, coupling/diffusion_filter.hpp): the two
// rows' ratio is what the averaging costs. The nightly rows time the nightly preset's own
// Group D beds at m = 1 (21,600 particles), dry and wet, exactly as `spa-validate run`
// sets them up (grid, averaging length, drag, cohesion; seed 1), from the settled bed at
// t = 0 under the scenario's inlet, timed from --nightly-from on: the runs that set the
// nightly's critical path. Their
// beds are poured by the runner into --bed-cache/nightly/beds (no pour row).
// A pour row is printed for every other bed poured, with the threads it ran on;
// `--fresh-beds` pours each bed again, once. `--micro` adds Google Benchmark timings of the
// kernels (contact law, list build).

#include <benchmark/benchmark.h>
#include <boost/program_options.hpp>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/bubbles.hpp"
#include "solver/bed.hpp"
#include "solver/coupling/cfd_dem.hpp"
#include "studies/runner.hpp"
#include "studies/settings.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

struct BedSize {
  int n;
  double d;               // representative diameter d', m
  spa::SpaScaling spa{};  // m = 1: a plain DEM bed of particles of diameter d
};

// The bed's DEM set-up: the paper's material through the SPA layer, dt = dt_over_tc · t_c.
spa::DemConfig bed_config(const BedSize& b, double dt_over_tc, const std::string& cohesion = "none") {
  spa::DemConfig cfg;  // defaults: 0.5 x 1.5 m, k = 800 N/m, e = 0.9, mu = 0.3
  cfg.material = b.spa.contact(cfg.material);
  cfg.cohesion = b.spa.cohesion(cohesion, {});
  cfg.dt = dt_over_tc * spa::HookeContact(cfg.material).contact_time(0.5 * spa::sphere_mass(2650.0, b.d));
  return cfg;
}

// A settled bed ready to step at t_c/20 with the given cohesion. It is poured dry at the
// largest allowed step (settling only needs a static end state) and cached.
spa::DemSystem settled_bed(const BedSize& b, const fs::path& cache, const std::string& cohesion = "none",
                           bool fresh = false) {
  std::ostringstream name;
  name << "bed_N" << b.n << "_d" << b.d;
  if (b.spa.m > 1) name << "_spa_m" << b.spa.m;
  name << ".ckpt";
  const fs::path file = cache / name.str();
  static std::set<fs::path> poured;  // by this process: --fresh-beds pours each bed once
  bool usable = fs::exists(file) && (!fresh || poured.count(file) > 0);
  if (usable) try {
      spa::DemSystem::load_checkpoint(file.string());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench: cached bed unusable (%s); pouring it again\n", e.what());
      usable = false;
    }
  if (!usable) {
    fs::create_directories(cache);
    std::fprintf(stderr, "bench: pouring and settling the N = %d bed (once; cached as %s)\n", b.n, file.c_str());
    const auto t0 = std::chrono::steady_clock::now();
    auto last = t0;
    const spa::DemSystem s =
        spa::pour_bed(bed_config(b, spa::kMaxDtOverTc),
                      {.n = b.n, .d = b.d, .rho_p = 2650.0, .lever_ratio = b.spa.rotation_ratio()},
                      [&](double t, double v_max) {
                        const auto now = std::chrono::steady_clock::now();
                        if (now - last < std::chrono::seconds(10)) return;
                        last = now;
                        std::fprintf(stderr, "  t = %.3f s, largest speed %.3g m/s\n", t, v_max);
                      });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("bench=pour N=%d threads=%d seconds=%.1f t_settled=%.3f phi=%.4f\n", b.n, omp_get_max_threads(), wall,
                s.time(), spa::measure_bed(s).packing_fraction);
    std::fflush(stdout);
    s.save_checkpoint(file.string());
    poured.insert(file);
  }
  // Re-create the system at the benchmark step from the settled particles.
  const spa::DemSystem settled = spa::DemSystem::load_checkpoint(file.string());
  spa::DemSystem s(bed_config(b, 0.05, cohesion));
  const spa::Particles& p = settled.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    s.add_particle({.x = p.x[i], .y = p.y[i], .d = 2.0 * p.radius[i], .mass = p.mass[i], .lever = p.lever[i]});
  return s;
}

// Particle-steps per second of `bed` stepped on `threads` threads for about `seconds`.
double time_steps(const spa::DemSystem& bed, int threads, double seconds) {
  omp_set_num_threads(threads);
  spa::DemSystem s = bed;
  s.run(100);  // warm-up: first list build and caches
  const auto n = static_cast<double>(s.particles().size());
  const auto steps = std::max<std::int64_t>(50, static_cast<std::int64_t>(seconds * 2e7 / n));
  const auto t0 = std::chrono::steady_clock::now();
  s.run(steps);
  return n * static_cast<double>(steps) / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The paper's Group D SPA beds: 3 mm standing for 1 mm (m = 3), 6 mm for 1 mm (m = 6), dry
// and wet (liquid bridges, V̂ = 0.01, γ = 0.073 N/m, θ = 0).
void bench_spa(const std::vector<int>& threads, double seconds, const fs::path& cache) {
  for (const BedSize& b : {BedSize{30000, 3e-3, {.m = 3}}, BedSize{7500, 6e-3, {.m = 6}}})
    for (const char* cohesion : {"none", "liquid_bridge_mikami"}) {
      const spa::DemSystem bed = settled_bed(b, cache, cohesion);
      for (int t : threads) {
        std::printf("bench=spa m=%d cohesion=%s N=%d threads=%d particle_steps_per_s=%.4g\n", b.spa.m, cohesion, b.n, t,
                    time_steps(bed, t, seconds));
        std::fflush(stdout);
      }
    }
}

BedSize known_bed(int n) {
  for (const BedSize& k : {BedSize{7500, 6e-3}, BedSize{30000, 3e-3}, BedSize{270000, 1e-3}})
    if (k.n == n) return k;
  throw std::invalid_argument("no DEM bed of N = " + std::to_string(n) + " (known: 7500, 30000, 270000)");
}

void bench_dem(const std::vector<int>& sizes, const std::vector<int>& threads, double seconds, const fs::path& cache,
               bool fresh) {
  for (int n : sizes) {
    const BedSize b = known_bed(n);
    const spa::DemSystem bed = settled_bed(b, cache, "none", fresh);
    for (int t : threads) {
      std::printf("bench=dem N=%d threads=%d particle_steps_per_s=%.4g\n", n, t, time_steps(bed, t, seconds));
      std::fflush(stdout);
    }
  }
}

void bench_cfd_dem(const std::vector<int>& sizes, const std::vector<int>& threads, double seconds, const fs::path& cache,
                   bool fresh) {
  struct CfdBed {
    int nx, ny;  // gas cells
  };
  for (int n : sizes) {
    // The 7,500 bed as the m = 6 SPA bed of 1 mm originals (the beds of 6 mm particles with
    // their own step would break the gas's CFL limit): the original's drag and time step.
    const BedSize b = n == 7500 ? BedSize{7500, 6e-3, {.m = 6}} : known_bed(n);
    const CfdBed c = n == 270000 ? CfdBed{71, 214} : CfdBed{42, 125};
    const spa::DemSystem bed = settled_bed(b, cache, "none", fresh);
    const double rho_f = 1.15, mu_f = 1.75e-5, rho_p = 2650.0, d = b.spa.law_diameter(b.d);
    const double ar = rho_f * (rho_p - rho_f) * 9.81 * std::pow(d, 3) / (mu_f * mu_f);
    const double u_mf = (std::sqrt(33.7 * 33.7 + 0.0408 * ar) - 33.7) * mu_f / (rho_f * d);  // Wen & Yu
    spa::GasConfig gas;
    gas.nx = c.nx;
    gas.ny = c.ny;
    gas.depth = b.d;
    gas.inlet = {{{0.0, 1.5 * u_mf}}};
    for (int t : threads)
      for (double bandwidth : {0.0, 0.015}) {
        omp_set_num_threads(t);
        spa::CfdDem s(bed, gas, {.bandwidth = bandwidth, .spa = b.spa});
        for (int k = 0; k < 50; ++k) s.step();  // onset of fluidization
        const int steps = std::max(5, static_cast<int>(seconds * 2e7 / (b.n * 20)));
        double gas_time = 0.0, dem_time = 0.0;
        for (int k = 0; k < steps; ++k) {
          const auto t0 = std::chrono::steady_clock::now();
          s.step_gas();
          const auto t1 = std::chrono::steady_clock::now();
          s.step_particles();
          const auto t2 = std::chrono::steady_clock::now();
          gas_time += std::chrono::duration<double>(t1 - t0).count();
          dem_time += std::chrono::duration<double>(t2 - t1).count();
        }
        const double total = gas_time + dem_time;
        std::printf("bench=cfd_dem N=%d bandwidth=%g threads=%d particle_steps_per_s=%.4g fluid_share=%.3f\n", b.n,
                    bandwidth, t, b.n * 20.0 * steps / total, gas_time / total);
        std::fflush(stdout);
      }
  }
}

// The nightly preset's Group D beds at m = 1, coupled, as a run starts them.
void bench_nightly(const std::vector<int>& threads, double seconds, double from, const fs::path& cache) {
  for (const char* scenario : {"group_d_dry", "group_d_wet"}) {
    spa::studies::RunRequest q;
    q.scenario_file = std::string(SPA_SCENARIO_DIR) + "/" + scenario + ".ini";
    q.preset_file = spa::studies::preset_file("nightly");
    q.out_dir = (cache / "nightly").string();
    std::fprintf(stderr, "bench: the nightly %s bed at m = 1 (poured once into %s/beds)\n", scenario, q.out_dir.c_str());
    for (int t : threads) {
      omp_set_num_threads(t);
      const std::unique_ptr<spa::CfdDem> s = spa::studies::starting_system(q);
      for (int k = 0; k < 10 || s->time() < from; ++k) s->step();  // caches, and the run up to --nightly-from
      double gas_time = 0.0, dem_time = 0.0;
      std::int64_t gas_steps = 0;
      while (gas_steps < 5 || gas_time + dem_time < seconds) {
        const auto t0 = std::chrono::steady_clock::now();
        s->step_gas();
        const auto t1 = std::chrono::steady_clock::now();
        s->step_particles();
        const auto t2 = std::chrono::steady_clock::now();
        gas_time += std::chrono::duration<double>(t1 - t0).count();
        dem_time += std::chrono::duration<double>(t2 - t1).count();
        ++gas_steps;
      }
      const double total = gas_time + dem_time;
      const double steps = static_cast<double>(gas_steps * std::lround(s->fluid_dt() / s->dem().config().dt));
      const auto n = static_cast<double>(s->dem().particles().size());
      std::printf("bench=nightly scenario=%s m=1 N=%.0f from=%g threads=%d steps_per_s=%.4g particle_steps_per_s=%.4g "
                  "fluid_share=%.3f\n",
                  scenario, n, from, t, steps / total, n * steps / total, gas_time / total);
      std::fflush(stdout);
    }
  }
}

// Bubble analysis of 50 snapshots of a 100 x 300 voidage field at three eps_bcl: a dense
// phase with a dozen rising bubbles and a freeboard, detection and tracking together.
void bench_bubbles() {
  std::vector<spa::analysis::ScalarField> fields(50);
  std::vector<double> times;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    spa::analysis::ScalarField& f = fields[k];
    f.nx = 100;
    f.ny = 300;
    f.dx = f.dy = 0.005;
    f.x0 = f.y0 = 0.0025;
    f.name = "voidage";
    f.values.assign(static_cast<std::size_t>(f.nx * f.ny), 0.4);
    for (int j = 0; j < f.ny; ++j)
      for (int i = 0; i < f.nx; ++i) {
        const double x = f.x0 + i * f.dx, y = f.y0 + j * f.dy;
        double& e = f.values[static_cast<std::size_t>(j * f.nx + i)];
        if (y > 1.2) e = 1.0;
        for (int b = 0; b < 12; ++b) {
          const double bx = 0.04 + 0.04 * b, by = std::fmod(0.1 + 0.09 * b + 0.0256 * 0.6 * k, 1.1);
          if (std::hypot(x - bx, y - by) < 0.01 + 0.002 * b) e = 0.9;
        }
      }
    times.push_back(0.0256 * static_cast<double>(k));
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t found = 0;
  for (double eps_bcl : {0.6, 0.7, 0.8}) {
    std::vector<std::vector<spa::analysis::Bubble>> snapshots;
    for (const auto& f : fields) snapshots.push_back(spa::analysis::find_bubbles(f, eps_bcl));
    found += spa::analysis::track(snapshots, times).size();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("bench=bubbles snapshots=50 nx=100 ny=300 levels=3 bubbles=%zu seconds=%.4f\n", found, wall);
}

void BM_HookeContact(benchmark::State& state) {
  const spa::HookeContact law(spa::ContactMaterial{});
  const spa::ContactKinematics c{1e-5, 0.01, 0.02};
  const double eta = law.eta(1e-5);
  double xi = 0.0;
  for (auto _ : state) {
    const spa::ContactForce f = law.force(c, eta, xi, 1e-6);
    xi = f.history;
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_HookeContact);

void BM_ListBuild30k(benchmark::State& state) {
  static const spa::DemSystem bed = settled_bed({30000, 3e-3}, "bench-beds");
  spa::NeighborList list(0.5, 1.5);
  list.set_cutoff(0.3 * 3e-3, 0.0);
  for (auto _ : state) list.build(bed.particles());
  state.SetItemsProcessed(state.iterations() * 30000);
}
BENCHMARK(BM_ListBuild30k)->Unit(benchmark::kMillisecond);

// The settled bed of N particles as LAMMPS input for the side-by-side DEM comparison
// (app/bench_lammps.in): DIR/bed_N<N>.data (diameter, density, position) and
// DIR/bed_N<N>.in, the contact law in LAMMPS' gran/hooke/history terms (γ = η / m_eff, the
// tangential dashpot equal to the normal one, as HookeContact; walls: m_eff = m), the
// bench's step t_c/20 and skin.
void write_lammps(const std::vector<int>& sizes, const fs::path& cache, const fs::path& dir) {
  fs::create_directories(dir);
  for (int n : sizes) {
    const BedSize b = known_bed(n);
    const spa::DemSystem bed = settled_bed(b, cache);
    const spa::Particles& p = bed.particles();
    const std::string stem = (dir / ("bed_N" + std::to_string(n))).string();
    std::ofstream data(stem + ".data");
    data << std::setprecision(17) << "spa-validate bench bed N = " << n << "\n\n" << p.size() << " atoms\n1 atom types\n\n0 "
         << bed.config().width << " xlo xhi\n0 " << bed.config().height << " ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
    for (std::size_t i = 0; i < p.size(); ++i)
      data << i + 1 << " 1 " << 2.0 * p.radius[i] << ' ' << p.mass[i] / (4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3))
           << ' ' << p.x[i] << ' ' << p.y[i] << " 0\n";
    const spa::HookeContact& law = bed.contact_law();
    const double m = p.mass[0];
    std::ofstream params(stem + ".in");
    params << std::setprecision(17) << "variable kn equal " << law.k_n << "\nvariable kt equal " << law.k_t
           << "\nvariable mu equal " << law.mu << "\nvariable gn equal " << law.eta(0.5 * m) / (0.5 * m)
           << "\nvariable gw equal " << law.eta(m) / m << "\nvariable dt equal " << bed.config().dt
           << "\nvariable skin equal " << bed.config().skin_over_d * 2.0 * p.radius[0] << "\nvariable width equal "
           << bed.config().width << "\nvariable height equal " << bed.config().height << '\n';
    if (!data || !params) throw std::runtime_error("could not write " + stem + ".data / .in");
    std::printf("lammps: wrote %s.data and %s.in; run: lmp -in app/bench_lammps.in -var bed %s -var steps 3000\n",
                stem.c_str(), stem.c_str(), stem.c_str());
  }
}

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(std::stoi(item));
  return out;
}

// The row families, in the order they run.
constexpr const char* kFamilies[] = {"dem", "bubbles", "spa", "cfd", "nightly"};

std::set<std::string> parse_rows(const std::string& text) {
  std::set<std::string> rows;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    if (std::find(std::begin(kFamilies), std::end(kFamilies), item) == std::end(kFamilies))
      throw std::invalid_argument("--rows: no family '" + item + "' (known: dem, bubbles, spa, cfd, nightly)");
    rows.insert(item);
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  std::string sizes = "7500,30000,270000", cfd_sizes = sizes, threads = "1,2", cache = "bench-beds", lammps;
  std::string rows_text = "dem,bubbles,spa,cfd,nightly";
  double seconds = 3.0, nightly_from = 0.0;
  bool micro = false, fresh = false;
  po::options_description opts("bench: solver speed in particle-steps per second");
  opts.add_options()("help,h", "show this help")
      ("rows", po::value(&rows_text)->default_value(rows_text),
       "the row families to time: dem (DEM-only beds), bubbles (the analysis), spa (m = 3, 6, dry and wet), "
       "cfd (coupled beds), nightly (the nightly's Group D m = 1 beds, dry and wet, as runs set them up)")
      ("sizes", po::value(&sizes)->default_value(sizes), "bed sizes N of the DEM rows (7500, 30000, 270000)")
      ("cfd-sizes", po::value(&cfd_sizes)->default_value(cfd_sizes), "bed sizes N of the coupled rows (7500, 30000, 270000)")
      ("nightly-from", po::value(&nightly_from)->default_value(nightly_from),
       "simulated time the nightly rows run, untimed, before they time, s (0.25: the fluidized bed at the top of the ramp)")
      ("threads", po::value(&threads)->default_value(threads), "OpenMP thread counts to time")
      ("seconds", po::value(&seconds)->default_value(seconds), "approximate time per row, s")
      ("bed-cache", po::value(&cache)->default_value(cache), "folder for the settled beds")
      ("fresh-beds", po::bool_switch(&fresh), "pour every DEM and coupled bed again (a bench=pour row each), replacing the cache")
      ("micro", po::bool_switch(&micro), "also run the Google Benchmark kernel timings")
      ("write-lammps", po::value(&lammps), "write the --sizes beds as LAMMPS input into this folder and stop (see app/bench_lammps.in)");
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, opts), vm);
    if (vm.count("help")) {
      std::cout << opts << "\nexample, the coupled 30,000 bed alone on 1 and 2 threads:\n  bench --rows cfd --cfd-sizes 30000\n";
      return 0;
    }
    po::notify(vm);
    const std::vector<int> thread_counts = parse_list(threads);
    if (!lammps.empty()) {
      write_lammps(parse_list(sizes), cache, lammps);
      return 0;
    }
    const std::set<std::string> rows = parse_rows(rows_text);
    if (rows.count("dem")) bench_dem(parse_list(sizes), thread_counts, seconds, cache, fresh);
    if (rows.count("bubbles")) bench_bubbles();
    if (rows.count("spa")) bench_spa(thread_counts, seconds, cache);
    if (rows.count("cfd")) bench_cfd_dem(parse_list(cfd_sizes), thread_counts, seconds, cache, fresh);
    if (rows.count("nightly")) bench_nightly(thread_counts, seconds, nightly_from, cache);
    if (micro) {
      int bargc = 1;
      benchmark::Initialize(&bargc, argv);
      benchmark::RunSpecifiedBenchmarks();
    }
  } catch (const std::exception& e) {
    std::cerr << "bench: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
