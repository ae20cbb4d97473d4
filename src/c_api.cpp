#include "grft/grft_c.h"

#include "c_api_detail.hpp"

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <memory>
#include <new>
#include <string>
#include <type_traits>
#include <vector>

#include "grft/error.hpp"
#include "grft/body/evaluator.hpp"
#include "grft/body/gradient3d.hpp"
#include "grft/plane/section.hpp"
#include "grft/body/trimesh.hpp"
#include "grft/body/mesh_topology.hpp"
#include "grft/front/model.hpp"
#include "grft/media/wedge_model.hpp"

struct grft_evaluator {
  grft::Evaluator ev;  // its Surface checks the mesh as a body first
  grft::TriMesh mesh;  // the faces the Surface kept (inner shells left out), for the Jacobian
  grft::Evaluator::Workspace ws;
  grft_evaluator(const grft::TriMesh& m, grft::Medium3D med, grft::SurfaceOptions so = {})
      : ev(std::make_shared<const grft::Surface>(m, so), std::move(med)),
        mesh(grft::body_faces(m)),
        ws(ev.make_workspace()) {}
};

namespace {
// The thread's last error in a fixed buffer: setting it allocates nothing, so the evaluation
// calls can refuse a struct or an option on their allocation-free path.
thread_local char g_error[1024];
void set_error(const char* s) { std::snprintf(g_error, sizeof g_error, "%s", s); }
void set_error(const std::string& s) { set_error(s.c_str()); }
// A number as format_double writes it (shortest round trip), without a string.
const char* number(double x, char (&buf)[32]) {
  const auto r = std::to_chars(buf, buf + sizeof buf - 1, x);
  *r.ptr = '\0';
  return buf;
}

// The versioned structs (grft_c.h): a caller's struct holds the fields its struct_size covers.
// kFirst*Size: each struct's first version (every field it has today); a field appended later
// is read through GRFT_FIELD, so an older caller's struct gives that field's default.
constexpr std::size_t kFirstMediumSize = offsetof(grft_medium_params, tension);
constexpr std::size_t kFirstOptionsSize = sizeof(grft_options);
#define GRFT_FIELD(caller, defaults, f)                                                                             \
  (offsetof(std::remove_reference_t<decltype(caller)>, f) + sizeof((caller).f) <= (caller).struct_size ? (caller).f \
                                                                                                       : (defaults).f)

// Whether the caller's struct_size is one this library reads; if not, the thread's error says
// what is wrong with it (written in place: no allocation).
template <class S>
bool struct_size_ok(const S& c, std::size_t first, const char* name) {
  if (c.struct_size >= first && c.struct_size <= sizeof(S)) return true;
  if (c.struct_size == 0)
    std::snprintf(g_error, sizeof g_error,
                  "%s.struct_size is 0: start the struct from %s_default(), then change fields", name, name);
  else if (c.struct_size < first)
    std::snprintf(g_error, sizeof g_error,
                  "%s.struct_size %zu is below the first version's %zu: not a %s (start it from %s_default())", name,
                  c.struct_size, first, name, name);
  else
    std::snprintf(g_error, sizeof g_error,
                  "%s.struct_size %zu is larger than this library's %zu: the caller was built against a newer "
                  "grft_c.h than the library it runs with",
                  name, c.struct_size, sizeof(S));
  return false;
}

// The caller's medium as the front layer's spec (grft/front/model.hpp), which builds it and
// refuses what the law does not read, in the words the command and Python use. C has no
// "unset": a field changed from its default is a field given.
grft::Medium3D medium_of(const grft_medium_params* caller) {
  grft_medium_params d;
  grft_medium_params_default(&d);
  if (!caller) caller = &d;
  if (!struct_size_ok(*caller, kFirstMediumSize, "grft_medium_params")) throw grft::InputError(g_error);
  const grft_medium_params& c = *caller;
  grft::ModelSpec s;
  s.spelling = grft::Spelling::c_field;
  const char* name = GRFT_FIELD(c, d, model_name);
  const char* table = GRFT_FIELD(c, d, table_csv);
  const int model = GRFT_FIELD(c, d, model);
  // The model by the command's name, or by the enum; table_csv is the front layer's table (the
  // plate table of "table", the file of "generic"; refused where no law reads it).
  if (name) {
    s.model = name;
  } else {
    switch (model) {
      case GRFT_MODEL_TABLE: s.model = "table"; break;
      case GRFT_MODEL_LI2013: s.model = "li2013"; break;
      case GRFT_MODEL_RFT3D: s.model = "rft3d"; break;
      case GRFT_MODEL_GENERIC: s.model = "generic"; break;
      default:
        throw grft::InputError("unknown model " + std::to_string(model) +
                               "; expected 0 (table), 1 (li2013), 2 (rft3d) or 3 (generic), or a model_name");
    }
  }
  if (table) s.table = table;
  const auto given = [](double v, double dflt) {
    return v == dflt ? std::optional<double>() : std::optional<double>(v);
  };
  // Li's zeta is its own parameter: always given to li2013, given to another law if changed.
  const double zeta = GRFT_FIELD(c, d, zeta);
  s.zeta = s.model == "li2013" ? std::optional<double>(zeta) : given(zeta, d.zeta);
  s.rft_density = given(GRFT_FIELD(c, d, rft_density), d.rft_density);
  s.rft_mu = given(GRFT_FIELD(c, d, rft_mu), d.rft_mu);
  s.rft_mu_surface = given(GRFT_FIELD(c, d, rft_mu_surface), d.rft_mu_surface);
  s.gravity = given(GRFT_FIELD(c, d, gravity), d.gravity);
  s.finite_body_scale = given(GRFT_FIELD(c, d, finite_body_scale), d.finite_body_scale);
  const int tension = GRFT_FIELD(c, d, tension);
  if (tension == GRFT_TENSION_ALLOWED) s.tension = "allowed";
  else if (tension != GRFT_TENSION_CLIPPED)
    throw grft::InputError("tension " + std::to_string(tension) + ": expected GRFT_TENSION_CLIPPED (0) or "
                           "GRFT_TENSION_ALLOWED (1)");
  return grft::medium_3d(s);
}

grft::Pose pose_of(const double* R, const double* p) {
  grft::Pose X;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.R_WB(r, c) = R[3 * r + c];
  X.p_WB = Eigen::Vector3d(p[0], p[1], p[2]);
  return X;
}

grft::Twist twist_of(const double* v, const double* w) {
  grft::Twist V;
  V.v_WB = Eigen::Vector3d(v[0], v[1], v[2]);
  V.w_WB = Eigen::Vector3d(w[0], w[1], w[2]);
  return V;
}

void write_wrench(const grft::Wrench3D& r, grft_wrench* out);

// The caller's options (NULL: the defaults) into o; false, with g_error set, for a struct_size
// this library does not read.
bool options_of(const grft_options* caller, grft::EvalOptions& o) {
  o = grft::EvalOptions{};
  if (!caller) return true;
  if (!struct_size_ok(*caller, kFirstOptionsSize, "grft_options")) return false;
  grft_options d;
  grft_options_default(&d);
  const grft_options& c = *caller;
  o.surface_z = GRFT_FIELD(c, d, surface_z);
  if (GRFT_FIELD(c, d, use_moment_point)) {
    const double* m = GRFT_FIELD(c, d, moment_point);
    o.moment_point = Eigen::Vector3d(m[0], m[1], m[2]);
  }
  o.speed_floor = GRFT_FIELD(c, d, speed_floor);
  o.lead_ramp = GRFT_FIELD(c, d, lead_ramp);
  const double weight = GRFT_FIELD(c, d, underside_weight);
  if (weight != 0.0) o.underside_weight = weight;  // 0: the law's own
  // Out of range: refused in the front layer's words (a NaN is the evaluator's non-finite input).
  if (std::isfinite(o.lead_ramp) && !grft::valid_lead_ramp(o.lead_ramp)) {
    char buf[32];
    std::snprintf(g_error, sizeof g_error, "lead_ramp %s, got %s", grft::kLeadRampRule, number(o.lead_ramp, buf));
    return false;
  }
  if (weight != 0.0 && !grft::valid_underside_weight(weight)) {  // the front layer's words, written in place
    char buf[32];
    std::snprintf(g_error, sizeof g_error, "underside_weight %s, got %s (0: the law's own)", grft::kUndersideWeightRule,
                  number(weight, buf));
    return false;
  }
  return true;
}

// The wrench of a call refused for its options: zero, about the body origin, GRFT_BAD_OPTION.
void write_refused(const double p[3], grft_wrench* out) {
  grft::Wrench3D r;
  r.point = Eigen::Vector3d(p[0], p[1], p[2]);
  r.flags = grft::kBadOption;
  write_wrench(r, out);
}

void write_wrench(const grft::Wrench3D& r, grft_wrench* out) {
  for (int k = 0; k < 3; ++k) {
    out->force[k] = r.F[k];
    out->torque[k] = r.M[k];
    out->point[k] = r.point[k];
  }
  out->leading = r.leading;
  out->clipped = r.clipped;
  out->outside_model = r.outside_model;
  out->flags = r.flags;
}

template <class F>
grft_evaluator* guarded(F&& make) {
  try {
    g_error[0] = '\0';
    return make();
  } catch (const std::exception& e) {
    set_error(e.what());
  } catch (...) {
    set_error("unknown error");
  }
  return nullptr;
}
}  // namespace

namespace grft::c_detail {
grft_evaluator* make_evaluator(const TriMesh& m, const grft_medium_params* medium) {
  return new grft_evaluator(m, medium_of(medium));
}
grft_evaluator* guarded(const std::function<grft_evaluator*()>& make) { return ::guarded(make); }
}  // namespace grft::c_detail

extern "C" {

void grft_medium_params_default(grft_medium_params* p) {
  if (!p) return;
  p->struct_size = sizeof(grft_medium_params);
  p->model = GRFT_MODEL_TABLE;
  p->table_csv = nullptr;
  p->zeta = grft::Li2013::kZetaGlassBeads;
  const grft::Rft3D::Parameters q;
  p->rft_density = q.bulk_density;
  p->rft_mu = q.mu_internal;
  p->rft_mu_surface = q.mu_surface;
  p->gravity = q.gravity;
  p->tension = GRFT_TENSION_CLIPPED;
  p->model_name = nullptr;
  p->finite_body_scale = 1.0;
}

grft_evaluator* grft_evaluator_from_arrays_ex(const double* vertices, size_t nv, const int* faces, size_t nf,
                                              const grft_medium_params* medium, unsigned accept) {
  return guarded([&] {
    if (!vertices || !faces) throw grft::InputError("vertices and faces must not be NULL");
    if (accept & ~static_cast<unsigned>(GRFT_ALLOW_OPEN))
      throw grft::InputError("accept: unknown bits " +
                             std::to_string(accept & ~static_cast<unsigned>(GRFT_ALLOW_OPEN)) +
                             " (expected 0 or GRFT_ALLOW_OPEN)");
    grft::TriMesh m;
    for (size_t i = 0; i < nv; ++i) m.vertices.emplace_back(vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]);
    for (size_t f = 0; f < nf; ++f) m.faces.push_back({faces[3 * f], faces[3 * f + 1], faces[3 * f + 2]});
    grft::SurfaceOptions so;
    so.allow_open = (accept & GRFT_ALLOW_OPEN) != 0;
    return new grft_evaluator(m, medium_of(medium), so);
  });
}

grft_evaluator* grft_evaluator_from_arrays(const double* vertices, size_t nv, const int* faces, size_t nf,
                                           const grft_medium_params* medium) {
  return grft_evaluator_from_arrays_ex(vertices, nv, faces, nf, medium, 0);
}

void grft_evaluator_free(grft_evaluator* ev) { delete ev; }

size_t grft_evaluator_elements(const grft_evaluator* ev) { return ev ? ev->ev.surface().size() : 0; }

int grft_evaluate(grft_evaluator* ev, const double R[9], const double p[3], const double v[3], const double w[3],
                  double surface_z, grft_wrench* out) {
  grft_options o;
  grft_options_default(&o);
  o.surface_z = surface_z;
  return grft_evaluate_ex(ev, R, p, v, w, &o, out);
}

void grft_options_default(grft_options* o) {
  if (!o) return;
  const grft::EvalOptions d;
  o->struct_size = sizeof(grft_options);
  o->surface_z = d.surface_z;
  o->use_moment_point = 0;
  o->moment_point[0] = o->moment_point[1] = o->moment_point[2] = 0.0;
  o->speed_floor = d.speed_floor;
  o->lead_ramp = d.lead_ramp;
  o->underside_weight = 0.0;  // the law's own (EvalOptions::underside_weight unset)
}

grft_evaluator* grft_evaluator_sphere(double radius, int segments, const grft_medium_params* medium) {
  return guarded([&] {
    grft::require_positive(radius, "sphere radius");
    grft::require(segments >= 4, "sphere segments must be at least 4");
    return new grft_evaluator(grft::primitives::sphere(radius, segments, segments / 2 + 1), medium_of(medium));
  });
}

grft_evaluator* grft_evaluator_box(double lx, double ly, double lz, double cell, const grft_medium_params* medium) {
  return guarded([&] { return new grft_evaluator(grft::primitives::box(lx, ly, lz, cell), medium_of(medium)); });
}

grft_evaluator* grft_evaluator_cylinder(double diameter, double length, int segments,
                                        const grft_medium_params* medium) {
  return guarded([&] {
    grft::require(segments >= 3, "cylinder segments must be at least 3");
    return new grft_evaluator(grft::primitives::cylinder(diameter, length, segments), medium_of(medium));
  });
}

grft_evaluator* grft_evaluator_extrude(const double* xz, size_t n, double length, const grft_medium_params* medium) {
  return guarded([&] {
    if (!xz) throw grft::InputError("xz must not be NULL");
    std::vector<Eigen::Vector2d> pts;
    for (size_t i = 0; i < n; ++i) pts.emplace_back(xz[2 * i], xz[2 * i + 1]);
    return new grft_evaluator(grft::primitives::extrude(grft::CrossSection::polygon(std::move(pts)), length, 64),
                              medium_of(medium));
  });
}

int grft_evaluate_ex(grft_evaluator* ev, const double R[9], const double p[3], const double v[3], const double w[3],
                     const grft_options* options, grft_wrench* out) {
  if (!ev || !R || !p || !v || !w || !out) {
    set_error("grft_evaluate: a NULL argument");
    return -1;
  }
  grft::EvalOptions o;
  if (!options_of(options, o)) {
    write_refused(p, out);
    return static_cast<int>(grft::kBadOption);
  }
  const grft::Wrench3D r = ev->ev.evaluate(pose_of(R, p), twist_of(v, w), o, ev->ws);
  write_wrench(r, out);
  return static_cast<int>(r.flags);
}

int grft_evaluate_batch(const grft_evaluator* ev, size_t n, const double* R, const double* p, const double* v,
                        const double* w, const double* surface_z, const grft_options* options, grft_wrench* out) {
  if (!ev || !R || !p || !v || !w || !out) {
    set_error("grft_evaluate_batch: a NULL argument");
    return -1;
  }
  grft::EvalOptions o;
  if (!options_of(options, o)) {
    for (size_t i = 0; i < n; ++i) write_refused(p + 3 * i, out + i);
    return 0;
  }
  try {
    std::vector<grft::Pose> X(n);
    std::vector<grft::Twist> V(n);
    std::vector<grft::Wrench3D> W(n);
    for (size_t i = 0; i < n; ++i) {
      X[i] = pose_of(R + 9 * i, p + 3 * i);
      V[i] = twist_of(v + 3 * i, w + 3 * i);
    }
    ev->ev.evaluate_batch(X.data(), V.data(), n, o, W.data(), surface_z);
    for (size_t i = 0; i < n; ++i) write_wrench(W[i], out + i);
    return 0;
  } catch (const std::exception& e) {  // out of memory for the states: nothing crosses into C
    set_error(std::string("grft_evaluate_batch: ") + e.what());
    return -1;
  }
}

int grft_jacobian(const grft_evaluator* ev, const double R[9], const double p[3], const double v[3], const double w[3],
                  const grft_options* options, double value[6], double d_position[18], double d_rotation[18],
                  double d_velocity[18], double d_omega[18]) {
  if (!ev || !R || !p || !v || !w) {
    set_error("grft_jacobian: a NULL argument");
    return -1;
  }
  try {
    g_error[0] = '\0';
    grft::EvalOptions o;
    if (!options_of(options, o)) return -1;
    const grft::PoseTwistJacobian J = ev->ev.jacobian(pose_of(R, p), twist_of(v, w), o);
    if (value)
      for (int k = 0; k < 3; ++k) value[k] = J.wrench.F[k], value[3 + k] = J.wrench.M[k];
    const auto put = [](double* d, const grft::WrenchJacobianBlock& b) {
      if (d)
        for (int r = 0; r < 6; ++r)
          for (int c = 0; c < 3; ++c) d[3 * r + c] = b(r, c);
    };
    put(d_position, J.position);
    put(d_rotation, J.rotation);
    put(d_velocity, J.velocity);
    put(d_omega, J.omega);
    return static_cast<int>(J.wrench.flags | (ev->ev.surface().open() ? grft::kOpenSurface : 0u));
  } catch (const std::exception& e) {
    set_error(e.what());
    return -1;
  }
}

const char* grft_last_error(void) { return g_error; }

}  // extern "C"
