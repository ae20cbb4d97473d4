// The DEM world's walls and intruder: the forces beyond the pair loop (a section's or a mesh's
// contacts), and the checks of the state.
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
std::string pct(double x) {
  std::ostringstream s;
  s.precision(3);
  s << 100.0 * x << "%";
  return s.str();
}
}  // namespace

void World::extra_forces(double& dmax) {
  Impl& w = *impl_;
  const std::size_t n = g_.size();
  double* xb = w.xb.data();
  for (const std::int32_t i : w.touched) {
    xb[i] = w.sx[i]; xb[n + i] = w.sy[i]; xb[2 * n + i] = w.sz[i];
    xb[3 * n + i] = xb[4 * n + i] = xb[5 * n + i] = 0.0;
  }
  if (w.seg_i.empty()) return;
  pair_forces(-1, false);
  dmax = std::max(dmax, w.extra_max_overlap);
}


// The mesh intruder's contacts (serial, like the section's): the same law in 3D, each contact
// at the surface point the resolution gives (mesh_intruder.hpp), into the buffer of the thread
// whose range holds the grain.
void World::mesh_forces(double& dmax) {
  Impl& w = *impl_;
  const std::size_t n = g_.size();
  const MeshIntruder& in = *mesh_;
  const double mui = law_.mu_pi, vreg = law_.slip_speed, ktr = law_.tangent_factor() * law_.tangential_ratio;
  MeshContact mc[kMaxGrainContacts];
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  int owner = 0;
  for (const std::int32_t i : w.candidates) {
    while (i >= w.ranges[owner + 1]) ++owner;
    double* b = w.buf[owner].data();
    const Eigen::Vector3d pw(g_.x[i], g_.y[i], g_.z[i]);
    const double ri = g_.r[i];
    const int nc = in.contacts(in.to_body(pw), ri, mc);
    for (int c = 0; c < nc; ++c) {
      const double delta = ri - mc[c].distance;
      dmax = std::max(dmax, delta);
      const Eigen::Vector3d nw = in.to_world_dir(mc[c].normal);  // from the surface to the grain centre
      const Eigen::Vector3d arm = in.to_world_dir(mc[c].point);  // contact point from the body origin
      const Eigen::Vector3d vg(g_.vx[i], g_.vy[i], g_.vz[i]), wg(g_.wx[i], g_.wy[i], g_.wz[i]);
      // Grain surface velocity at the contact minus the body's there.
      const Eigen::Vector3d u = vg + wg.cross(-ri * nw) - (in.velocity + in.omega.cross(arm));
      const double un = u.dot(nw);
      const double fn = normal_force(w.kwall[i], law_.gn, delta, -un, law_.hooke);
      const Eigen::Vector3d ut = u - un * nw;
      Eigen::Vector3d ft;
      if (law_.history) {
        const double sd = law_.overlap_factor(delta);
        ft = body_spring(g_.id[i], nw.x(), nw.y(), nw.z(), ut.x(), ut.y(), ut.z(), ktr * w.kwall[i] * sd, law_.gn * sd,
                         mui * fn);
      } else {
        ft = -(mui * fn / std::max(ut.norm(), vreg)) * ut;
      }
      const Eigen::Vector3d f = fn * nw + ft;  // on the grain
      Eigen::Vector3d tg = (-ri * nw).cross(ft);
      if (law_.mu_roll > 0.0) {  // rolling resistance: a torque on the grain, its opposite on the body
        const Eigen::Vector3d m =
            rolling_on_body(law_.mu_roll, vreg, ri, w.kwall[i] * delta * law_.overlap_factor(delta), wg - in.omega, nw);
        tg += m;
        torque -= m;
      }
      b[i] += f.x(); b[n + i] += f.y(); b[2 * n + i] += f.z();
      b[3 * n + i] += tg.x(); b[4 * n + i] += tg.y(); b[5 * n + i] += tg.z();
      force -= f;
      torque -= arm.cross(f);
      if (record_) mesh_contacts_.push_back({arm, nw, -f});
    }
  }
  load_.force3 = force;
  load_.torque3 = torque;
  load_.lead = Eigen::Vector2d(force.x(), force.z());
  load_.torque = torque.y();
}

void World::check_outside_intruder() const {
  if (mesh_) {
    for (const std::int32_t i : impl_->candidates) {
      if (!mesh_->inside_near_surface(mesh_->to_body(Eigen::Vector3d(g_.x[i], g_.y[i], g_.z[i])), g_.r[i])) continue;
      std::ostringstream s;
      s << "DEM check failed at step " << steps_ << " (t = " << time_ << " s): grain " << g_.id[i] << " at (" << g_.x[i]
        << ", " << g_.y[i] << ", " << g_.z[i] << ") m has its centre inside the intruder '" << mesh_->name()
        << "'. A contact that deep means the time step is too long for the intruder's speed or a part of the mesh "
           "is thinner than a grain radius can resolve: raise dt_safety or impact_speed, or thicken the body.";
      throw SimulationError(s.str());
    }
    return;
  }
  const Intruder& in = *intruder_;
  for (const std::int32_t i : impl_->candidates) {
    if (!in.contains(in.to_body(Eigen::Vector2d(g_.x[i], g_.z[i])))) continue;
    std::ostringstream s;
    s << "DEM check failed at step " << steps_ << " (t = " << time_ << " s): grain " << g_.id[i] << " at (" << g_.x[i]
      << ", " << g_.z[i] << ") m has its centre inside the intruder '" << in.name()
      << "'. A contact that deep means the time step is too long for the intruder's speed or the "
         "outline is thinner than a grain radius can resolve: raise dt_safety or impact_speed, or thicken the body.";
    throw SimulationError(s.str());
  }
}

void World::check_state() const {
  if (max_overlap_ > num_.max_overlap) {
    std::ostringstream s;
    s << "DEM check failed at step " << steps_ << " (t = " << time_ << " s): the largest overlap is "
      << pct(max_overlap_) << " of the small diameter, " << overlap_at_ << ", above the bound " << pct(num_.max_overlap)
      << " (numerics max_overlap). The contacts are too soft for this load or the grains collide "
         "too fast for the time step: raise k, lower the intruder speed, or raise impact_speed / dt_safety; "
         "a medium meant to be this soft needs a larger bound (max_overlap; --max-overlap on the command line).";
    throw SimulationError(s.str());
  }
}

}  // namespace grft::dem
