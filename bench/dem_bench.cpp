// DEM throughput on the plate scene: particle-steps per second on 1 and 2 threads, median of
// several repetitions, measured in the same run.
//   build/release/bench/grft_bench_dem [--bed FILE] [--steps N] [--reps R] [--threads T]
// (--threads T: that thread count only, no ratio).
// A bed is prepared (and cached in FILE, default build/dem_bench_bed.grftdem) with the
// default plate-scene configuration; a plate at 90 degrees is inserted and dragged.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "grft/dem/checkpoint.hpp"
#include "grft/dem/scene.hpp"
#include "grft/plane/section.hpp"

using namespace grft::dem;

int main(int argc, char** argv) {
  std::string bed_path = "dem_bench_bed.grftdem";
  long steps = 3000;
  int reps = 3;
  int only_threads = 0;
  for (int i = 1; i < argc; i += 2) {
    const bool known = !std::strcmp(argv[i], "--bed") || !std::strcmp(argv[i], "--steps") ||
                       !std::strcmp(argv[i], "--reps") || !std::strcmp(argv[i], "--threads");
    if (!known || i + 1 >= argc) {  // a lone flag such as -h, or an option without its value
      std::fprintf(stderr, "grft_bench_dem: %s %s; options: --bed FILE --steps N --reps R --threads T\n", argv[i],
                   known ? "needs a value" : "is not an option");
      return 2;
    }
    if (!std::strcmp(argv[i], "--bed")) bed_path = argv[i + 1];
    else if (!std::strcmp(argv[i], "--steps")) steps = std::atol(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--reps")) reps = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--threads")) only_threads = std::atoi(argv[i + 1]);
    else { std::fprintf(stderr, "unknown option %s\n", argv[i]); return 2; }
  }
  if (steps < 1 || reps < 1 || only_threads < 0 || only_threads > 256) {
    std::fprintf(stderr, "grft_bench_dem: --steps and --reps must be >= 1, --threads in [1, 256]\n");
    return 2;
  }
  try {
    BedInfo info;
    World bed = [&] {
      if (std::ifstream(bed_path).good()) return read_checkpoint(bed_path, info, 1);
      BedConfig cfg;
      BedReport rep;
      std::printf("preparing the default plate bed (cached in %s) ...\n", bed_path.c_str());
      World w = prepare_bed(cfg, rep, [](double, const std::string& s) { std::fprintf(stderr, "\r%s   ", s.c_str()); });
      std::fprintf(stderr, "\n");
      info = {rep.surface_z, rep.bulk_fraction, cfg.seed};
      std::printf("bed: %zu grains, fraction %.4f, surface %.4f m, settled in %.3f s simulated, %.1f s wall\n",
                  rep.grains, rep.bulk_fraction, rep.surface_z, rep.settle_time, rep.wall_seconds);
      write_checkpoint(bed_path, w, info);
      return w;
    }();
    const auto section = grft::CrossSection::plate(7.94 * kPD, 0.1 * kPD, 1.5707963267948966);
    std::printf("plate scene, %zu grains, dt = %.3g s; %ld steps per repetition, median of %d\n",
                bed.grains().size(), bed.dt(), steps, reps);
    double base = 0.0;
    const std::vector<int> counts = only_threads > 0 ? std::vector<int>{only_threads} : std::vector<int>{1, 2};
    for (int threads : counts) {
      std::vector<double> rates;
      for (int r = 0; r < reps; ++r) {
        Numerics num = bed.numerics();
        num.threads = threads;
        World w(bed.box(), bed.spec(), bed.law(), num, bed.grains());
        auto in = std::make_unique<Intruder>(section);
        in->position = {10 * kPD, info.surface_z - 12.5 * kPD};
        in->velocity = {0.1, 0.0};
        remove_overlapping(w.grains_mut(), *in);
        w.set_intruder(std::move(in));
        w.step(50);  // warm-up: lists built, buffers sized
        const auto t0 = std::chrono::steady_clock::now();
        w.step(steps);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        rates.push_back(double(steps) * double(w.grains().size()) / s);
      }
      std::sort(rates.begin(), rates.end());
      const double med = rates[rates.size() / 2];
      if (base == 0.0) base = med;
      std::printf("threads %d: %.3g particle-steps/s (median of %d; min %.3g, max %.3g); speed-up %.2f\n", threads,
                  med, reps, rates.front(), rates.back(), med / base);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grft_bench_dem: %s\n", e.what());
    return 1;
  }
}
