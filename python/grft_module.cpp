// Python bindings (pybind11): tables, meshes and primitives, the 3D evaluator with single and
// batched wrenches over NumPy arrays (copied once into poses, results written into new arrays, the GIL
// released while the batch runs on all cores), and the 2D engine. docs/python.md.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>

#include "grft/grft.hpp"
#include "grft/mesh/mesh_io.hpp"

namespace py = pybind11;
using namespace grft;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

using CArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Checks a NumPy array's shape and says what was expected (Python sees a ValueError).
void require_shape(const CArray& a, std::initializer_list<py::ssize_t> shape, const char* name) {
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  std::size_t k = 0;
  std::string want = "(";
  for (py::ssize_t s : shape) {
    if (ok && s >= 0 && a.shape(static_cast<py::ssize_t>(k)) != s) ok = false;
    want += (k ? ", " : "") + (s < 0 ? std::string("n") : std::to_string(s));
    ++k;
  }
  want += shape.size() == 1 ? ",)" : ")";
  if (!ok) {
    std::string got = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) got += (i ? ", " : "") + std::to_string(a.shape(i));
    throw py::value_error(std::string(name) + ": expected an array of shape " + want + ", got " + got + ")");
  }
}

TriMesh mesh_from_arrays(const CArray& vertices, const py::array& face_array) {
  require_shape(vertices, {-1, 3}, "vertices");
  // Integer indices only: a float array would be truncated (1.7 -> 1) without a word.
  const char kind = face_array.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw py::value_error("faces: expected integer vertex indices, got an array of dtype " +
                          py::str(face_array.dtype()).cast<std::string>() +
                          " (use faces.astype(int) if they are whole)");
  const auto faces = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(face_array);
  if (faces.ndim() != 2 || faces.shape(1) != 3)
    throw py::value_error("faces: expected an integer array of shape (m, 3)");
  TriMesh m;
  const auto V = vertices.unchecked<2>();
  const auto F = faces.unchecked<2>();
  for (py::ssize_t i = 0; i < V.shape(0); ++i) m.vertices.emplace_back(V(i, 0), V(i, 1), V(i, 2));
  for (py::ssize_t i = 0; i < F.shape(0); ++i) {
    std::array<int, 3> f{};
    for (int k = 0; k < 3; ++k) {
      const long long v = F(i, k);
      if (v < 0 || v >= V.shape(0))
        throw py::value_error("faces[" + std::to_string(i) + "] refers to vertex " + std::to_string(v) +
                              "; there are " + std::to_string(V.shape(0)) + " vertices");
      f[k] = static_cast<int>(v);
    }
    m.faces.push_back(f);
  }
  return m;
}

py::array_t<double> vertices_array(const TriMesh& m) {
  py::array_t<double> a({static_cast<py::ssize_t>(m.vertices.size()), py::ssize_t(3)});
  auto A = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) A(static_cast<py::ssize_t>(i), k) = m.vertices[i][k];
  return a;
}

py::array_t<long long> faces_array(const TriMesh& m) {
  py::array_t<long long> a({static_cast<py::ssize_t>(m.faces.size()), py::ssize_t(3)});
  auto A = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < m.faces.size(); ++i)
    for (int k = 0; k < 3; ++k) A(static_cast<py::ssize_t>(i), k) = m.faces[i][k];
  return a;
}

// A str or any os.PathLike (pathlib.Path) as a file name.
std::string fspath(const py::object& path);

// The law's keywords as the front layer's ModelSpec (grft/front/model.hpp), which reads the
// name, refuses a keyword the law does not read and builds the medium: the command's rules, in
// Python's spelling. table: a PlateTable or a file (model 'table'), a GenericTable (model
// 'generic'), or None.
ModelSpec spec_of(const std::string& model, const py::object& table, std::optional<double> zeta,
                  std::optional<double> rft_density, std::optional<double> rft_mu,
                  std::optional<double> rft_mu_surface, std::optional<double> gravity,
                  const std::optional<std::string>& tension, std::optional<double> finite_body_scale = std::nullopt) {
  ModelSpec s;
  s.spelling = Spelling::keyword;
  s.model = model;
  if (py::isinstance<PlateTable>(table)) s.plate = table.cast<const PlateTable&>();
  else if (py::isinstance<GenericTable>(table)) s.generic = table.cast<const GenericTable&>();
  else if (py::isinstance<py::str>(table) || py::hasattr(table, "__fspath__")) s.table = fspath(table);
  else if (!table.is_none())
    throw py::type_error("table must be a grft.PlateTable, a grft.GenericTable, a file name or None, not " +
                         std::string(py::str(py::type::of(table).attr("__name__"))));
  s.zeta = zeta;
  s.tension = tension;
  s.rft_density = rft_density;
  s.rft_mu = rft_mu;
  s.rft_mu_surface = rft_mu_surface;
  s.gravity = gravity;
  s.finite_body_scale = finite_body_scale;
  return s;
}

// The keywords of a spec, for pickling: (model, table, zeta, rft_density, rft_mu,
// rft_mu_surface, gravity, tension, finite_body_scale), None where unset.
py::tuple spec_args(const ModelSpec& s) {
  const auto opt = [](const std::optional<double>& v) {
    return v ? py::object(py::float_(*v)) : py::object(py::none());
  };
  py::object table = s.plate ? py::cast(*s.plate) : s.generic ? py::cast(*s.generic)
                     : !s.table.empty() ? py::object(py::str(s.table)) : py::object(py::none());
  return py::make_tuple(s.model, table, opt(s.zeta), opt(s.rft_density), opt(s.rft_mu), opt(s.rft_mu_surface),
                        opt(s.gravity), s.tension ? py::object(py::str(*s.tension)) : py::object(py::none()),
                        opt(s.finite_body_scale));
}

// A pickle's medium arguments as a spec. Pickles before the front layer hold every keyword as a
// number (the law's defaults included): a value equal to the old default is read as unset, so
// the law's own; those from before the tension rule (7 arguments) had Li as published.
ModelSpec spec_of_pickle(const py::tuple& a) {
  if (a.size() < 7 || a.size() > 9) throw py::value_error("Evaluator pickle: expected 7 to 9 medium arguments");
  const auto num = [&](int i, double old_default) -> std::optional<double> {
    if (a[i].is_none()) return std::nullopt;
    const double v = a[i].cast<double>();
    return v == old_default ? std::nullopt : std::optional<double>(v);
  };
  std::optional<std::string> tension;
  if (a.size() == 7) tension = "allowed";
  else if (!a[7].is_none()) tension = a[7].cast<std::string>();
  const std::string model = a[0].cast<std::string>();
  if (tension && model != "li2013") tension.reset();
  std::optional<double> zeta = a[2].is_none() ? std::nullopt : std::optional<double>(a[2].cast<double>());
  if (model != "li2013") zeta = num(2, Li2013::kZetaGlassBeads);
  const Rft3D::Parameters d;
  const std::optional<double> finite =
      a.size() == 9 && !a[8].is_none() ? std::optional<double>(a[8].cast<double>()) : std::nullopt;
  return spec_of(model, a[1], zeta, num(3, d.bulk_density), num(4, d.mu_internal), num(5, d.mu_surface),
                 num(6, d.gravity), tension, finite);
}

// A str or any os.PathLike (pathlib.Path) as a file name.
std::string fspath(const py::object& path) { return py::str(py::module_::import("os").attr("fspath")(path)); }

// grft.Flags, an enum.IntFlag of the evaluator's status bits (made once at import).
py::object g_flags;

py::dict wrench_dict(const Wrench3D& w) {
  py::dict d;
  d["F"] = py::array_t<double>(3, w.F.data());
  d["M"] = py::array_t<double>(3, w.M.data());
  d["point"] = py::array_t<double>(3, w.point.data());
  d["flags"] = g_flags(w.flags);
  d["leading"] = w.leading;
  d["clipped"] = w.clipped;
  d["outside_model"] = w.outside_model;
  return d;
}

// f applied to a number (a float back) or to every element of an array (an array of its shape).
template <class F>
py::object elementwise(const py::object& a, F&& f) {
  if (py::isinstance<py::float_>(a) || py::isinstance<py::int_>(a)) return py::float_(f(a.cast<double>()));
  const CArray in = a.cast<CArray>();
  py::array_t<double> out(std::vector<py::ssize_t>(in.shape(), in.shape() + in.ndim()));
  const double* x = in.data();
  double* y = out.mutable_data();
  for (py::ssize_t i = 0; i < in.size(); ++i) y[i] = f(x[i]);
  return std::move(out);
}

// A held-out score as a dict.
py::dict held_out_dict(const HeldOutScore& h) {
  py::dict d;
  d["rms"] = h.rms;
  d["worst"] = h.worst;
  d["at"] = py::make_tuple(h.at.beta_deg, h.at.gamma_deg);
  d["component"] = h.component;
  d["points"] = h.points;
  d["above"] = h.above;
  return d;
}

// held_out_score under each interpolant t's grid admits, by name ("tensor", "crease").
py::dict scores_by_interpolant(const GenericTable& t, const std::vector<GenericRow>& points) {
  py::dict d;
  for (const GenericInterpolant how : admitted_interpolants(t))
    d[interpolant_name(how)] = held_out_dict(held_out_score(t.with_interpolant(how), points));
  return d;
}

// Li 2013 through the front layer (its checks of zeta and the tension rule), for the
// constructor and the pickle alike.
Li2013 li_of(double zeta, const std::string& tension) {
  ModelSpec s;
  s.spelling = Spelling::keyword;
  s.model = "li2013";
  s.zeta = zeta;
  s.tension = tension;
  return std::get<Li2013>(medium_2d(s));
}

// A table's provenance as a dict of str.
py::dict metadata_dict(const TableMetadata& m) {
  py::dict d;
  for (const auto& [k, v] : m.entries()) d[py::str(k)] = v;
  return d;
}

TableMetadata metadata_of(const py::dict& d) {
  TableMetadata m;
  for (const auto& kv : d) m.set(py::str(kv.first), py::str(kv.second));
  return m;
}

py::array_t<double> table_rows(const PlateTable& t) {
  py::array_t<double> a({static_cast<py::ssize_t>(t.rows().size()), py::ssize_t(5)});
  auto A = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < t.rows().size(); ++i) {
    const PlateRow& r = t.rows()[i];
    const double v[5] = {r.alpha_deg, r.sigma_Pa, r.tau_Pa, r.sigma_err_Pa, r.tau_err_Pa};
    for (int k = 0; k < 5; ++k) A(static_cast<py::ssize_t>(i), k) = v[k];
  }
  return a;
}

PlateTable table_from_arrays(const CArray& alpha, const CArray& sigma, const CArray& tau, const py::dict& meta,
                             const std::optional<CArray>& sigma_err, const std::optional<CArray>& tau_err) {
  if (alpha.ndim() != 1) throw py::value_error("alpha_deg: expected an array of shape (n,)");
  const py::ssize_t n = alpha.shape(0);
  require_shape(sigma, {n}, "sigma_Pa");
  require_shape(tau, {n}, "tau_Pa");
  if (sigma_err) require_shape(*sigma_err, {n}, "sigma_err_Pa");
  if (tau_err) require_shape(*tau_err, {n}, "tau_err_Pa");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<PlateRow> rows;
  for (py::ssize_t i = 0; i < n; ++i)
    rows.push_back({alpha.data()[i], sigma.data()[i], tau.data()[i], sigma_err ? sigma_err->data()[i] : nan,
                    tau_err ? tau_err->data()[i] : nan});
  return PlateTable(std::move(rows), metadata_of(meta));
}

// A Python-side evaluator: the C++ Evaluator plus the options a call needs.
class PyEvaluator {
 public:
  // What the Python constructor was given, for pickling (model, table or None, zeta, rft_density,
  // rft_mu, rft_mu_surface, gravity).
  py::tuple args;

  // The Surface checks the mesh as a body first; mesh_ keeps the faces it kept (inner shells
  // left out), for the Jacobian and pickling.
  PyEvaluator(const TriMesh& mesh, const Medium3D& medium, double lead_ramp, bool allow_open,
              std::optional<double> underside_weight)
      : ev_(std::make_shared<const Surface>(mesh, surface_options(allow_open)), medium),
        mesh_(body_faces(mesh)),
        ws_(ev_.make_workspace()),
        ramp_(lead_ramp),
        under_(underside_weight),
        allow_open_(allow_open) {
    checked_lead_ramp(lead_ramp, Spelling::keyword);
    checked_underside_weight(underside_weight, Spelling::keyword);
  }

  // The options of every call: the surface height, and the evaluator's own lead ramp and
  // underside weight.
  EvalOptions options(double surface_z) const {
    EvalOptions o;
    o.surface_z = surface_z;
    o.lead_ramp = ramp_;
    o.underside_weight = under_;
    return o;
  }

  py::dict evaluate(const CArray& R, const CArray& p, const CArray& v, const std::optional<CArray>& w, double surface_z,
                    const std::optional<CArray>& moment_point, bool per_element) {
    const auto [X, V] = state(R, p, v, w ? *w : zeros3());
    EvalOptions o = options(surface_z);
    if (moment_point) {
      require_shape(*moment_point, {3}, "moment_point");
      o.moment_point = Eigen::Map<const Vector3d>(moment_point->data());
    }
    if (!per_element) return wrench_dict(ev_.evaluate(X, V, o, ws_));
    if (!store_ws_) store_ws_ = std::make_unique<Evaluator::Workspace>(ev_.make_workspace(true));
    py::dict d = wrench_dict(ev_.evaluate(X, V, o, *store_ws_));
    const py::ssize_t n = static_cast<py::ssize_t>(store_ws_->fx().size());
    py::array_t<double> f({n, py::ssize_t(3)});
    auto A = f.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < n; ++i) {
      A(i, 0) = store_ws_->fx()[static_cast<std::size_t>(i)];
      A(i, 1) = store_ws_->fy()[static_cast<std::size_t>(i)];
      A(i, 2) = store_ws_->fz()[static_cast<std::size_t>(i)];
    }
    d["element_forces"] = f;
    return d;
  }

  // The surface with per-element forces at one state, as legacy VTK (ParaView), atomically.
  void write_vtk(const py::object& path, const CArray& R, const CArray& p, const CArray& v,
                 const std::optional<CArray>& w, double surface_z) {
    const auto [X, V] = state(R, p, v, w ? *w : zeros3());
    EvalOptions o = options(surface_z);
    if (!store_ws_) store_ws_ = std::make_unique<Evaluator::Workspace>(ev_.make_workspace(true));
    ev_.evaluate(X, V, o, *store_ws_);
    grft::write_vtk(fspath(path), ev_, X, *store_ws_, surface_z);
  }

  static CArray zeros3() { return CArray(3, std::array<double, 3>{0, 0, 0}.data()); }

  std::string repr() const {
    const char* law = std::visit(
        [](const auto& l) {
          using L = std::decay_t<decltype(l)>;
          return std::is_same_v<L, PlateTable3D> ? "plate table"
                 : std::is_same_v<L, Li3D>       ? "Li 2013"
                 : std::is_same_v<L, Generic3D>  ? "generic table"
                                                 : "3D-RFT";
        },
        ev_.medium());
    return "<grft.Evaluator: " + std::to_string(ev_.surface().size()) + " elements, " + law +
           (ramp_ > 0.0 ? ", lead_ramp " + std::to_string(ramp_) : std::string()) +
           (under_
                ? ", underside_weight " + std::to_string(*under_)
                : (default_underside_weight(ev_.medium()) != 1.0
                       ? ", underside_weight " + std::to_string(default_underside_weight(ev_.medium())) + " (the law's)"
                       : std::string())) +
           ">";
  }

  // Value and derivatives, the evaluator's own (Evaluator::jacobian: evaluate()'s arithmetic):
  // 6 x 3 blocks with rows (Fx, Fy, Fz, Mx, My, Mz), and 6 x 3n_vertices when vertices is true.
  py::dict jacobian(const CArray& R, const CArray& p, const CArray& v, const CArray& w, double surface_z,
                    bool vertices, const std::optional<CArray>& moment_point) {
    const auto [X, V] = state(R, p, v, w);
    EvalOptions o = options(surface_z);
    if (moment_point) {
      require_shape(*moment_point, {3}, "moment_point");
      o.moment_point = Eigen::Map<const Vector3d>(moment_point->data());
    }
    WrenchJacobian3D J;
    {
      py::gil_scoped_release free;
      if (vertices) J.vertices.resize(6, 3 * static_cast<Eigen::Index>(ev_.surface().mesh_vertices()));
      const PoseTwistJacobian P = vertices ? ev_.jacobian(X, V, o, J.vertices) : ev_.jacobian(X, V, o);
      J.wrench = P.wrench;
      J.position = P.position;
      J.rotation = P.rotation;
      J.velocity = P.velocity;
      J.omega = P.omega;
    }
    if (ev_.surface().open()) J.wrench.flags |= kOpenSurface;
    py::dict d = wrench_dict(J.wrench);
    const auto block = [](const auto& b) {
      py::array_t<double> a({b.rows(), b.cols()});
      auto A = a.template mutable_unchecked<2>();
      for (Eigen::Index r = 0; r < b.rows(); ++r)
        for (Eigen::Index c = 0; c < b.cols(); ++c) A(r, c) = b(r, c);
      return a;
    };
    d["position"] = block(J.position);
    d["rotation"] = block(J.rotation);
    d["velocity"] = block(J.velocity);
    d["omega"] = block(J.omega);
    if (vertices) d["vertices"] = block(J.vertices);
    return d;
  }

  static std::pair<Pose, Twist> state(const CArray& R, const CArray& p, const CArray& v, const CArray& w) {
    require_shape(R, {3, 3}, "R");
    require_shape(p, {3}, "p");
    require_shape(v, {3}, "v");
    require_shape(w, {3}, "omega");
    Pose X;
    X.R_WB = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data());
    X.p_WB = Eigen::Map<const Vector3d>(p.data());
    Twist V;
    V.v_WB = Eigen::Map<const Vector3d>(v.data());
    V.w_WB = Eigen::Map<const Vector3d>(w.data());
    return {X, V};
  }

  // n states: R (n, 3, 3), p, v, omega (n, 3) (C-contiguous doubles; anything else is
  // converted once by NumPy), copied into poses and twists for Evaluator::evaluate_batch, which
  // runs with the GIL released; F, M (n, 3) and flags (n,) are new arrays.
  py::tuple evaluate_batch(const CArray& R, const CArray& p, const CArray& v, const std::optional<CArray>& omega,
                           const CArray& surface_z, const std::optional<CArray>& moment_point) {
    if (R.ndim() != 3) throw py::value_error("R: expected an array of shape (n, 3, 3)");
    const py::ssize_t n = R.shape(0);
    require_shape(R, {n, 3, 3}, "R");
    require_shape(p, {n, 3}, "p");
    require_shape(v, {n, 3}, "v");
    CArray w = omega ? *omega : CArray(std::vector<py::ssize_t>{n, 3});
    if (!omega) std::fill(w.mutable_data(), w.mutable_data() + 3 * n, 0.0);
    require_shape(w, {n, 3}, "omega");
    // surface_z: one height for every state, or one per state.
    const bool per_state = surface_z.ndim() == 1;
    if (per_state) require_shape(surface_z, {n}, "surface_z");
    else if (surface_z.ndim() != 0) throw py::value_error("surface_z: expected a number or an array of shape (n,)");
    const double* zd = surface_z.data();
    py::array_t<double> F({n, py::ssize_t(3)}), M({n, py::ssize_t(3)});
    py::array_t<std::uint32_t> flags(n);
    const double *Rd = R.data(), *pd = p.data(), *vd = v.data(), *wd = w.data();
    std::vector<Pose> X(static_cast<std::size_t>(n));
    std::vector<Twist> V(static_cast<std::size_t>(n));
    std::vector<Wrench3D> out(static_cast<std::size_t>(n));
    for (py::ssize_t i = 0; i < n; ++i) {
      X[i].R_WB = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(Rd + 9 * i);
      X[i].p_WB = Eigen::Map<const Vector3d>(pd + 3 * i);
      V[i].v_WB = Eigen::Map<const Vector3d>(vd + 3 * i);
      V[i].w_WB = Eigen::Map<const Vector3d>(wd + 3 * i);
    }
    EvalOptions o = options(per_state ? 0.0 : zd[0]);
    {
      py::gil_scoped_release release;
      ev_.evaluate_batch(X.data(), V.data(), X.size(), o, out.data(), per_state ? zd : nullptr);
    }
    // moment_point: one world point (3,) for every state, or one per state (n, 3).
    if (moment_point) {
      const bool each = moment_point->ndim() == 2;
      if (each) require_shape(*moment_point, {n, 3}, "moment_point");
      else require_shape(*moment_point, {3}, "moment_point");
      const double* q = moment_point->data();
      for (py::ssize_t i = 0; i < n; ++i) out[i] = out[i].about(Eigen::Map<const Vector3d>(q + (each ? 3 * i : 0)));
    }
    double *Fd = F.mutable_data(), *Md = M.mutable_data();
    std::uint32_t* fl = flags.mutable_data();
    for (py::ssize_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        Fd[3 * i + k] = out[i].F[k];
        Md[3 * i + k] = out[i].M[k];
      }
      fl[i] = out[i].flags;
    }
    return py::make_tuple(F, M, flags);
  }

  std::size_t elements() const { return ev_.surface().size(); }
  const TriMesh& mesh() const { return mesh_; }
  double ramp() const { return ramp_; }
  std::optional<double> underside() const { return under_; }
  bool allow_open() const { return allow_open_; }

 private:
  static SurfaceOptions surface_options(bool allow_open) {
    SurfaceOptions so;
    so.allow_open = allow_open;
    return so;
  }
  Evaluator ev_;
  TriMesh mesh_;
  Evaluator::Workspace ws_;
  std::unique_ptr<Evaluator::Workspace> store_ws_;  // made on the first per_element call
  double ramp_;   // EvalOptions::lead_ramp of every call
  std::optional<double> under_;  // EvalOptions::underside_weight of every call (unset: the law's)
  bool allow_open_ = false;
};

}  // namespace

PYBIND11_MODULE(grft, m) {
  m.doc() = "grft: granular resistive force theory (drag and lift in dry granular media)";
  m.attr("__version__") = GRFT_VERSION;
  {
    py::list members;
    const std::pair<const char*, std::uint32_t> bits[] = {
        {"OK", kEvalOk}, {"NONFINITE_INPUT", kNonFiniteInput}, {"OUTSIDE_MODEL", kOutsideModel},
        {"SPEED_BELOW_FLOOR", kSpeedBelowFloor}, {"BAD_ROTATION", kBadRotation}, {"OVERFLOW", kOverflow},
        {"BAD_OPTION", kBadOption}, {"OPEN_SURFACE", kOpenSurface}};
    for (const auto& [name, bit] : bits) members.append(py::make_tuple(name, bit));
    g_flags = py::module_::import("enum").attr("IntFlag")("Flags", members, py::arg("module") = "grft");
    g_flags.attr("__doc__") =
        "Status bits of an evaluation (grft::EvalFlags). NONFINITE_INPUT, BAD_ROTATION, BAD_OPTION, OVERFLOW: the "
        "wrench is zero. OUTSIDE_MODEL: the plate table saw elements moving more than 0.57 deg out of the "
        "horizontal; they feel nothing (a body pressed down gets zero). SPEED_BELOW_FLOOR: elements at rest felt "
        "nothing. OPEN_SURFACE: the body has holes (accepted with allow_open=True); its faces as oriented.";
    m.attr("Flags") = g_flags;
    // Keep the enum alive past the interpreter's clean-up of the module's globals.
    py::module_::import("atexit").attr("register")(py::cpp_function([] { g_flags = py::object(); }));
  }
  m.def("data_path", [](const py::object& rel) {
        const std::string r = fspath(rel), found = find_data_file(r);
        if (found != r || std::ifstream(found).good()) return found;
        std::string where;
        for (const auto& d : data_search_path()) where += (where.empty() ? "" : ", ") + d;
        throw py::value_error("data_path: no '" + r + "' in " + where);
      }, py::arg("relative"),
      "The path of a file of grft's data folder (e.g. 'tables/dem_glass_ding2011.csv'), as the command finds it: "
      "$GRFT_DATA_DIR, share/grft beside the installed module (so a moved prefix works), the configured prefix, "
      "the source tree's data/, the first that has it");

  // pybind11 tries translators last-registered first: the base class goes first.
  py::register_exception<Error>(m, "Error", PyExc_RuntimeError);
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<DomainError>(m, "DomainError", PyExc_ValueError);
  py::register_exception<NumericalError>(m, "NumericalError", PyExc_ArithmeticError);

  py::class_<PlateTable>(m, "PlateTable", "Plate stresses sigma(alpha), tau(alpha) at a reference depth")
      .def_static(
          "read_csv", [](const py::object& path) { return PlateTable::read_csv(fspath(path)); }, py::arg("path"),
          "Read a plate table CSV (str or path-like); docs/model.md has the format")
      .def("__repr__",
           [](const PlateTable& t) {
             return "<grft.PlateTable: " + std::to_string(t.rows().size()) + " rows, depth " +
                    std::to_string(t.depth()) + " m, source " + t.metadata().get("source") + ">";
           })
      .def_static(
          "wedge", [] { return WedgeModel().to_table(1.0); },
          "The paper's wedge model (default parameters) tabulated every degree")
      .def_static("from_arrays", &table_from_arrays, py::arg("alpha_deg"), py::arg("sigma_Pa"), py::arg("tau_Pa"),
                  py::arg("metadata"), py::arg("sigma_err_Pa") = py::none(), py::arg("tau_err_Pa") = py::none(),
                  "A table from arrays: alpha (deg, 0 to 180), sigma and tau (Pa) at the reference depth, and a "
                  "metadata dict of str (depth_m and source required; docs/model.md); optional standard errors")
      .def_property_readonly("depth", &PlateTable::depth, "reference depth d (m)")
      .def_property_readonly("rows", &table_rows,
                             "(n, 5) array: alpha_deg, sigma_Pa, tau_Pa, sigma_err_Pa, tau_err_Pa (NaN: none)")
      .def_property_readonly(
          "metadata", [](const PlateTable& t) { return metadata_dict(t.metadata()); },
          "the provenance, key to value (str)")
      .def(
          "sigma",
          [](const PlateTable& t, const py::object& a) { return elementwise(a, [&](double x) { return t.sigma(x); }); },
          py::arg("alpha_rad"), "normal stress (Pa) at the reference depth; alpha (rad), a number or an array")
      .def(
          "tau",
          [](const PlateTable& t, const py::object& a) { return elementwise(a, [&](double x) { return t.tau(x); }); },
          py::arg("alpha_rad"), "tangential stress (Pa) at the reference depth; alpha (rad), a number or an array")
      .def("resampled", &resampled, py::arg("step_deg"),
           "The table's interpolant sampled every step_deg degrees over [0, 180] (grft table convert)")
      .def(
          "write_csv", [](const PlateTable& t, const py::object& path) { t.write_csv(fspath(path)); }, py::arg("path"),
          "Write the table as CSV (atomically)")
      .def(py::pickle([](const PlateTable& t) { return py::make_tuple(table_rows(t), metadata_dict(t.metadata())); },
                      [](const py::tuple& st) {
                        const auto rows = st[0].cast<CArray>();
                        require_shape(rows, {-1, 5}, "PlateTable pickle rows");
                        const auto R = rows.unchecked<2>();
                        std::vector<PlateRow> v;
                        for (py::ssize_t i = 0; i < R.shape(0); ++i)
                          v.push_back({R(i, 0), R(i, 1), R(i, 2), R(i, 3), R(i, 4)});
                        return PlateTable(std::move(v), metadata_of(st[1].cast<py::dict>()));
                      }));

  py::class_<GenericTable>(m, "GenericTable",
                           "Generic plate stresses alpha_x, alpha_z(beta, gamma) for any direction of motion (N/m^3, "
                           "Li 2013's frame; grft dem generic-sweep makes them); Evaluator(model='generic', table=...)")
      .def_static(
          "read_csv",
          [](const py::object& path, bool leading) {
            return GenericTable::read_csv(fspath(path), leading ? GenericFace::leading : GenericFace::whole);
          },
          py::arg("path"), py::arg("leading") = false,
          "Read a generic table CSV (str or path-like; docs/model.md section 6): its whole-plate columns, or "
          "with leading=True its leading-face columns")
      .def_static(
          "li2013", [](double zeta, double step_deg) { return GenericTable::from_li2013(Li2013(zeta), step_deg); },
          py::arg("zeta") = Li2013::kZetaGlassBeads, py::arg("step_deg") = 15.0,
          "Li 2013's fit sampled every step_deg degrees (a divisor of 90)")
      .def("__repr__",
           [](const GenericTable& t) {
             return "<grft.GenericTable: " + std::to_string(t.betas_deg().size()) + " x " +
                    std::to_string(t.gammas_deg().size()) + " nodes, source " + t.metadata().get("source") + ">";
           })
      .def(
          "alpha",
          [](const GenericTable& t, const py::object& beta, const py::object& gamma) -> py::tuple {
            const bool scalar = (py::isinstance<py::float_>(beta) || py::isinstance<py::int_>(beta)) &&
                                (py::isinstance<py::float_>(gamma) || py::isinstance<py::int_>(gamma));
            if (scalar) {
              const auto a = t.alpha(beta.cast<double>(), gamma.cast<double>());
              return py::make_tuple(a[0], a[1]);
            }
            // Arrays broadcast against each other, as numpy does.
            const py::module_ np = py::module_::import("numpy");
            const py::tuple bg =
                np.attr("broadcast_arrays")(np.attr("asarray")(beta, "float64"), np.attr("asarray")(gamma, "float64"));
            const CArray b = np.attr("ascontiguousarray")(bg[0]).cast<CArray>();
            const CArray g = np.attr("ascontiguousarray")(bg[1]).cast<CArray>();
            const std::vector<py::ssize_t> shape(b.shape(), b.shape() + b.ndim());
            py::array_t<double> ax(shape), az(shape);
            for (py::ssize_t i = 0; i < b.size(); ++i) {
              const auto a = t.alpha(b.data()[i], g.data()[i]);
              ax.mutable_data()[i] = a[0];
              az.mutable_data()[i] = a[1];
            }
            return py::make_tuple(ax, az);
          },
          py::arg("beta_rad"), py::arg("gamma_rad"),
          "(alpha_x, alpha_z) in N/m^3 at attack angle beta and direction gamma (rad, any: folded into the "
          "domain); numbers, or arrays that broadcast (then two arrays of their shape)")
      .def_property_readonly(
          "metadata", [](const GenericTable& t) { return metadata_dict(t.metadata()); },
          "the provenance, key to value (str)")
      .def(
          "coarsen_check",
          [](const GenericTable& t, int every) {
            require(t.has_errors(), "coarsen_check: the table has no error columns");
            const Coarsened c = coarsened(t, every);
            return scores_by_interpolant(c.coarse, c.dropped);
          },
          py::arg("every"),
          "The table kept at every every-th node in beta and gamma, scored on the independent nodes it drops: for each "
          "interpolant the coarse grid admits, a dict of |error| / (standard error): rms, worst, at (beta, gamma deg), "
          "component, points, above (components beyond 1). grft table coarsen-check --every")
      .def(
          "held_out",
          [](const GenericTable& t, const py::object& path) {
            const std::string f = fspath(path);
            return scores_by_interpolant(t, points_off_grid(t, read_generic_points(find_data_file(f)), f));
          },
          py::arg("points_csv"),
          "The table at another file's measured points that are not its nodes (a table or a probes CSV), scored as "
          "coarsen_check does. grft table coarsen-check --every 1 --against")
      .def(
          "write_csv", [](const GenericTable& t, const py::object& path) { t.write_csv(fspath(path)); },
          py::arg("path"), "Write the table as CSV (atomically)")
      .def(py::pickle([](const GenericTable& t) { return py::make_tuple(t.to_csv()); },
                      [](const py::tuple& st) {
                        if (st.size() != 1) throw py::value_error("GenericTable pickle: expected (csv text,)");
                        return GenericTable::parse_csv(st[0].cast<std::string>(), "<pickle>");
                      }));

  py::class_<Li2013>(m, "Li2013", "Li, Zhang & Goldman 2013: any motion in the vertical plane")
      .def(py::init(&li_of),
           py::arg("zeta") = Li2013::kZetaGlassBeads, py::arg("tension") = "clipped",
           "zeta: the medium's scale (N/m^3); tension: 'clipped' (default) or 'allowed' (as published)")
      .def_property_readonly("zeta", &Li2013::zeta, "N/m^3")
      .def_property_readonly("tension", [](const Li2013& l) {
        return tension_name(l.tension());
      })
      .def(py::pickle(
          [](const Li2013& l) {
            return py::make_tuple(l.zeta(), tension_name(l.tension()));
          },
          [](const py::tuple& t) {
            if (t.size() != 2) throw py::value_error("Li2013 pickle: expected (zeta, tension)");
            return li_of(t[0].cast<double>(), t[1].cast<std::string>());
          }))
      .def("__repr__", [](const Li2013& l) { return "<grft.Li2013: zeta " + std::to_string(l.zeta()) + " N/m^3>"; })
      .def("to_table", &Li2013::to_table, py::arg("depth_m"), py::arg("step_deg") = 1.0,
           "The plate table of horizontal motion at depth d (m), every step_deg degrees");

  py::class_<TriMesh>(m, "TriMesh", "Triangle mesh (outward, counter-clockwise faces)")
      .def(py::init(&mesh_from_arrays), py::arg("vertices"), py::arg("faces"))
      .def_property_readonly("vertices", &vertices_array)
      .def_property_readonly("faces", &faces_array)
      .def("write_stl", [](const TriMesh& t, const py::object& path) { write_stl(t, fspath(path)); }, py::arg("path"),
           "Write as binary STL (atomically; str or path-like)")
      .def("__repr__", [](const TriMesh& t) {
        return "<grft.TriMesh: " + std::to_string(t.vertices.size()) + " vertices, " + std::to_string(t.faces.size()) +
               " faces>";
      })
      .def(py::pickle([](const TriMesh& t) { return py::make_tuple(vertices_array(t), faces_array(t)); },
                      [](const py::tuple& st) {
                        return mesh_from_arrays(st[0].cast<CArray>(), st[1].cast<py::array>());
                      }))
      .def("area", &TriMesh::area, "surface area (m^2)")
      .def("volume", &TriMesh::volume, "enclosed volume (m^3; positive when the faces point outward)");

  py::module_ prim = m.def_submodule("primitives", "3D primitives (body frame: x forward, y along rods, z up)");
  prim.def("sphere", [](double r, int seg) { return primitives::sphere(r, seg, seg / 2 + 1); }, py::arg("radius"),
           py::arg("segments") = 64, "UV sphere of radius r (m) at the origin, segments around");
  prim.def("box", &primitives::box, py::arg("lx"), py::arg("ly"), py::arg("lz"), py::arg("cell"),
           "Box lx x ly x lz (m) centred at the origin, faces cut into cells of about `cell` (m)");
  prim.def("cylinder", [](double d, double l, int seg) { return primitives::cylinder(d, l, seg); },
           py::arg("diameter"), py::arg("length"), py::arg("segments") = 64,
           "Rod of diameter d and length l (m) along y, centred, with end caps");
  prim.def(
      "half_cylinder", [](double d, double l, int seg, bool up) { return primitives::half_cylinder(d, l, seg, up); },
      py::arg("diameter"), py::arg("length"), py::arg("segments") = 64, py::arg("curved_side_up") = true,
      "Half rod (the paper's half cylinder) of diameter d and length l (m) along y");
  prim.def(
      "cone", [](double r, double h, int seg) { return primitives::cone(r, h, seg); }, py::arg("radius"),
      py::arg("height"), py::arg("segments") = 64,
      "Cone, axis along z, apex up, base cap down, centred on its mid-height (m)");
  prim.def(
      "ellipsoid",
      [](double a, double b, double c, int seg) { return primitives::ellipsoid(a, b, c, seg, seg / 2 + 1); },
      py::arg("a"), py::arg("b"), py::arg("c"), py::arg("segments") = 64, "Ellipsoid with semi-axes a, b, c (m)");
  prim.def("plate", &primitives::plate, py::arg("width"), py::arg("length"), py::arg("thickness"),
           py::arg("alpha_rad"), py::arg("cell"), "Plate at tangent angle alpha from +x (m, rad)");
  prim.def("extrude", [](const CArray& xz, double length, int segments) {
        require_shape(xz, {-1, 2}, "xz");
        std::vector<Eigen::Vector2d> pts;
        const auto A = xz.unchecked<2>();
        for (py::ssize_t i = 0; i < A.shape(0); ++i) pts.emplace_back(A(i, 0), A(i, 1));
        return primitives::extrude(CrossSection::polygon(std::move(pts)), length, segments);
      }, py::arg("xz"), py::arg("length"), py::arg("segments") = 64,
      "A simple polygon in the x-z plane, xz (n, 2) in m, extruded along y over length (m), centred");

  m.def("load_mesh", [](const py::object& path, double scale) {
        mesh::MeshLoadOptions o;
        o.scale = scale;
        return mesh::load_mesh(fspath(path), o);
      }, py::arg("path"), py::arg("scale") = 1.0, "Read and check an STL, OBJ, OFF or PLY file (CGAL repair)");

  py::class_<PyEvaluator>(
      m, "Evaluator",
      "The 3D hot path, built once for a body and a medium. The mesh is checked as a body (closed, consistently and "
      "outward wound, finite; inner shells and cavities left out): a ValueError says what is wrong and where. "
      "allow_open=True accepts holes and flags every result OPEN_SURFACE")
      .def(py::init([](const TriMesh& mesh, const std::string& model, const py::object& table,
                       std::optional<double> zeta, std::optional<double> rft_density, std::optional<double> rft_mu,
                       std::optional<double> rft_mu_surface, std::optional<double> gravity, double lead_ramp,
                       bool allow_open, const std::optional<std::string>& tension,
                       std::optional<double> underside_weight, std::optional<double> finite_body_scale) {
             const ModelSpec spec =
                 spec_of(model, table, zeta, rft_density, rft_mu, rft_mu_surface, gravity, tension, finite_body_scale);
             auto e = std::make_unique<PyEvaluator>(mesh, medium_3d(spec), lead_ramp, allow_open, underside_weight);
             e->args = spec_args(spec);
             return e;
           }),
           py::arg("mesh"), py::arg("model") = "table", py::arg("table") = py::none(), py::arg("zeta") = py::none(),
           py::arg("rft_density") = py::none(), py::arg("rft_mu") = py::none(), py::arg("rft_mu_surface") = py::none(),
           py::arg("gravity") = py::none(), py::arg("lead_ramp") = 0.0, py::arg("allow_open") = false,
           py::arg("tension") = py::none(), py::arg("underside_weight") = py::none(),
           py::arg("finite_body_scale") = py::none(),
           "model: the command's names (wedge, table, li2013, rft3d, generic:FILE, generic-leading:FILE, a table "
           "FILE.csv, a shipped one by its name under data/; 'generic' with table=GenericTable). Keywords the law "
           "does not read are refused (ValueError naming the law); None: the law's own (zeta 0.33e6 N/m^3, "
           "rft_density 1530 kg/m^3, rft_mu 0.36, rft_mu_surface 0.27, gravity 9.81 m/s^2, tension 'clipped'). "
           "finite_body_scale: the stresses times this "
           "factor (every law but rft3d), a finite-body correction of laws measured in the plane-strain slab "
           "(docs/model_error.md); None: none")
      .def_property_readonly("elements", &PyEvaluator::elements)
      .def("evaluate", &PyEvaluator::evaluate, py::arg("R"), py::arg("p"), py::arg("v"), py::arg("omega") = py::none(),
           py::arg("surface_z") = 0.0, py::arg("moment_point") = py::none(), py::arg("per_element") = false,
           "Wrench on the body for one state. R (3, 3) body to world; p (3,) body origin (m); v (3,) its "
           "velocity (m/s); omega (3,) angular velocity (rad/s, default 0); surface_z the free surface's height "
           "(m); moment_point (3,) the world point of the torque (m, default p). Returns a dict: F (N), M (N m) "
           "about point, flags (grft.Flags), leading, clipped, outside_model (element counts), and with "
           "per_element=True element_forces (n, 3) in N, by input face index.")
      .def("__repr__", &PyEvaluator::repr)
      .def("write_vtk", &PyEvaluator::write_vtk, py::arg("path"), py::arg("R"), py::arg("p"), py::arg("v"),
           py::arg("omega") = py::none(), py::arg("surface_z") = 0.0,
           "Write the surface at this state with per-element forces (N), stresses (Pa), normals and depths (m) as "
           "legacy VTK for ParaView (str or path-like), atomically")
      .def(py::pickle(
          [](const PyEvaluator& e) {
            return py::make_tuple(e.mesh(), e.args, e.ramp(), e.allow_open(), e.underside());
          },
          [](const py::tuple& t) {
            if (t.size() < 3 || t.size() > 5)
              throw py::value_error(
                  "Evaluator pickle: expected (mesh, medium args, lead_ramp[, allow_open[, underside_weight]])");
            const py::tuple a = t[1].cast<py::tuple>();
            auto e = std::make_unique<PyEvaluator>(
                t[0].cast<TriMesh>(),
                medium_3d(spec_of_pickle(a)),
                t[2].cast<double>(), t.size() >= 4 && t[3].cast<bool>(),
                // Pickles from before the underside weight had the plain sum.
                t.size() == 5 ? t[4].cast<std::optional<double>>() : std::optional<double>(1.0));
            e->args = spec_args(spec_of_pickle(a));
            return e;
          }))
      .def("jacobian", &PyEvaluator::jacobian, py::arg("R"), py::arg("p"), py::arg("v"),
           py::arg("omega") = CArray(3, std::array<double, 3>{0, 0, 0}.data()), py::arg("surface_z") = 0.0,
           py::arg("vertices") = true, py::arg("moment_point") = py::none(),
           "Wrench and its derivatives (dict adds position, rotation, velocity, omega: 6 x 3, rows Fx..Mz; "
           "vertices: 6 x 3n): the derivatives of evaluate() itself (its laws on their tables, its clip; "
           "Evaluator::jacobian). Rotation: R -> exp([theta]x) R with p fixed, theta about world-frame axes through "
           "the body origin. moment_point (3,): the fixed world point of M and its derivatives (default p, which moves "
           "with the body).")
      .def("evaluate_batch", &PyEvaluator::evaluate_batch, py::arg("R"), py::arg("p"), py::arg("v"),
           py::arg("omega") = py::none(), py::arg("surface_z") = 0.0, py::arg("moment_point") = py::none(),
           "(F (n, 3) N, M (n, 3) N m about each p (or moment_point: (3,) one world point, (n, 3) one per state), "
           "flags (n,) uint32 of grft.Flags bits) for n states: R (n, 3, "
           "3), p, v, omega (n, 3; omega default 0), surface_z a number or (n,) heights (m). On all cores, GIL "
           "released");

  py::class_<CrossSection>(m, "Section",
                           "A long intruder's exact cross-section in the x-z plane (m), reference point at "
                           "its bounding-box centre")
      .def_static("cylinder", &CrossSection::cylinder, py::arg("diameter"), "circle of diameter d (m)")
      .def_static("square", &CrossSection::square, py::arg("side"), "square of the given side (m), faces along x and z")
      .def_static("half_cylinder", &CrossSection::half_cylinder, py::arg("diameter"), py::arg("curved_side_up") = true,
                  "half disc of diameter d (m)")
      .def_static("plate", &CrossSection::plate, py::arg("width"), py::arg("thickness"), py::arg("alpha_rad"),
                  "A flat plate of width w in the plane of motion and thickness (0: a slit) at tangent angle alpha")
      .def_static("ellipse", &CrossSection::ellipse, py::arg("width"), py::arg("height"),
                  "ellipse of extent width along x and height along z (m)")
      .def_static(
          "polygon",
          [](const CArray& xz) {
            require_shape(xz, {-1, 2}, "xz");
            std::vector<Eigen::Vector2d> pts;
            const auto A = xz.unchecked<2>();
            for (py::ssize_t i = 0; i < A.shape(0); ++i) pts.emplace_back(A(i, 0), A(i, 1));
            return CrossSection::polygon(std::move(pts));
          },
          py::arg("xz"), "A simple polygon from an (n, 2) array of x, z vertices (m)")
      .def(py::pickle(
          [](const CrossSection& c) {
            py::list pieces;
            for (const Piece& p : c.pieces()) {
              if (const auto* g = std::get_if<Segment>(&p))
                pieces.append(py::make_tuple("segment", g->a.x(), g->a.y(), g->b.x(), g->b.y()));
              else {
                const auto& e = std::get<EllipticArc>(p);
                pieces.append(py::make_tuple("arc", e.centre.x(), e.centre.y(), e.rx, e.rz, e.t0, e.t1));
              }
            }
            return py::make_tuple(c.name(), pieces);
          },
          [](const py::tuple& t) {
            if (t.size() != 2) throw py::value_error("Section pickle: expected (name, pieces)");
            std::vector<Piece> pieces;
            for (const auto& item : t[1].cast<py::list>()) {
              const py::tuple q = item.cast<py::tuple>();
              const std::string kind = q[0].cast<std::string>();
              const auto d = [&](int i) { return q[i].cast<double>(); };
              if (kind == "segment" && q.size() == 5)
                pieces.emplace_back(Segment{{d(1), d(2)}, {d(3), d(4)}});
              else if (kind == "arc" && q.size() == 7)
                pieces.emplace_back(EllipticArc{{d(1), d(2)}, d(3), d(4), d(5), d(6)});
              else
                throw py::value_error(
                    "Section pickle: a piece is ('segment', ax, az, bx, bz) or ('arc', cx, cz, rx, rz, t0, t1)");
            }
            return CrossSection::from_pieces(t[0].cast<std::string>(), std::move(pieces));
          }))
      .def_property_readonly("name", &CrossSection::name)
      .def_property_readonly("area", &CrossSection::area, "m^2")
      .def("__repr__", [](const CrossSection& c) {
        return "<grft.Section " + c.name() + ": area " + std::to_string(c.area()) + " m^2>";
      });

  m.def(
      "integrate_2d",
      [](const CrossSection& cs, const py::object& depth, double length, const std::string& model,
         const py::object& table, std::optional<double> zeta, double pitch, int resolution, double surface_z,
         const std::optional<std::string>& tension, const std::optional<CArray>& velocity, double omega,
         const std::optional<CArray>& moment_point, std::optional<double> underside_weight, bool per_edge,
         std::optional<double> rft_density, std::optional<double> rft_mu, std::optional<double> rft_mu_surface,
         std::optional<double> gravity, std::optional<double> finite_body_scale) -> py::tuple {
        if (resolution < 3) throw py::value_error("resolution: expected at least 3 segments per turn");
        // The medium keywords of Evaluator too, so a keyword the law does not read gets the
        // same refusal in 2D as in 3D (rft3d's own are refused here with every 2D law).
        const Medium2D med =
            medium_2d(spec_of(model, table, zeta, rft_density, rft_mu, rft_mu_surface, gravity, tension,
                              finite_body_scale));
        Options2D opt;
        opt.underside_weight = checked_underside_weight(underside_weight, Spelling::keyword);
        if (velocity) {
          require_shape(*velocity, {2}, "velocity (vx, vz)");
          opt.velocity = Eigen::Vector2d(velocity->data()[0], velocity->data()[1]);
        }
        opt.omega = omega;
        if (moment_point) {
          require_shape(*moment_point, {2}, "moment_point (x, z)");
          opt.moment_point = Eigen::Vector2d(moment_point->data()[0], moment_point->data()[1]);
        }
        Polygon2 poly = cs.discretise(resolution);
        const double c = std::cos(pitch), sn = std::sin(pitch);
        for (auto& q : poly.vertices) q = Eigen::Vector2d(c * q.x() - sn * q.y(), sn * q.x() + c * q.y());
        const bool scalar = py::isinstance<py::float_>(depth) || py::isinstance<py::int_>(depth);
        if (per_edge && !scalar) throw py::value_error("per_edge=True takes one depth (a number), not an array");
        std::vector<EdgeForce> edges;
        const auto one = [&](double d) {
          return integrate(med, poly, Placement2D{d, length, surface_z}, opt, per_edge ? &edges : nullptr);
        };
        if (scalar) {
          const Wrench2D w = one(depth.cast<double>());
          if (!per_edge) return py::make_tuple(w.Fx, w.Fz, w.My);
          const auto n = static_cast<py::ssize_t>(edges.size());
          py::array_t<double> a({n, py::ssize_t(2)}), b({n, py::ssize_t(2)}), alpha(n), sub(n), fx(n), fz(n), my(n);
          py::array_t<bool> lead(n);
          for (py::ssize_t i = 0; i < n; ++i) {
            const EdgeForce& e = edges[static_cast<std::size_t>(i)];
            for (int k = 0; k < 2; ++k) {
              a.mutable_at(i, k) = e.a[k];
              b.mutable_at(i, k) = e.b[k];
            }
            lead.mutable_at(i) = e.leading;
            alpha.mutable_at(i) = e.alpha;
            sub.mutable_at(i) = e.submerged;
            fx.mutable_at(i) = e.Fx;
            fz.mutable_at(i) = e.Fz;
            my.mutable_at(i) = e.My;
          }
          py::dict d;
          d["a"] = a, d["b"] = b, d["leading"] = lead, d["alpha"] = alpha, d["submerged"] = sub;
          d["Fx"] = fx, d["Fz"] = fz, d["My"] = my;
          return py::make_tuple(w.Fx, w.Fz, w.My, d);
        }
        const CArray d = depth.cast<CArray>();
        const std::vector<py::ssize_t> shape(d.shape(), d.shape() + d.ndim());
        py::array_t<double> fx(shape), fz(shape), my(shape);
        for (py::ssize_t i = 0; i < d.size(); ++i) {
          const Wrench2D w = one(d.data()[i]);
          fx.mutable_data()[i] = w.Fx;
          fz.mutable_data()[i] = w.Fz;
          my.mutable_data()[i] = w.My;
        }
        return py::make_tuple(fx, fz, my);
      },
      py::arg("section"), py::arg("depth"), py::arg("length"), py::arg("model") = "wedge",
      py::arg("table") = py::none(), py::arg("zeta") = py::none(), py::arg("pitch_rad") = 0.0,
      py::arg("resolution") = 256, py::arg("surface_z") = 0.0, py::arg("tension") = py::none(),
      py::arg("velocity") = py::none(), py::arg("omega") = 0.0, py::arg("moment_point") = py::none(),
      py::arg("underside_weight") = py::none(), py::arg("per_edge") = false, py::arg("rft_density") = py::none(),
      py::arg("rft_mu") = py::none(), py::arg("rft_mu_surface") = py::none(), py::arg("gravity") = py::none(),
      py::arg("finite_body_scale") = py::none(),
      "(Fx, Fz, My) in N and N m on a long intruder: the section's reference point depth (m) below the surface "
      "at surface_z, a number or an array (then arrays of its shape), extrusion length (m), turned by pitch_rad "
      "counter-clockwise in x-z about the reference point. model and its keywords as grft.Evaluator and the "
      "command (wedge, table with table=PlateTable or a file, li2013 with zeta and tension, generic:FILE, "
      "generic with table=GenericTable, FILE.csv); keywords the law does not read are refused. velocity (vx, vz) "
      "of the reference point (m/s; default +x), omega about +y (rad/s), moment_point (x, z) world point of My "
      "(default the reference point), underside_weight in (0, 1] (None: the law's own). per_edge=True (one depth) "
      "adds a 4th item, a dict of per-edge arrays: a, b (n, 2) endpoints, leading, alpha (rad), submerged (m), "
      "Fx, Fz, My");

  m.def("force_2d", [](const std::string& shape, double size, double depth, double length, const PlateTable* table,
                       int resolution) {
        CrossSection cs = shape == "cylinder" ? CrossSection::cylinder(size)
                          : shape == "square" ? CrossSection::square(size)
                          : shape == "half-cylinder" ? CrossSection::half_cylinder(size)
                          : throw py::value_error("shape '" + shape + "': expected cylinder, square or half-cylinder");
        ModelSpec spec;  // the plate table given, or the wedge model: the front layer's "table"
        spec.spelling = Spelling::keyword;
        spec.model = "table";
        if (table) spec.plate = *table;
        const Wrench2D w = integrate(medium_2d(spec), cs.discretise(resolution), Placement2D{depth, length});
        return py::make_tuple(w.Fx, w.Fz, w.My);
      }, py::arg("shape"), py::arg("size"), py::arg("depth"), py::arg("length"), py::arg("table") = nullptr,
      py::arg("resolution") = 256, "(Fx, Fz, My) on a long rod, 2D engine (motion +x, surface z = 0)");
}
