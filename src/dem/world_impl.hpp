#pragma once
/// \file dem/world_impl.hpp (internal)
/// World's private state (World::Impl), shared by the files the world is split into:
/// world.cpp (the grains' types, construction, settings, energies), world_neighbours.cpp (the
/// Verlet lists and the sleeping grains' pairs), world_pairs.cpp (the pair loop and its laws,
/// the history springs), world_bodies.cpp (the walls' and the intruder's forces, the state
/// checks) and world_integrate.cpp (the force pass fused with the kicks, the velocity Verlet
/// passes and the step).
#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "grft/dem/world.hpp"
#include "team.hpp"

namespace grft::dem {

// Rolling resistance of a grain of radius r on the intruder (contact.hpp: R* = r), relative
// angular velocity o (grain minus body), contact normal n, elastic normal force fe: the torque
// on the grain (the body gets its opposite).
inline Eigen::Vector3d rolling_on_body(double mu_roll, double vreg, double r, double fe, const Eigen::Vector3d& o,
                                       const Eigen::Vector3d& n) {
  const Eigen::Vector3d wt = o - o.dot(n) * n;
  return -(mu_roll * r * fe / std::max(wt.norm(), vreg / r)) * wt;
}

struct World::Impl {
  explicit Impl(int threads) : team(threads), nthreads(threads), tiles(threads) {}
  detail::Team team;
  int nthreads;
  // Forces and torques at the current positions (used by the next half kick).
  std::vector<double> fx, fy, fz, tx, ty, tz;
  std::vector<double> fx_old, fy_old, fz_old, tx_old, ty_old, tz_old;  // of the previous step
  // Per-thread accumulation buffers: 6 arrays of n each.
  std::vector<std::vector<double>> buf;
  std::vector<double> thread_max_overlap;
  std::vector<double> thread_wall_fx, thread_wall_fy, thread_wall_fz;  // walls' force on the grains (momentum balance)
  std::vector<double> thread_max_disp, thread_sum;
  // Verlet list (half, CSR) and the periodic image of j: dy = y[j] - y[i] + shift * ly.
  std::vector<std::int32_t> nb_start, nb_i, nb_j;  // nb_i: the i of each entry (the tiled loop's)
  std::vector<std::int8_t> nb_shift;
  // Per-thread scratch of the tiled pair loop: per entry, the force on i and n x F_t.
  // The list ends with kLanes padding entries (i = j = 0, never read back) so that a tile's
  // last vector may run past its end.
  static constexpr std::int32_t kTile = 512, kLanes = 8;
  struct Tile {
    static constexpr std::int32_t kCap = kTile + kLanes;
    alignas(64) double fx[kCap], fy[kCap], fz[kCap], cx[kCap], cy[kCap], cz[kCap], jx[kCap], jy[kCap], jz[kCap];
    alignas(64) double hx[kCap], hy[kCap], hz[kCap];  // the history law's springs of the tile's entries
    // The entries in contact (pass 1 of the tiled loop), in list order: i, j, the entry's index
    // in the list, and the separation from i to j with its square.
    alignas(64) std::int32_t ci[kCap], cj[kCap], cq[kCap];
    alignas(64) double gx[kCap], gy[kCap], gz[kCap], g2[kCap];
    // ... and the radii and i's velocity and spin (read in pass 1 from consecutive grains).
    alignas(64) double ri[kCap], rj[kCap], vx[kCap], vy[kCap], vz[kCap], wx[kCap], wy[kCap], wz[kCap];
    alignas(64) double mx[kCap], my[kCap], mz[kCap];  // the rolling torque on i (kRolling)
  };
  std::vector<Tile> tiles;
  std::vector<std::int32_t> ranges;  // thread t handles i in [ranges[t], ranges[t+1])
  // Thread t's pair loop writes its buffer at [ranges[t], written_hi[t]) only (j > i, and the
  // cell order keeps j within about one layer of cells above i): only that is zeroed and reduced.
  std::vector<std::int32_t> written_hi;
  std::vector<double> x0, y0, z0;    // positions at the last build
  std::vector<double> inv_m, inv_i;  // 1/m and 1/I (solid spheres: I = 2/5 m r^2), set at each build
  std::vector<double> kwall;         // each grain's Hertz stiffness on a wall or the intruder (pair_k(r, 0))
  // The history law: each list entry's tangential spring xi (i relative to j), and, at a build,
  // the touching pairs' springs by (smaller id, larger id) to carry them into the new list.
  std::vector<double> hx, hy, hz;
  bool advance_springs = false;  // store the advanced springs: only a step's evaluation does
  std::vector<std::pair<std::uint64_t, std::int32_t>> hkeys;  // key, index into hsave
  std::vector<double> hsave;
  // The history law on the intruder's contacts: each contact's spring with the grain's id and
  // the contact's world normal, at the last step (sorted by id, then by insertion) and this one.
  // A contact continues the spring of its grain whose normal is nearest, within kMergeAngle (a
  // grain sliding across the flat internal edges of a face grid keeps its spring).
  struct BodySpring {
    std::int32_t id, order;
    double nx, ny, nz, hx, hy, hz;
  };
  std::vector<BodySpring> bsp_prev, bsp_cur;
  Eigen::Vector2d intruder0{0.0, 0.0};
  double intruder_angle0 = 0.0;
  // Sleeping grains (SleepRule), per grain in the current order: asleep flags (a wake clears
  // them), the finish pass's mask (1 awake, 0 asleep), a sleeping grain's force from its frozen
  // pairs (pairs of two grains asleep at the build: out of the Verlet list), and the buffer the
  // finish pass adds (6 n: that force, plus the forces and torques of the extra pairs).
  std::vector<std::uint8_t> asleep;
  std::vector<double> aw, sx, sy, sz, xb;
  // A sleeping grain's net force and torque at its first evaluation asleep (NaN until then):
  // the wake test measures the change from it.
  std::vector<double> f0x, f0y, f0z, t0x, t0y, t0z;
  std::vector<double> quiet_since;  // the time since which each grain has been quiet (awake) or its wake
  // The frozen pairs, both directions, CSR by grain: partner, image shift, force on the grain.
  std::vector<std::int32_t> fz_start, fz_j;
  std::vector<std::int8_t> fz_shift;
  std::vector<double> fz_f;
  std::vector<std::int32_t> fp_i, fp_j;  // scratch of the build: the frozen pairs, i < j
  // The build's pair search, per thread over a range of grains (in the new order): its list
  // entries and frozen pairs, and each grain's entry count, concatenated in grain order after
  // (the same list as one thread's search, so the run does not depend on the thread count).
  struct BuildPart {
    std::vector<std::int32_t> nb_i, nb_j, fp_i, fp_j, count;
    std::vector<std::int8_t> nb_shift, fp_shift;
  };
  std::vector<BuildPart> parts;
  std::size_t most_pairs = 0;            // the most pairs (listed and frozen) a build has found
  std::vector<std::int8_t> fp_shift;
  // Extra pairs: each woken grain's pairs with the grains asleep at its wake, one segment per
  // woken grain (its index, entries [seg_start[s], seg_start[s + 1]) of ex_j, ex_shift), and the
  // grains whose xb entries they write (reset to the frozen force before each evaluation).
  std::vector<std::int32_t> seg_i, seg_start, ex_j, touched;
  std::vector<std::int8_t> ex_shift;
  std::vector<long> thread_wakes;
  double extra_max_overlap = 0.0;
  double t_build = 0.0;
  long build_step = 0;
  Eigen::Vector3d mesh0 = Eigen::Vector3d::Zero();            // the mesh intruder at the last build
  Eigen::Matrix3d mesh_rot0 = Eigen::Matrix3d::Identity();
  std::vector<std::int32_t> candidates;  // grains near the intruder
  // Scratch for the build.
  std::vector<std::int32_t> cell_of, cell_start, order;
  std::vector<double> tmp;
  std::vector<std::int32_t> tmp_i;  // ids during a permutation (swapped with Grains::id)
  std::vector<std::int32_t> fill;   // counting-sort cursors, one per cell
  bool valid = false;

  template <class F>
  void for_threads(F&& f) {
    team.run(f);
  }
};

}  // namespace grft::dem
