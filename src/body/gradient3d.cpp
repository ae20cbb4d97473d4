#include "grft/body/gradient3d.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "grft/angles.hpp"
#include "grft/error.hpp"

namespace grft {

namespace {
// Derivative slots: 0-2 p_WB, 3-5 theta, 6-8 v_WB, 9-11 w_WB, 12-20 the element's three
// body-frame vertices (x, y, z each).
constexpr int kPose = 12, kSlots = 21;
using Der = Eigen::Matrix<double, kSlots, 1>;
using AD = Eigen::AutoDiffScalar<Der>;

AD constant(double x) { return AD(x, Der::Zero()); }
AD variable(double x, int slot) { return AD(x, kSlots, slot); }

struct V3 {
  AD x, y, z;
};
V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(const AD& s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
AD dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
V3 constant(const Eigen::Vector3d& v) { return {constant(v.x()), constant(v.y()), constant(v.z())}; }
V3 variables(const Eigen::Vector3d& v, int slot) {
  return {variable(v.x(), slot), variable(v.y(), slot + 1), variable(v.z(), slot + 2)};
}
}  // namespace

// The autodiff forms the laws' templates call (declared in medium3d.hpp).
namespace detail {
template <>
AD sqrt0<AD>(const AD& x) {
  const double s = std::sqrt(x.value());
  return AD(s, s > 0.0 ? Der(x.derivatives() / (2.0 * s)) : Der(Der::Zero()));
}
}  // namespace detail

template <>
PlateTable3D::Pair<AD> PlateTable3D::at_diamond<AD>(const AD& p) const {
  // Invert the diamond angle exactly (as the constructor does for its grid), then the table.
  const bool back = p.value() > 1.0;
  const AD q = back ? AD(2.0 - p) : p;
  const AD a0 = atan2(q, AD(1.0 - q));
  const AD alpha = back ? AD(kPi - a0) : a0;
  // k / w with w = sin alpha + |cos alpha| (cos alpha < 0 exactly on the back branch).
  const double al = alpha.value(), w = std::sin(al) + std::abs(std::cos(al));
  const double dw = std::cos(al) + (back ? std::sin(al) : -std::sin(al));
  const auto k = table_.horizontal_per_depth(al);
  const auto dk = table_.horizontal_per_depth_derivative(al);
  const auto ratio = [&](int c) {
    return AD(k[c] / w, Der(((dk[c] * w - k[c] * dw) / (w * w)) * alpha.derivatives()));
  };
  return {ratio(0), ratio(1)};
}

template <>
AD TreersFractions::f1_odd<AD>(const AD& s) const {
  // sgn(s) f1(|s|) has slope f1'(|s|) on both sides (f1(0) = 0): C1 through s = 0.
  const double a = std::min(std::abs(s.value()), 1.0), sgn = s.value() > 0 ? 1.0 : (s.value() < 0 ? -1.0 : 0.0);
  const double slope = std::abs(s.value()) <= 1.0 ? f1_slope(a) : 0.0;
  return AD(sgn * f1_exact(a), Der(slope * s.derivatives()));
}

template <>
AD TreersFractions::f23_at<AD>(const AD& x) const {
  const double a = std::clamp(x.value(), 0.0, 1.0);
  const double slope = x.value() >= 0.0 && x.value() <= 1.0 ? f23_slope(a) : 0.0;
  return AD(f23_exact(a), Der(slope * x.derivatives()));
}

template <>
Generic3D::Pair<AD> Generic3D::at_diamond<AD>(const AD& pb, const AD& pg) const {
  // The angles of the diamond angles (as the constructor's grid does), then the table's own
  // interpolant and its slopes.
  const AD beta = atan2(pb, AD(1.0 - abs(pb))), gamma = atan2(pg, AD(1.0 - abs(pg)));
  const auto a = table_.alpha_slopes(beta.value(), gamma.value());
  return {AD(a[0], Der(a[2] * beta.derivatives() + a[4] * gamma.derivatives())),
          AD(a[1], Der(a[3] * beta.derivatives() + a[5] * gamma.derivatives()))};
}

namespace {

struct State {
  V3 p, theta, v, w, q;
  double h, floor2;
  double ramp;   // EvalOptions::lead_ramp
  double under;  // EvalOptions::underside_weight
  double eps;    // the mesh's coordinate_precision (Surface::slack)
};

struct FaceResult {
  bool active = false, clipped = false, slow = false, outside = false;
  AD F[3], M[3];
};

// One face: world vertices P_k = R0 X_k + theta x (R0 X_k) + p, the evaluator's leading test
// at the centroid velocity, the law's exact stress, and int max(depth, 0) dA with its exact
// lever arm over the submerged polygon.
template <class Law>
FaceResult face_wrench(const Law& law, const Eigen::Matrix3d& R0, const Eigen::Vector3d& p0, const Twist& V,
                       const State& s, const Eigen::Vector3d (&X)[3]) {
  FaceResult out;
  // The same decisions in double first (dry, zero area, at rest, not leading): most elements
  // stop here and never pay for the derivatives.
  Eigen::Vector3d Pw[3];
  double dval[3];
  for (int k = 0; k < 3; ++k) {
    Pw[k] = R0 * X[k] + p0;
    dval[k] = s.h - Pw[k].z();
  }
  if (dval[0] < 0 && dval[1] < 0 && dval[2] < 0) return out;  // dry
  const Eigen::Vector3d crv = (Pw[1] - Pw[0]).cross(Pw[2] - Pw[0]);
  if (!(crv.norm() > 0.0)) return out;  // zero area: no force (as in Surface)
  const Eigen::Vector3d uv = V.v_WB + V.w_WB.cross((Pw[0] + Pw[1] + Pw[2]) / 3.0 - p0);
  if (!(uv.squaredNorm() > s.floor2)) {
    out.slow = true;
    return out;
  }
  const LeadWeight lw = lead_weight<Law>(s.ramp);
  // The evaluator's slack (Surface::slack): within it of a tie, at the tie.
  const double tau = normal_slack(X[0], X[1], X[2], s.eps), shift = Law::inclusive ? tau : -tau;
  Eigen::Vector3d n0 = crv.normalized();
  const double vertical = std::max(tau, kVerticalTolerance);
  if (std::abs(n0.z()) <= vertical) n0.z() = 0.0;
  const double w0 = lw(n0.dot(uv.normalized()) + shift);
  if (!(w0 > 0.0)) return out;

  V3 P[3];
  for (int k = 0; k < 3; ++k) {
    const V3 xb = variables(X[k], kPose + 3 * k);
    const V3 r0 = {R0(0, 0) * xb.x + R0(0, 1) * xb.y + R0(0, 2) * xb.z,
                   R0(1, 0) * xb.x + R0(1, 1) * xb.y + R0(1, 2) * xb.z,
                   R0(2, 0) * xb.x + R0(2, 1) * xb.y + R0(2, 2) * xb.z};
    P[k] = r0 + cross(s.theta, r0) + s.p;
  }
  const V3 cr = cross(P[1] - P[0], P[2] - P[0]);
  const AD inv = AD(1.0) / detail::sqrt0(dot(cr, cr));
  V3 n = inv * cr;
  if (std::abs(n.z.value()) <= vertical) n.z = constant(0.0);  // a vertical face (no derivative)
  const AD third(1.0 / 3.0);
  const V3 c = third * (P[0] + P[1] + P[2]);
  const V3 u = s.v + cross(s.w, c - s.p);
  const V3 vh = (AD(1.0) / detail::sqrt0(dot(u, u))) * u;
  const Stress3T<AD> k0 = law.stress(n.x, n.y, n.z, vh.x, vh.y, vh.z);
  // The leading weight: 1 under the rule and on the ramp's flat part (derivative 0 there), the
  // ramp c + s (n . v_hat) inside it, with its derivatives.
  AD lwt = s.ramp > 0.0 && w0 < 1.0 ? AD(lw.c) + AD(lw.s) * (dot(n, vh) + constant(shift)) : AD(1.0);
  // A face looking down carries the underside weight (a step in n_z: no derivative but at 0).
  if (n.z.value() < 0.0) lwt = AD(s.under * lwt);
  const Stress3T<AD> k{lwt * k0.x, lwt * k0.y, lwt * k0.z};
  // Submerged polygon (Sutherland-Hodgman against depth >= 0, at most 4 vertices).
  V3 Q[4];
  AD dq[4];
  int m = 0;
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3;
    const AD da = AD(s.h - P[a].z), db = AD(s.h - P[b].z);
    if (dval[a] >= 0) {
      Q[m] = P[a];
      dq[m++] = da;
    }
    if ((dval[a] >= 0) != (dval[b] >= 0)) {
      const AD t = da / AD(da - db);
      Q[m] = P[a] + t * (P[b] - P[a]);
      dq[m++] = constant(0.0);
    }
  }
  if (m < 3) return out;
  out.clipped = m != 3 || dval[0] < 0 || dval[1] < 0 || dval[2] < 0;
  for (int c3 = 0; c3 < 3; ++c3) out.F[c3] = out.M[c3] = constant(0.0);
  for (int t = 1; t + 1 < m; ++t) {
    const V3 ct = cross(Q[t] - Q[0], Q[t + 1] - Q[0]);
    const AD At = AD(0.5 * detail::sqrt0(dot(ct, ct)));
    const AD ds = dq[0] + dq[t] + dq[t + 1];
    const AD wgt = At * ds * third;
    const V3 f = {wgt * k.x, wgt * k.y, wgt * k.z};
    // int (r - q) d dA / int d dA = (sum r_i d_i + sum r_i sum d_i) / (4 sum d_i), linear d.
    const V3 r0 = Q[0] - s.q, r1 = Q[t] - s.q, r2 = Q[t + 1] - s.q;
    V3 g;
    if (ds.value() > 0.0) {
      const AD i4 = AD(1.0) / AD(4.0 * ds);
      g = i4 * (dq[0] * r0 + dq[t] * r1 + dq[t + 1] * r2 + ds * (r0 + r1 + r2));
    } else {
      g = third * (r0 + r1 + r2);
    }
    const V3 mo = cross(g, f);
    out.F[0] += f.x;
    out.F[1] += f.y;
    out.F[2] += f.z;
    out.M[0] += mo.x;
    out.M[1] += mo.y;
    out.M[2] += mo.z;
  }
  out.active = true;
  // Out of the horizontal under a horizontal-only law: counted, no force (as in the evaluator).
  out.outside = Law::horizontal_only && std::abs(vh.z.value()) > kHorizontalTolerance;
  if (out.outside)
    for (int r = 0; r < 3; ++r) out.F[r] = out.M[r] = AD(0.0, Der::Zero());
  return out;
}

// The mesh is the caller's construction input: a bad one throws. The state is per call, as
// for evaluate(): a bad one gives a zero wrench and derivatives with the evaluator's flag.
void check_mesh(const TriMesh& mesh) {
  require(!mesh.faces.empty(), "wrench_jacobian: the mesh has no faces");
  const int nv = static_cast<int>(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite())
      throw InputError("wrench_jacobian: mesh vertex " + std::to_string(i) + " has a non-finite coordinate");
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.faces[f][k] < 0 || mesh.faces[f][k] >= nv)
        throw InputError("wrench_jacobian: mesh face " + std::to_string(f) + " refers to vertex " +
                         std::to_string(mesh.faces[f][k]) + ", but the mesh has " + std::to_string(nv) + " vertices");
}

}  // namespace

WrenchJacobian3D wrench_jacobian(const TriMesh& mesh, const Medium3D& medium, const Pose& X, const Twist& V,
                                 const EvalOptions& opt, bool vertex_derivatives) {
  check_mesh(mesh);
  if (const std::uint32_t bad = state_flags(X, V, opt)) {
    WrenchJacobian3D out;
    out.wrench.flags = bad;
    out.wrench.point = opt.moment_point.value_or(X.p_WB);
    for (auto* b : {&out.position, &out.rotation, &out.velocity, &out.omega}) b->setZero();
    if (vertex_derivatives) out.vertices.setZero(6, 3 * static_cast<Eigen::Index>(mesh.vertices.size()));
    return out;
  }
  State s;
  s.p = variables(X.p_WB, 0);
  s.theta = variables(Eigen::Vector3d::Zero(), 3);
  s.v = variables(V.v_WB, 6);
  s.w = variables(V.w_WB, 9);
  s.q = opt.moment_point ? constant(*opt.moment_point) : s.p;
  s.h = opt.surface_z;
  s.floor2 = opt.speed_floor * opt.speed_floor;
  s.ramp = opt.lead_ramp;
  s.under = opt.underside_weight.value_or(default_underside_weight(medium));
  s.eps = coordinate_precision(mesh);

  WrenchJacobian3D out;
  out.wrench.point = opt.moment_point.value_or(X.p_WB);
  Eigen::Matrix<double, 6, kPose> pose_twist = Eigen::Matrix<double, 6, kPose>::Zero();
  if (vertex_derivatives) out.vertices.setZero(6, 3 * static_cast<Eigen::Index>(mesh.vertices.size()));
  Eigen::Matrix<double, 6, 1> value = Eigen::Matrix<double, 6, 1>::Zero();
  int slow = 0;
  // Faces in blocks: a parallel pass fills the block's results, a serial pass sums them in face
  // order, so the result does not depend on the thread count and memory stays bounded.
  constexpr std::size_t kBlock = 16384;
  std::vector<FaceResult> res(std::min(kBlock, mesh.faces.size()));
  for (std::size_t b0 = 0; b0 < mesh.faces.size(); b0 += kBlock) {
    const std::size_t b1 = std::min(b0 + kBlock, mesh.faces.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(b0, b1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t f = r.begin(); f != r.end(); ++f) {
        const auto& t = mesh.faces[f];
        const Eigen::Vector3d Xf[3] = {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
        res[f - b0] = std::visit([&](const auto& law) { return face_wrench(law, X.R_WB, X.p_WB, V, s, Xf); }, medium);
      }
    });
    for (std::size_t f = b0; f < b1; ++f) {
      const FaceResult& fr = res[f - b0];
      slow += fr.slow ? 1 : 0;
      if (!fr.active) continue;
      out.wrench.leading += 1;
      out.wrench.clipped += fr.clipped ? 1 : 0;
      out.wrench.outside_model += fr.outside ? 1 : 0;
      for (int row = 0; row < 6; ++row) {
        const AD& y = row < 3 ? fr.F[row] : fr.M[row - 3];
        value[row] += y.value();
        pose_twist.row(row) += y.derivatives().head<kPose>().transpose();
        if (vertex_derivatives)
          for (int k = 0; k < 3; ++k)
            out.vertices.block<1, 3>(row, 3 * mesh.faces[f][k]) +=
                y.derivatives().segment<3>(kPose + 3 * k).transpose();
      }
    }
  }
  out.wrench.F = value.head<3>();
  out.wrench.M = value.tail<3>();
  if (out.wrench.outside_model) out.wrench.flags |= kOutsideModel;
  const bool rotating = V.w_WB.squaredNorm() > 0.0;
  if (slow || (!rotating && !(V.v_WB.norm() > opt.speed_floor))) out.wrench.flags |= kSpeedBelowFloor;
  out.position = pose_twist.block<6, 3>(0, 0);
  out.rotation = pose_twist.block<6, 3>(0, 3);
  out.velocity = pose_twist.block<6, 3>(0, 6);
  out.omega = pose_twist.block<6, 3>(0, 9);
  return out;
}

}  // namespace grft
