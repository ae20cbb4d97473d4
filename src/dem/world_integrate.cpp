// The DEM world's step: the force pass (the pair loop's threads, the walls, the intruder, each
// fused with the next kick), velocity Verlet in passes over the grains (kicks, drifts, walls in
// y, sleeping), and the step that runs them.
#include "grft/dem/world.hpp"

#include <Eigen/Geometry>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "grft/angles.hpp"
#include "grft/plane/section.hpp"
#include "world_impl.hpp"

namespace grft::dem {

namespace {
// One grain's opening half kick and drift (open_pass, and finish_pass for the next step): with
// him = (dt/2)/m and hii = (dt/2)/I, x += dt (v + him f), v += 2 him f, w += 2 hii T; adds the
// squared displacement since the build (x0) to the largest and the new state to the finiteness sum.
inline __attribute__((always_inline)) void open_grain(double& x, double& y, double& z, double& vx, double& vy,
                                                      double& vz, double& wx, double& wy, double& wz, double fx,
                                                      double fy, double fz, double tx, double ty, double tz,
                                                      double him, double hii, double dt, double x0, double y0,
                                                      double z0, double& dmax2, double& sum) {
  const double ax = fx * him, ay = fy * him, az = fz * him;
  x += dt * (vx + ax); y += dt * (vy + ay); z += dt * (vz + az);
  vx += 2 * ax; vy += 2 * ay; vz += 2 * az;
  wx += 2 * tx * hii; wy += 2 * ty * hii; wz += 2 * tz * hii;
  const double ex = x - x0, ey = y - y0, ez = z - z0;
  const double d2 = ex * ex + ey * ey + ez * ez;
  dmax2 = d2 > dmax2 ? d2 : dmax2;
  sum += x + z + vx + vy + vz + wx + wy + wz;
}
}  // namespace

template <World::Kick kick, bool walls_y, bool sleeping>
void World::finish_pass(int t, std::size_t i0, std::size_t i1) {
  Impl& w = *impl_;
  const std::size_t n = g_.size();
  // This thread's buffer, plus what the threads before it wrote into its range.
  double* b = w.buf[t].data();
  for (int u = 0; u < t; ++u) {
    const double* bu = w.buf[u].data();
    const std::size_t hi = std::min<std::size_t>(i1, w.written_hi[u]);
    for (int c = 0; c < 6; ++c)
#pragma omp simd
      for (std::size_t i = i0; i < hi; ++i) b[c * n + i] += bu[c * n + i];
  }
  const double* bfx = b; const double* bfy = b + n; const double* bfz = b + 2 * n;
  const double* btx = b + 3 * n; const double* bty = b + 4 * n; const double* btz = b + 5 * n;
  double* X = g_.x.data(); double* Y = g_.y.data(); double* Z = g_.z.data();
  double* VX = g_.vx.data(); double* VY = g_.vy.data(); double* VZ = g_.vz.data();
  double* WX = g_.wx.data(); double* WY = g_.wy.data(); double* WZ = g_.wz.data();
  const double* R = g_.r.data(); const double* M = g_.m.data();
  const double* IM = w.inv_m.data(); const double* II = w.inv_i.data();
  const double* X0 = w.x0.data(); const double* Y0 = w.y0.data(); const double* Z0 = w.z0.data();
  double* FX = w.fx.data(); double* FY = w.fy.data(); double* FZ = w.fz.data();
  double* TX = w.tx.data(); double* TY = w.ty.data(); double* TZ = w.tz.data();
  const double* FXo = w.fx_old.data(); const double* FYo = w.fy_old.data(); const double* FZo = w.fz_old.data();
  const double* TXo = w.tx_old.data(); const double* TYo = w.ty_old.data(); const double* TZo = w.tz_old.data();
  const double g = gravity_, lx = box_.lx, ly = box_.ly, gn = law_.gn;
  const double sa = law_.hooke ? 0.0 : 1.0, sb = 1.0 - sa;  // delta^{1/2} or 1 (pair_forces_law)
  const double* KW = w.kwall.data();
  const bool has_ceiling = std::isfinite(ceiling_);
  const double ceil = has_ceiling ? ceiling_ : std::numeric_limits<double>::max();
  const double dt = dt_, h = 0.5 * dt_;
  // Sleeping grains: the frozen forces and the extra pairs (xb), the mask, the wake threshold.
  const double* XB = sleeping ? w.xb.data() : nullptr;
  double* AW = sleeping ? w.aw.data() : nullptr;
  double* F0X = w.f0x.data(); double* F0Y = w.f0y.data(); double* F0Z = w.f0z.data();
  double* T0X = w.t0x.data(); double* T0Y = w.t0y.data(); double* T0Z = w.t0z.data();
  const double wake_f = sleep_.force * std::abs(g);
  long wakes = 0;
  double dmax_wall = 0.0, dmax2 = 0.0, sum = 0.0, wall_x = 0.0, wall_y = 0.0, wall_z = 0.0;
#pragma omp simd reduction(max : dmax_wall, dmax2) reduction(+ : sum, wall_x, wall_y, wall_z, wakes)
  for (std::size_t i = i0; i < i1; ++i) {
    const double x = X[i], z = Z[i], r = R[i];
    // The law's normal force on the wall overlaps (positive) at their overlap rates.
    const double dl0 = r - x, dl1 = x + r - lx, dl2 = r - z, dl3 = z + r - ceil;
    const double s0 = std::sqrt(dl0 > 0.0 ? dl0 : 0.0) * sa + sb, s1 = std::sqrt(dl1 > 0.0 ? dl1 : 0.0) * sa + sb;
    const double s2 = std::sqrt(dl2 > 0.0 ? dl2 : 0.0) * sa + sb, s3 = std::sqrt(dl3 > 0.0 ? dl3 : 0.0) * sa + sb;
    const double k = KW[i];  // the law's k, or the grain's material stiffness on a wall
    const double f0 = k * dl0 * s0 - gn * VX[i] * s0, f1 = k * dl1 * s1 + gn * VX[i] * s1;
    const double f2 = k * dl2 * s2 - gn * VZ[i] * s2, f3 = k * dl3 * s3 + gn * VZ[i] * s3;
    const double wx_ = (dl0 > 0.0 && f0 > 0.0 ? f0 : 0.0) - (dl1 > 0.0 && f1 > 0.0 ? f1 : 0.0);
    const double wz_ = (dl2 > 0.0 && f2 > 0.0 ? f2 : 0.0) - (dl3 > 0.0 && f3 > 0.0 ? f3 : 0.0);
    wall_x += wx_;
    wall_z += wz_;
    double fx = bfx[i] + wx_;
    double fz = bfz[i] + wz_ - M[i] * g;
    double fy = bfy[i];
    double dl = std::max(std::max(dl0, dl1), std::max(dl2, dl3));
    if constexpr (walls_y) {  // walls at y = 0 and y = ly (3D beds)
      const double y = Y[i], dl4 = r - y, dl5 = y + r - ly;
      const double s4 = std::sqrt(dl4 > 0.0 ? dl4 : 0.0) * sa + sb, s5 = std::sqrt(dl5 > 0.0 ? dl5 : 0.0) * sa + sb;
      const double f4 = k * dl4 * s4 - gn * VY[i] * s4, f5 = k * dl5 * s5 + gn * VY[i] * s5;
      const double wy_ = (dl4 > 0.0 && f4 > 0.0 ? f4 : 0.0) - (dl5 > 0.0 && f5 > 0.0 ? f5 : 0.0);
      wall_y += wy_;
      fy += wy_;
      dl = std::max(dl, std::max(dl4, dl5));
    }
    double tx = btx[i], ty = bty[i], tz = btz[i];
    dmax_wall = dl > dmax_wall ? dl : dmax_wall;
    // Sleeping: a ("a"wake) of 1 or 0; act: integrated from here on (awake, or woken now by
    // its net force or torque at the frozen state: SleepRule).
    double a = 1.0, act = 1.0;
    if constexpr (sleeping) {
      fx += XB[i]; fy += XB[n + i]; fz += XB[2 * n + i];
      tx += XB[3 * n + i]; ty += XB[4 * n + i]; tz += XB[5 * n + i];
      a = AW[i];
      // The change since the grain fell asleep (its first evaluation asleep sets the reference).
      const bool fresh = F0X[i] != F0X[i];  // NaN
      const double rx = fresh ? fx : F0X[i], ry = fresh ? fy : F0Y[i], rz = fresh ? fz : F0Z[i];
      const double qx = fresh ? tx : T0X[i], qy = fresh ? ty : T0Y[i], qz = fresh ? tz : T0Z[i];
      F0X[i] = rx; F0Y[i] = ry; F0Z[i] = rz; T0X[i] = qx; T0Y[i] = qy; T0Z[i] = qz;
      const double th = wake_f * M[i], th2 = th * th;
      const double ex = fx - rx, ey = fy - ry, ez = fz - rz, ux = tx - qx, uy = ty - qy, uz = tz - qz;
      const double ff = ex * ex + ey * ey + ez * ez, tt = ux * ux + uy * uy + uz * uz;
      const bool wake = a == 0.0 && (ff > th2 || tt > th2 * r * r);
      wakes += wake ? 1 : 0;
      act = a != 0.0 || wake ? 1.0 : 0.0;
      AW[i] = act;
    }
    FX[i] = fx; FY[i] = fy; FZ[i] = fz; TX[i] = tx; TY[i] = ty; TZ[i] = tz;
    if constexpr (kick != Kick::kNone) {
      const double him = h * IM[i], hii = h * II[i];
      // A sleeping grain's velocities are zero and stay so (the closing kick times a = 0).
      const double ma = sleeping ? a * him : him, mi = sleeping ? a * hii : hii;
      double vx = VX[i] + (fx - FXo[i]) * ma, vy = VY[i] + (fy - FYo[i]) * ma, vz = VZ[i] + (fz - FZo[i]) * ma;
      double wx = WX[i] + (tx - TXo[i]) * mi, wy = WY[i] + (ty - TYo[i]) * mi, wz = WZ[i] + (tz - TZo[i]) * mi;
      if constexpr (kick == Kick::kCloseAndOpen)  // the next step's opening half kick and drift
        open_grain(X[i], Y[i], Z[i], vx, vy, vz, wx, wy, wz, fx, fy, fz, tx, ty, tz, act * him, act * hii, act * dt,
                   X0[i], Y0[i], Z0[i], dmax2, sum);
      VX[i] = vx; VY[i] = vy; VZ[i] = vz; WX[i] = wx; WY[i] = wy; WZ[i] = wz;
    }
  }
  w.thread_max_overlap[t] = dmax_wall;
  w.thread_wall_fx[t] = wall_x;
  w.thread_wall_fy[t] = wall_y;
  w.thread_wall_fz[t] = wall_z;
  if constexpr (kick == Kick::kCloseAndOpen) {
    w.thread_max_disp[t] = dmax2;
    w.thread_sum[t] = sum;
  }
  w.thread_wakes[t] = wakes;
}

// The opening half kick and drift of a step, for the grains [i0, i1): x += dt (v + (dt/2)
// a_old), and the velocity predicted at the full step, v + dt a_old, at which the
// velocity-dependent forces (damping, friction) are evaluated, so that they are second-order
// accurate in dt like the elastic ones; the largest squared displacement since the build and
// a finiteness sum. The pass that closes a step usually opens the next too (finish_pass).
void World::open_pass(int t, std::size_t i0, std::size_t i1) {
  Impl& w = *impl_;
  const double dt = dt_, h = 0.5 * dt_;
  double dmax2 = 0.0, sum = 0.0;
  const bool sleeping = sleep_.on() && w.aw.size() == g_.size();
  for (std::size_t i = i0; i < i1; ++i)
    if (!sleeping || w.aw[i] != 0.0)
      open_grain(g_.x[i], g_.y[i], g_.z[i], g_.vx[i], g_.vy[i], g_.vz[i], g_.wx[i], g_.wy[i], g_.wz[i], w.fx[i],
                 w.fy[i], w.fz[i], w.tx[i], w.ty[i], w.tz[i], h * w.inv_m[i], h * w.inv_i[i], dt, w.x0[i], w.y0[i],
                 w.z0[i], dmax2, sum);
  w.thread_max_disp[t] = dmax2;
  w.thread_sum[t] = sum;
}

void World::compute_forces(bool reference, Kick kick) {
  Impl& w = *impl_;
  const std::size_t n = g_.size();
  const double* X = g_.x.data(); const double* Z = g_.z.data();
  const double* VX = g_.vx.data(); const double* VY = g_.vy.data(); const double* VZ = g_.vz.data();
  const double* WX = g_.wx.data(); const double* WY = g_.wy.data(); const double* WZ = g_.wz.data();
  const double* R = g_.r.data();
  const double vreg = law_.slip_speed;
  // The history springs advance by a step of slip only in a step's own evaluation; the one that
  // (re)starts a run after a build and forces_now() read them without storing.
  w.advance_springs = kick != Kick::kNone;
  w.for_threads([&](int t) { pair_forces(t, reference); });
  double dmax = 0.0;
  for (int t = 0; t < w.nthreads; ++t) dmax = std::max(dmax, w.thread_max_overlap[t]);
  const bool sleeping = sleep_.on() && w.aw.size() == n;
  if (sleeping) extra_forces(dmax);
  double dbody = 0.0;  // the intruder's largest overlap, apart from the pairs' and the walls' (the check's message)

  // The intruder (serial: a few hundred candidates), into the buffer of the thread whose
  // range holds the grain (candidates are in increasing order).
  load_ = IntruderLoad{};
  contacts_.clear();
  mesh_contacts_.clear();
  if (intruder_) {
    const Intruder& in = *intruder_;
    const double mui = law_.mu_pi, ktr = law_.tangent_factor() * law_.tangential_ratio;
    const bool convex = in.convex();
    const bool plate = in.leading_normal.squaredNorm() != 0.0;
    OutlineContact oc[kMaxGrainContacts];
    int owner = 0;
    for (const std::int32_t i : w.candidates) {
      while (i >= w.ranges[owner + 1]) ++owner;
      double* b = w.buf[owner].data();
      double* bfx = b; double* bfy = b + n; double* bfz = b + 2 * n;
      double* btx = b + 3 * n; double* bty = b + 4 * n; double* btz = b + 5 * n;
      const Eigen::Vector2d p = in.to_body(Eigen::Vector2d(X[i], Z[i]));
      const double ri = R[i];
      int nc;
      if (convex) {  // one contact, at the closest point (intruder.hpp)
        Eigen::Vector2d n2;
        const double d = in.distance(p, n2);
        if (d >= ri) continue;
        oc[0] = {p - d * n2, n2, d};
        nc = 1;
      } else {
        nc = in.contacts(p, ri, oc);
      }
      for (int c = 0; c < nc; ++c) {
        const double delta = ri - oc[c].distance;
        dbody = std::max(dbody, delta);
        const Eigen::Vector2d nw = in.to_world_dir(oc[c].normal);  // from the surface to the grain centre
        const Eigen::Vector2d arm = in.to_world_dir(oc[c].point);   // contact point from the body origin
        const double nx = nw.x(), nz = nw.y();
        // Grain surface velocity at the contact minus the intruder's there (V + w x arm):
        // v - V + w_g x (-r n) - w x arm.
        const double vix = in.velocity.x() + in.omega * arm.y(), viz = in.velocity.y() - in.omega * arm.x();
        const double ux = VX[i] - vix - ri * (WY[i] * nz);
        const double uy = VY[i] - ri * (WZ[i] * nx - WX[i] * nz);
        const double uz = VZ[i] - viz + ri * (WY[i] * nx);
        const double un = ux * nx + uz * nz;
        const double fn = normal_force(w.kwall[i], law_.gn, delta, -un, law_.hooke);
        const double tx_ = ux - un * nx, ty_ = uy, tz_ = uz - un * nz;
        double ftx, fty, ftz;  // the tangential force on the grain
        if (law_.history) {
          const double sd = law_.overlap_factor(delta);
          const Eigen::Vector3d ft = body_spring(g_.id[i], nx, 0.0, nz, tx_, ty_, tz_, ktr * w.kwall[i] * sd,
                                                 law_.gn * sd, mui * fn);
          ftx = ft.x(); fty = ft.y(); ftz = ft.z();
        } else {
          const double vt = std::sqrt(tx_ * tx_ + ty_ * ty_ + tz_ * tz_);
          const double cf = mui * fn / std::max(vt, vreg);
          ftx = -cf * tx_; fty = -cf * ty_; ftz = -cf * tz_;
        }
        const double Fx = fn * nx + ftx, Fy = fty, Fz = fn * nz + ftz;  // on the grain
        bfx[i] += Fx; bfy[i] += Fy; bfz[i] += Fz;
        // Torque on the grain: (-r n) x F_t.
        btx[i] += -ri * (0.0 * ftz - nz * fty);
        bty[i] += -ri * (nz * ftx - nx * ftz);
        btz[i] += -ri * (nx * fty - 0.0 * ftx);
        if (law_.mu_roll > 0.0) {  // rolling resistance: a torque on the grain, its opposite on the body
          const Eigen::Vector3d m =
              rolling_on_body(law_.mu_roll, vreg, ri, w.kwall[i] * delta * law_.overlap_factor(delta),
                              {WX[i], WY[i] - in.omega, WZ[i]}, {nx, 0.0, nz});
          btx[i] += m.x(); bty[i] += m.y(); btz[i] += m.z();
          load_.torque -= m.y();
        }
        // On the intruder: minus that, and its moment about the body origin.
        const Eigen::Vector2d f(-Fx, -Fz);
        if (!plate) {
          load_.lead += f;
        } else {
          const double cn = oc[c].normal.dot(in.leading_normal);
          (cn > 1.0 - 1e-9 ? load_.lead : cn < -1.0 + 1e-9 ? load_.trail : load_.edge) += f;
        }
        load_.torque += arm.y() * f.x() - arm.x() * f.y();
        load_.force3 -= Eigen::Vector3d(Fx, Fy, Fz);
        if (record_) contacts_.push_back({arm, nw, f});
      }
    }
    load_.torque3 = Eigen::Vector3d(0.0, load_.torque, 0.0);
  }
  if (mesh_) mesh_forces(dbody);
  if (law_.history && (intruder_ || mesh_)) advance_body_springs();

  // One pass over the grains: reduce the buffers, add walls (frictionless: normal force only)
  // and gravity; then, as `kick` asks, the step's closing half kick
  //   v = v_half + (dt/2) a_new = v_pred + (dt/2) (a_new - a_old)
  // and the next step's opening half kick and drift (open_step). Vectorised: the buffers of
  // threads 1.. are first added into thread 0's, and the walls are branch-free.
  w.fx.resize(n); w.fy.resize(n); w.fz.resize(n); w.tx.resize(n); w.ty.resize(n); w.tz.resize(n);
  const int T = w.nthreads;
  w.for_threads([&](int t) {
    const std::size_t i0 = w.ranges[t], i1 = w.ranges[t + 1];
    const bool wy = !box_.periodic_y;
    auto run = [&](auto k) {
      constexpr Kick K = decltype(k)::value;
      if (wy) sleeping ? finish_pass<K, true, true>(t, i0, i1) : finish_pass<K, true, false>(t, i0, i1);
      else sleeping ? finish_pass<K, false, true>(t, i0, i1) : finish_pass<K, false, false>(t, i0, i1);
    };
    switch (kick) {
      case Kick::kNone: run(std::integral_constant<Kick, Kick::kNone>{}); break;
      case Kick::kClose: run(std::integral_constant<Kick, Kick::kClose>{}); break;
      case Kick::kCloseAndOpen: run(std::integral_constant<Kick, Kick::kCloseAndOpen>{}); break;
    }
  });
  wall_force_ = Eigen::Vector3d::Zero();
  double dwall = 0.0;
  for (int t = 0; t < T; ++t) {
    dwall = std::max(dwall, w.thread_max_overlap[t]);
    wall_force_ += Eigen::Vector3d(w.thread_wall_fx[t], w.thread_wall_fy[t], w.thread_wall_fz[t]);
  }
  overlap_at_ = dbody > dmax && dbody >= dwall ? "between a grain and the intruder"
                : dwall > dmax                 ? "between a grain and a wall"
                                               : "between two grains";
  max_overlap_ = std::max({dmax, dbody, dwall}) / spec_.d_small;
  if (sleeping) {
    long woke = 0;
    for (int t = 0; t < T; ++t) woke += w.thread_wakes[t];
    if (woke > 0) wake_grains();
  }
}

// Two passes over the grains per step: the pair loop, and one pass that reduces the forces,
// closes the step (half kick) and opens the next (half kick, drift). The first step of a call
// opens in a pass of its own, the last closes without opening: between calls the state is
// that of a completed step.
void World::step(long nsteps) {
  if (nsteps < 0) throw InputError("World::step: negative step count");  // no string unless thrown
  Impl& w = *impl_;
  const std::size_t n = g_.size();
  if (!w.valid || w.fx.size() != n) {
    rebuild();
    compute_forces(reference_loop_, Kick::kNone);
    check_state();
  }
  if (nsteps == 0) return;
  const double dt = dt_;
  const double skin = num_.skin * spec_.d_small;
  const int T = w.nthreads;
  w.for_threads([&](int t) { open_pass(t, w.ranges[t], w.ranges[t + 1]); });
  for (long s = 0; s < nsteps; ++s) {
    double dmax2 = 0.0, sum = 0.0;
    for (int t = 0; t < T; ++t) {
      dmax2 = std::max(dmax2, w.thread_max_disp[t]);
      sum += w.thread_sum[t];
    }
    if (!std::isfinite(sum)) {
      std::ostringstream m;
      m << "DEM check failed at step " << steps_ << " (t = " << time_
        << " s): a grain position or velocity is not finite. The integration is unstable: raise "
           "dt_safety (smaller time step) or raise the contact law's slip_speed.";
      throw SimulationError(m.str());
    }
    double intr_disp = 0.0;
    if (mesh_) {
      advance_pose(mesh_->position, mesh_->rotation, mesh_->velocity, mesh_->omega, dt);
      // Rotation since the build: the angle of R0^T R, times the bounding radius.
      const double c = std::clamp(0.5 * ((w.mesh_rot0.transpose() * mesh_->rotation).trace() - 1.0), -1.0, 1.0);
      intr_disp = (mesh_->position - w.mesh0).norm() + std::acos(c) * mesh_->bounding_radius();
    }
    if (intruder_) {
      intruder_->position += dt * intruder_->velocity;
      intruder_->angle += dt * intruder_->omega;
      intr_disp = (intruder_->position - w.intruder0).norm() +
                  std::abs(intruder_->angle - w.intruder_angle0) * intruder_->bounding_radius();
    }
    time_ += dt;
    ++steps_;
    w.fx.swap(w.fx_old); w.fy.swap(w.fy_old); w.fz.swap(w.fz_old);
    w.tx.swap(w.tx_old); w.ty.swap(w.ty_old); w.tz.swap(w.tz_old);
    // A build when the skin is used up; while grains sleep, also at least every check_steps
    // (to let more fall asleep) and when the woken grains' extra pairs outgrow a sixteenth of
    // the list (they run serially).
    const bool sleep_due = sleep_.on() && (steps_ - w.build_step >= sleep_.check_steps ||
                                           16 * w.ex_j.size() > w.nb_j.size());
    if (std::sqrt(dmax2) + intr_disp > 0.5 * skin || sleep_due) rebuild(true);
    compute_forces(reference_loop_, s + 1 < nsteps ? Kick::kCloseAndOpen : Kick::kClose);
    check_state();
#ifndef NDEBUG
    if (intruder_ || mesh_) check_outside_intruder();  // every step in debug builds; at every build in all
#endif
  }
}

}  // namespace grft::dem
