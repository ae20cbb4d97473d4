#pragma once
// The small LAMMPS export scene shared by the LAMMPS tests: the small bed, a 4 PD plate 5 PD
// deep, 0.3 PD of travel in 30 samples of 0.01 PD (2,760 steps).
#include <cstdlib>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "dem_fixtures.hpp"
#include "grft/dem/checkpoint.hpp"
#include "grft/dem/sweep.hpp"

namespace grft::test {

inline dem::SweepConfig lammps_scene(std::vector<double> alphas) {
  dem::SweepConfig c;
  c.drag = small_drag(0.3);
  c.drag.sample_travel = 0.01 * dem::kPD;
  c.plate_width = 4 * dem::kPD;
  c.alpha_deg = std::move(alphas);
  return c;
}

/// The small bed's surface and fraction as a checkpoint would carry them (seed 7).
inline dem::BedInfo small_bed_info() {
  const auto& b = small_bed();
  return {b.report.surface_z, b.report.bulk_fraction, 7};
}

/// A new, empty directory under the test build directory (removed first if present).
inline std::string fresh_dir(const std::string& name) {
  const std::string d = std::string(GRFT_TEST_TMP) + "/" + name;
  const std::string cmd = "rm -rf '" + d + "'";
  if (std::system(cmd.c_str()) != 0) return d;
  ::mkdir(d.c_str(), 0755);
  return d;
}

}  // namespace grft::test
