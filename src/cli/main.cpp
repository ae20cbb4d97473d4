// The grft command: force, sweep-depth, rods (the paper's demo) and table.
// Every error is one line on stderr, "grft: error: ...", with exit status 2 for bad usage and
// 1 for a failure while running; nothing is written to an output file that is not complete.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

#include "dem_commands.hpp"
#include "grft/plane/adaptive2d.hpp"
#include "grft/grft.hpp"
#include "grft/mesh/mesh_io.hpp"
#include "grft/mesh/polygon_file.hpp"

namespace {

using namespace grft;
using Eigen::Vector2d;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ------------------------------------------------------------------------------ shapes
struct ShapeOptions {
  std::string shape = "cylinder";
  double diameter = kNaN, side = kNaN, width = kNaN, thickness = kNaN, angle_deg = kNaN, height = kNaN;
  std::string polygon;
  double scale = 1.0;
  bool flip = false;
  int resolution = 256;
  std::vector<std::pair<std::string, CLI::Option*>> given;  // size options, to tell "absent" from NaN
  bool has(const std::string& name) const {
    for (const auto& g : given)
      if (g.first == name && g.second->count() > 0) return true;
    return false;
  }
};

// The --help groups of the two engines' options; an option of one given to the other engine is
// refused (refuse_group), not ignored.
constexpr const char* kGroup2D = "2D: a long intruder's cross-section (--shape)";
constexpr const char* kGroup3D = "3D: a body (--mesh or --body), its pose and motion";

// Refuses every option of `group` given on app's command line, but those in `shared`.
void refuse_group(const CLI::App* app, const char* group, std::initializer_list<const char*> shared,
                  const std::string& why) {
  for (const CLI::Option* o : app->get_options()) {
    if (o->get_group() != group || o->count() == 0) continue;
    const std::string name = o->get_name();
    if (std::find(shared.begin(), shared.end(), name) != shared.end()) continue;
    throw InputError(name + why);
  }
}

// Puts the options added to app since it had `before` of them into the --help group `name`.
void group_options(CLI::App* app, std::size_t before, const std::string& name) {
  auto opts = app->get_options();
  for (std::size_t i = before; i < opts.size(); ++i) opts[i]->group(name);
}

void add_shape_options(CLI::App* app, ShapeOptions& o) {
  const std::size_t before = app->get_options().size();
  app->add_option("--shape", o.shape, "cylinder | square | half-cylinder | plate | ellipse | polygon")
      ->check(CLI::IsMember({"cylinder", "square", "half-cylinder", "plate", "ellipse", "polygon"}))
      ->capture_default_str();
  // force and sweep-depth share one ShapeOptions: keep both subcommands' options.
  o.given.insert(
      o.given.end(),
      {{"--diameter", app->add_option("--diameter", o.diameter, "cylinder, half-cylinder: diameter (m)")},
       {"--side", app->add_option("--side", o.side, "square: side (m)")},
       {"--width",
        app->add_option("--width", o.width, "plate: width in the plane of motion (m); ellipse: extent along x (m)")},
       {"--height", app->add_option("--height", o.height, "ellipse: extent along z (m)")},
       {"--thickness", app->add_option("--thickness", o.thickness, "plate: thickness (m), 0 allowed (default 0)")},
       {"--angle",
        app->add_option("--angle", o.angle_deg, "plate: tangent angle alpha from the motion, [0, 180] (deg)")}});
  app->add_option("--polygon", o.polygon, "polygon: file of 'x z' vertex lines (m)");
  app->add_option("--scale", o.scale, "polygon: factor applied to the file's coordinates (1e-3 for mm)")
      ->capture_default_str();
  app->add_flag("--flip", o.flip, "half-cylinder: curved side down (default: up, as in the paper)");
  app->add_option("--resolution", o.resolution, "segments per full turn of a curved outline (>= 3)")
      ->capture_default_str();
  group_options(app, before, kGroup2D);
}

// Refuses options that do not belong to the chosen shape and requires those that do.
CrossSection build_shape(const ShapeOptions& o) {
  struct Opt {
    const char* name;
    double value;
  };
  const Opt all[] = {{"--diameter", o.diameter}, {"--side", o.side},   {"--width", o.width},
                     {"--height", o.height},     {"--thickness", o.thickness}, {"--angle", o.angle_deg}};
  const auto uses = [&](std::initializer_list<const char*> names) {
    for (const auto& a : all) {
      bool mine = false;
      for (const char* n : names) mine = mine || std::string(n) == a.name;
      if (!mine && o.has(a.name))
        throw InputError(std::string(a.name) + " does not apply to --shape " + o.shape);
    }
  };
  const auto need = [&](double v, const char* name) {
    if (!o.has(name)) throw InputError("--shape " + o.shape + " needs " + name);
    require_positive(v, name);
    return v;
  };
  if (o.shape != "polygon" && !o.polygon.empty()) throw InputError("--polygon needs --shape polygon");
  if (o.shape != "half-cylinder" && o.flip) throw InputError("--flip applies to --shape half-cylinder only");
  if (o.shape == "cylinder") {
    uses({"--diameter"});
    return CrossSection::cylinder(need(o.diameter, "--diameter"));
  }
  if (o.shape == "square") {
    uses({"--side"});
    return CrossSection::square(need(o.side, "--side"));
  }
  if (o.shape == "half-cylinder") {
    uses({"--diameter"});
    return CrossSection::half_cylinder(need(o.diameter, "--diameter"), !o.flip);
  }
  if (o.shape == "ellipse") {
    uses({"--width", "--height"});
    return CrossSection::ellipse(need(o.width, "--width"), need(o.height, "--height"));
  }
  if (o.shape == "plate") {
    uses({"--width", "--thickness", "--angle"});
    const double t = o.has("--thickness") ? o.thickness : 0.0;
    require_non_negative(t, "--thickness");
    if (!o.has("--angle")) throw InputError("--shape plate needs --angle (degrees)");
    require_finite(o.angle_deg, "--angle");
    require(o.angle_deg >= 0 && o.angle_deg <= 180,
            "--angle must be in [0, 180] degrees, got " + format_double(o.angle_deg));
    return CrossSection::plate(need(o.width, "--width"), t, deg2rad(o.angle_deg));
  }
  uses({});
  if (o.polygon.empty()) throw InputError("--shape polygon needs --polygon FILE");
  require_positive(o.scale, "--scale");
  return mesh::read_polygon_file(o.polygon, o.scale);
}

nlohmann::json shape_json(const ShapeOptions& o) {
  nlohmann::json j{{"shape", o.shape}, {"resolution", o.resolution}};
  const std::pair<const char*, double> vals[] = {{"diameter", o.diameter}, {"side", o.side},
                                                 {"width", o.width},       {"height", o.height},
                                                 {"thickness", o.thickness}, {"angle_deg", o.angle_deg}};
  for (const auto& [k, v] : vals)
    if (o.has(std::string("--") + (std::string(k) == "angle_deg" ? "angle" : k))) j[k] = v;
  if (!o.polygon.empty()) {
    j["polygon"] = o.polygon;
    j["scale"] = o.scale;
  }
  if (o.flip) j["flip"] = true;
  return j;
}

// ------------------------------------------------------------------------------ media
// The law and its options, bound straight to the front layer's spec (grft/front/model.hpp),
// which reads the name, refuses options the law does not read and builds the medium. An
// option left out stays unset: the law's own value.
using ModelOptions = ModelSpec;  // spelling: the command's (the default)

void add_model_options(CLI::App* app, ModelOptions& o) {
  const std::size_t before = app->get_options().size();
  app->add_option("--model", o.model,
                  "wedge (the paper's wedge model, its parameters) | table (the plate table of --table; none: the "
                  "wedge model) | li2013 | FILE.csv (a plate table, or a generic table of any direction: grft dem "
                  "generic-sweep; a shipped one by its name under data/, e.g. tables/dem_glass_ding2011.csv) | "
                  "generic:FILE (its whole-plate columns: the better law against direct DEM, docs/model_error.md) | "
                  "generic-whole:FILE (the same) | generic-leading:FILE | rft3d (3D only); a generic table in 3D by "
                  "Treers' decomposition")
      ->capture_default_str();
  app->add_option("--table", o.table, "--model table: plate table CSV (default: the wedge model)");
  app->add_option("--zeta", o.zeta, "li2013: medium scale zeta (N/m^3; default 0.33e6 = 0.33 N/cm^3, glass beads)");
  app->add_option("--tension", o.tension,
                  "li2013: where the law pulls a face outward, clipped (its outward normal part removed; the default, "
                  "chosen by the model-error benchmark, docs/model_error.md) | allowed (the law as published)");
  app->add_option("--rft-density", o.rft_density, "--model rft3d: bulk density rho_c (kg/m^3; default 1530)");
  app->add_option("--rft-mu", o.rft_mu, "--model rft3d: internal friction mu (default 0.36)");
  app->add_option("--rft-mu-surface", o.rft_mu_surface, "--model rft3d: surface friction cap (default 0.27)");
  app->add_option("--gravity", o.gravity,
                  "--model rft3d: gravity g in xi_n = rho_c g (...) (m/s^2; default 9.81; 1.62 Moon, 3.71 Mars). The "
                  "plate table, generic tables and li2013 carry the gravity of their measurement in their own scale: "
                  "refused with them");
  app->add_option("--finite-body-scale", o.finite_body_scale,
                  "3D, every law but rft3d: the stresses times this factor, a finite-body correction of laws measured "
                  "in the plane-strain slab (grft's DEM tables; 3D bodies feel 1.5-2 times more, docs/model_error.md); "
                  "default none");
  group_options(app, before, "Model (2D and 3D)");
}

Medium2D build_medium(const ModelOptions& o) { return medium_2d(o); }

// A model report (grft/front/model.hpp) as JSON.
nlohmann::json report_json(const ModelReport& r) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : r) std::visit([&, key = k](const auto& x) { j[key] = x; }, v);
  return j;
}

// ------------------------------------------------------------------------------ placement
struct PlaceOptions {
  double length = 0.10, depth = kNaN, surface = 0.0;
  std::vector<double> about;  // world (x, z) of the torque point; empty: the shape's centre
  std::optional<double> underside;  // Options2D / EvalOptions::underside_weight; unset: the law's own
};

// --underside-weight, checked once for both engines.
std::optional<double> underside_weight(const PlaceOptions& o) {
  return checked_underside_weight(o.underside, Spelling::command);
}


void add_place_options(CLI::App* app, PlaceOptions& o, bool with_depth) {
  app->add_option("--length", o.length, "extrusion length l along y (m)")->capture_default_str();
  if (with_depth)
    app->add_option("--depth", o.depth, "depth of the shape's centre below the free surface (m); < 0 is above");
  app->add_option("--surface", o.surface, "height h of the free surface (m)")->capture_default_str();
  app->add_option("--about", o.about, "X,Z (2D) or X,Y,Z (3D): world point for the torque (m); default the centre")
      ->expected(2, 3)
      ->delimiter(',');
  app->add_option_function<double>(
      "--underside-weight", [&o](double w) { o.underside = w; },
      "the fraction of its force a leading face looking down (n_z < 0) keeps, in (0, 1]; 1 is the plain sum. "
      "Default: the law's own, as the model-error benchmark chose per law on held-out cases (the body's shadow "
      "above such faces; docs/model_error.md): " + format_double(kDemWholeUndersideWeight) +
          " for a DEM generic table's whole plate, 1 for the others");
}

Options2D moment_options(const PlaceOptions& o) {
  Options2D opt;
  opt.underside_weight = underside_weight(o);
  if (!o.about.empty()) {
    if (o.about.size() != 2) throw InputError("--about takes X,Z for a 2D shape");
    require_finite(o.about[0], "--about x");
    require_finite(o.about[1], "--about z");
    opt.moment_point = Vector2d(o.about[0], o.about[1]);
  }
  return opt;
}

Placement2D placement(const PlaceOptions& o, double depth) {
  require_positive(o.length, "--length");
  require_finite(depth, "--depth");
  require_finite(o.surface, "--surface");
  return Placement2D{depth, o.length, o.surface, 0.0};
}

// How a 2D force is computed: mesh at a fixed resolution, mesh at the resolution an error target
// picks (--tolerance > 0; `adaptive` receives what was chosen), or the quadrature reference.
struct Method {
  int resolution = 256;
  bool reference = false;
  double tolerance = 0.0;
};

Wrench2D evaluate(const Medium2D& m, const CrossSection& cs, const Placement2D& p, const Options2D& opt,
                  const Method& how, AdaptiveResult2D* adaptive = nullptr, std::vector<EdgeForce>* edges = nullptr) {
  if (how.reference) return integrate_reference(m, cs, p, opt);
  if (how.tolerance > 0.0) {
    const AdaptiveResult2D a = integrate_to_tolerance(m, cs, p, how.tolerance, opt);
    if (!a.converged)
      throw NumericalError("--tolerance " + format_double(how.tolerance) +
                           " not reached up to 2^20 segments per turn (estimate " + format_double(a.error_estimate) +
                           ")");
    if (adaptive) *adaptive = a;
    if (edges) return integrate(m, cs.discretise(std::max(3, a.segments)), p, opt, edges);
    return a.wrench;
  }
  return integrate(m, cs.discretise(how.resolution), p, opt, edges);
}

std::string fmt(double x, int prec = 6) {
  std::ostringstream s;
  s.precision(prec);
  s << x;
  return s.str();
}

// The underside weight an evaluation used (the option's, or the law's default), for the echo:
// the JSON keys underside_weight and underside_weight_from, and the text line (empty for the
// plain sum).
void echo_underside(nlohmann::json& in, const std::optional<double>& given, double law_default) {
  in["underside_weight"] = given.value_or(law_default);
  in["underside_weight_from"] = given ? "option" : "law default";
}
std::string underside_line(const std::optional<double>& given, double law_default) {
  const double w = given.value_or(law_default);
  if (w == 1.0) return {};
  return "underside weight " + fmt(w) + " (faces looking down; " +
         (given ? std::string("--underside-weight")
                : std::string("the law's default, --underside-weight 1 for the plain sum")) +
         ")\n";
}

// ------------------------------------------------------------------------------ commands
// A 2D shape's motion from the shared --velocity VX,VY,VZ and --omega WX,WY,WZ: in the x-z
// plane, turning about y.
void motion_2d(const std::vector<double>& v, const std::vector<double>& w, Options2D& opt) {
  require(v.size() == 3 && w.size() == 3, "--velocity and --omega take three components");
  for (double x : v) require_finite(x, "--velocity");
  for (double x : w) require_finite(x, "--omega");
  require(v[1] == 0.0,
          "a 2D shape moves in the x-z plane: give --velocity VX,0,VZ (VY = " + format_double(v[1]) + " asked)");
  require(w[0] == 0.0 && w[2] == 0.0,
          "a 2D shape turns about y only: give --omega 0,WY,0 (WX, WZ = " + format_double(w[0]) + ", " +
              format_double(w[2]) + " asked)");
  opt.velocity = Vector2d(v[0], v[2]);
  opt.omega = w[1];
}

int cmd_force(const ShapeOptions& so, const ModelOptions& mo, const PlaceOptions& po, const Method& how, bool json,
              const std::string& edges_out, const std::vector<double>& velocity, const std::vector<double>& omega) {
  const bool reference = how.reference;
  if (std::isnan(po.depth)) throw InputError("--depth is required for a 2D shape (or give --mesh/--body for 3D)");
  const CrossSection cs = build_shape(so);
  const Medium2D medium = build_medium(mo);
  const Placement2D p = placement(po, po.depth);
  if (reference && !edges_out.empty()) throw InputError("--edges needs the mesh sum; drop --reference");
  std::vector<EdgeForce> edges;
  AdaptiveResult2D chosen;
  Options2D opt = moment_options(po);
  motion_2d(velocity, omega, opt);
  const Wrench2D w = evaluate(medium, cs, p, opt, how, &chosen, edges_out.empty() ? nullptr : &edges);
  if (!edges_out.empty()) {
    write_file_atomic(edges_out, [&](std::ostream& o) {
      o << "# per-edge forces; torque about (" << format_double(w.point.x()) << ", " << format_double(w.point.y())
        << ")\nax_m,az_m,bx_m,bz_m,leading,alpha_deg,submerged_m,Fx_N,Fz_N,My_Nm\n";
      for (const auto& e : edges)
        o << format_double(e.a.x()) << ',' << format_double(e.a.y()) << ',' << format_double(e.b.x()) << ','
          << format_double(e.b.y()) << ',' << (e.leading ? 1 : 0) << ','
          << (e.leading ? format_double(rad2deg(e.alpha)) : std::string("nan")) << ',' << format_double(e.submerged)
          << ',' << format_double(e.Fx) << ',' << format_double(e.Fz) << ',' << format_double(e.My) << '\n';
    });
  }
  if (json) {
    nlohmann::json j;
    j["Fx"] = w.Fx;
    j["Fz"] = w.Fz;
    j["My"] = w.My;
    j["units"] = {{"Fx", "N"}, {"Fz", "N"}, {"My", "N m"}};
    j["moment_point"] = {w.point.x(), w.point.y()};
    j["method"] = reference ? "quadrature" : "mesh";
    if (how.tolerance > 0.0) {
      j["segments"] = chosen.segments;
      j["error_estimate"] = chosen.error_estimate;
    }
    nlohmann::json in = shape_json(so);
    in.update(report_json(model_report(mo, medium)));
    in["depth"] = p.depth;
    in["length"] = p.length;
    in["surface"] = p.surface_z;
    in["velocity"] = {opt.velocity.x(), 0.0, opt.velocity.y()};
    in["omega"] = {0.0, opt.omega, 0.0};
    echo_underside(in, opt.underside_weight, default_underside_weight(medium));
    j["inputs"] = in;
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << cs.name() << ", " << describe(medium) << ", centre " << fmt(p.depth) << " m deep, length "
              << fmt(p.length) << " m (" << (reference ? "quadrature reference" : "mesh sum") << ")\n"
              << (opt.horizontal_drag()
                      ? std::string()
                      : "moving at (" + fmt(opt.velocity.x()) + ", " + fmt(opt.velocity.y()) + ") m/s in x, z" +
                            (opt.omega != 0.0 ? ", turning at " + fmt(opt.omega) + " rad/s about y" : std::string()) +
                            "\n")
              << (how.tolerance > 0.0
                      ? "resolution " + std::to_string(chosen.segments) +
                            " segments per turn, estimated error of |F| " + fmt(chosen.error_estimate, 3) + "\n"
                      : std::string())
              << underside_line(opt.underside_weight, default_underside_weight(medium)) << "Fx = " << fmt(w.Fx)
              << " N\nFz = " << fmt(w.Fz) << " N\nMy = " << fmt(w.My) << " N m about (x, z) = (" << fmt(w.point.x())
              << ", " << fmt(w.point.y()) << ") m\n";
  }
  return 0;
}

std::vector<double> depth_list(double from, double to, double step, const std::vector<double>& list) {
  if (!list.empty()) {
    for (double d : list) require_finite(d, "--depths");
    return list;
  }
  require_finite(from, "--from");
  require_finite(to, "--to");
  require_positive(step, "--step");
  require(to >= from, "--to must be >= --from");
  const double n = std::floor((to - from) / step + 1e-9);
  require(n <= 1e6, "--from/--to/--step give more than a million depths");
  std::vector<double> out;
  for (long i = 0; i <= static_cast<long>(n); ++i) out.push_back(from + step * static_cast<double>(i));
  return out;
}

int cmd_sweep(const ShapeOptions& so, const ModelOptions& mo, const PlaceOptions& po, const Method& how,
              const std::vector<double>& depths, const std::string& out) {
  const bool reference = how.reference;
  const CrossSection cs = build_shape(so);
  const Medium2D medium = build_medium(mo);
  std::ostringstream s;
  s << "# shape: " << cs.name() << "\n# medium: " << describe(medium) << "\n# length_m: " << format_double(po.length)
    << "\n# method: " << (reference ? "quadrature" : "mesh, resolution " + std::to_string(so.resolution))
    << "\n# My about "
    << (po.about.empty() ? std::string("the centre at each depth")
                         : "(" + format_double(po.about[0]) + ", " + format_double(po.about[1]) + ")")
    << "\ndepth_m,Fx_N,Fz_N,My_Nm\n";
  for (double d : depths) {
    const Wrench2D w = evaluate(medium, cs, placement(po, d), moment_options(po), how);
    s << format_double(d) << ',' << format_double(w.Fx) << ',' << format_double(w.Fz) << ',' << format_double(w.My)
      << '\n';
  }
  if (out.empty()) std::cout << s.str();
  else write_file_atomic(out, [&](std::ostream& o) { o << s.str(); });
  return 0;
}

int cmd_rods(const ModelOptions& mo, double size, double length, double depth, int resolution) {
  require_positive(size, "--size");
  require_positive(length, "--length");
  require_finite(depth, "--depth");
  const Medium2D medium = build_medium(mo);
  const CrossSection rods[] = {CrossSection::cylinder(size), CrossSection::square(size),
                               CrossSection::half_cylinder(size, true)};
  const char* labels[] = {"cylinder", "square rod", "half cylinder (curved side up)"};
  std::printf("grft %s: the three rods of Ding, Gravish & Goldman (PRL 2011), dragged along +x\n", GRFT_VERSION);
  std::printf("medium: %s\n", describe(medium).c_str());
  std::printf("cross-section %.4g m, length %.4g m, %d segments per turn\n\n", size, length, resolution);
  std::printf("At centre depth %.4g m:\n  %-32s %10s %10s %10s\n", depth, "shape", "drag Fx(N)", "lift Fz(N)",
              "My (N m)");
  double lift[3];
  for (int i = 0; i < 3; ++i) {
    const Wrench2D w = integrate(medium, rods[i].discretise(resolution), Placement2D{depth, length});
    lift[i] = w.Fz;
    std::printf("  %-32s %10.4f %10.4f %10.5f\n", labels[i], w.Fx, w.Fz, w.My);
  }
  const bool order = lift[0] > lift[1] && lift[1] > 0 && 0 > lift[2];
  std::printf("  lift order cylinder > square > 0 > half cylinder (the paper's): %s\n\n", order ? "yes" : "NO");
  std::printf("Lift Fz (N) against depth of centre:\n  %9s %10s %10s %10s\n", "depth (m)", "cylinder", "square",
              "half cyl");
  for (int k = 0; k <= 8; ++k) {
    const double d = size / 2 + (2 * depth - size / 2) * k / 8.0;
    std::printf("  %9.4f", d);
    for (const auto& r : rods)
      std::printf(" %10.4f", integrate(medium, r.discretise(resolution), Placement2D{d, length}).Fz);
    std::printf("\n");
  }
  return 0;
}

void print_table_summary(const PlateTable& t, const std::string& name) {
  std::cout << name << ": valid plate table, " << t.rows().size() << " rows, d = " << format_double(t.depth())
            << " m, source " << t.metadata().get("source") << (t.has_errors() ? ", with error columns" : "") << '\n';
  for (const auto& kv : t.metadata().entries()) std::cout << "  " << kv.first << ": " << kv.second << '\n';
  std::printf("  %9s %12s %12s %12s %12s %9s\n", "alpha_deg", "sigma_Pa", "tau_Pa", "fx_Pa", "fz_Pa", "tau/sigma");
  for (int a = 0; a <= 180; a += 15) {
    const double r = deg2rad(a), s = t.sigma(r);
    std::printf("  %9d %12.2f %12.2f %12.2f %12.2f %9s\n", a, s, t.tau(r), t.fx(r), t.fz(r),
                s != 0.0 ? fmt(t.tau(r) / s, 4).c_str() : "-");
  }
}

// ------------------------------------------------------------------------------ generic fits
int cmd_fit_li2013(const std::string& file, bool leading, bool json) {
  const GenericTable t =
      GenericTable::read_csv(file, leading ? GenericFace::leading : GenericFace::whole);  // Li's: whole
  const Li2013Fit f = fit_li2013(t);
  const Li2013Coefficients li = Li2013Coefficients::generic();
  const char* names[] = {"A00", "A10", "B11", "B01", "B-11", "C11", "C01", "C-11", "D10"};
  const auto arr = [](const Li2013Coefficients& c) {
    return std::array<double, 9>{c.A00, c.A10, c.B11, c.B01, c.Bm11, c.C11, c.C01, c.Cm11, c.D10};
  };
  const auto got = arr(f.coefficients), err = arr(f.errors), pub = arr(li);
  const double zeta_t = f.zeta_table, d_pub = f.shape_rms_published, d_fit = f.shape_rms_fit;
  require(zeta_t > 0.0, file + ": alpha_z(0, 90 deg) is not positive: the table has no zeta to scale by");
  if (json) {
    nlohmann::json j{{"zeta_N_m3", f.zeta}, {"zeta_err_N_m3", f.zeta_err}, {"zeta_table_N_m3", zeta_t},
                     {"chi2_dof", f.chi2_dof},
                     {"rms_alpha_x_N_m3", f.rms_x}, {"rms_alpha_z_N_m3", f.rms_z}, {"nodes", f.nodes},
                     {"rms_vs_li_published_over_zeta", d_pub}, {"rms_vs_fit_over_zeta", d_fit},
                     {"face", leading ? "leading" : "whole"}, {"file", file}};
    for (int i = 0; i < 9; ++i) j["coefficients"][names[i]] = {{"value", got[i]}, {"err", err[i]}, {"li2013", pub[i]}};
    if (!std::isfinite(f.chi2_dof)) j["chi2_dof"] = nullptr;
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  std::cout << file << " (" << (leading ? "leading face" : "whole plate") << ", " << f.nodes
            << " independent nodes): Li 2013's form fitted\n"
            << "  zeta of the fit, its alpha_z(0, 90 deg) = " << fmt(f.zeta * 1e-6, 4) << " +- "
            << fmt(f.zeta_err * 1e-6, 2) << " N/cm^3; the table's own alpha_z(0, 90 deg) = " << fmt(zeta_t * 1e-6, 4)
            << " N/cm^3\n"
            << "  term    fitted (+- se)       Li 2013 generic\n";
  for (int i = 0; i < 9; ++i) {
    std::ostringstream row;
    row << "  " << std::left << std::setw(6) << names[i] << std::right << std::fixed << std::setprecision(3)
        << std::setw(8) << got[i] << " (+- " << std::setprecision(3) << err[i] << ")   " << std::setw(8) << pub[i]
        << '\n';
    std::cout << row.str();
  }
  std::cout << "  rms residual alpha_x " << fmt(f.rms_x * 1e-6, 3) << ", alpha_z " << fmt(f.rms_z * 1e-6, 3)
            << " N/cm^3; chi^2/dof "
            << (std::isfinite(f.chi2_dof) ? fmt(f.chi2_dof, 3) : std::string("n/a (no errors)"))
            << "\n  shape: the table over its own alpha_z(0, 90 deg) against Li's published generic maps, rms "
            << fmt(d_pub, 3) << " (against its own fit " << fmt(d_fit, 3) << ")\n";
  return 0;
}

std::string held_out_line(const char* name, const HeldOutScore& h) {
  return std::string("  ") + name + ": rms " + fmt(h.rms, 3) + ", largest " + fmt(h.worst, 3) + " (" + h.component +
         " at beta " + fmt(h.at.beta_deg, 4) + ", gamma " + fmt(h.at.gamma_deg, 4) + " deg); " +
         std::to_string(h.above) + " of " + std::to_string(2 * h.points) + " components beyond one standard error\n";
}

// Keep every k-th node of a generic table's grid, interpolate the dropped nodes, and compare the
// interpolation error with the table's own standard error there, for each interpolant the
// coarse grid admits; with --against, the whole table at another file's measured points.
int cmd_coarsen_check(const std::string& file, int every, const std::vector<std::string>& against) {
  require(every >= 1, "--every must be at least 1");
  require(every >= 2 || !against.empty(), "--every must be at least 2 (1, no coarsening, only with --against)");
  const GenericTable t = GenericTable::read_csv(file, GenericFace::whole);  // the main columns
  require(t.has_errors(), file + " has no error columns: nothing to compare the interpolation error with");
  const auto& B = t.betas_deg();
  const auto& G = t.gammas_deg();
  if (every >= 2) {
    const Coarsened c = [&] {
      try {
        return coarsened(t, every);
      } catch (const InputError& e) {
        throw InputError(std::string("--every: ") + e.what());
      }
    }();
    std::cout << file << ": a grid of " << (B[1] - B[0]) * every << " x " << (G[1] - G[0]) * every << " deg ("
              << c.coarse.betas_deg().size() << " x " << c.coarse.gammas_deg().size() << " nodes) interpolates the "
              << c.dropped.size() << " dropped independent nodes with |error| / (standard error)"
              << " (below 1: the interpolation error is below the statistical one):\n";
    for (const GenericInterpolant how : admitted_interpolants(c.coarse))
      std::cout << held_out_line(interpolant_name(how), held_out_score(c.coarse.with_interpolant(how), c.dropped));
  }
  for (const std::string& f : against) {
    const std::vector<GenericRow> off = points_off_grid(t, read_generic_points(f), f);
    std::cout << file << " at the " << off.size() << " points of " << f << " that are not its nodes, |error| / (their "
              << "standard error):\n";
    for (const GenericInterpolant how : admitted_interpolants(t))
      std::cout << held_out_line(interpolant_name(how), held_out_score(t.with_interpolant(how), off));
  }
  return 0;
}

// ------------------------------------------------------------------------------ 3D bodies
// How a mesh file is read and repaired: the same options, spelled the same, in every command
// that reads one (docs/meshes.md).
struct MeshOptions {
  std::string unit;
  double mesh_scale = 1.0, remesh = 0.0, feature_angle = mesh::kFeatureAngleDeg;
  bool remesh_given = false;
  mesh::MeshLoadOptions load;
  // --merge-vertices[=F] and --drop-small[=F]: the text as given ("" when bare), parsed whole
  // in load_options (a flag with a value would read only its leading integer).
  std::string merge_text, drop_text, wrap_text;
  CLI::Option* wrap_opt = nullptr;
  CLI::Option* merge_opt = nullptr;
  CLI::Option* drop_opt = nullptr;
};

struct Body3DOptions {
  std::string mesh, body;
  MeshOptions mo;
  double radius = kNaN, diameter = kNaN, length = kNaN, height = kNaN;
  std::vector<double> size, axes, pose, velocity{0.1, 0.0, 0.0}, omega{0.0, 0.0, 0.0};
  int segments = 64;
  double cell = kNaN;
  double lead_ramp = 0.0;
  std::string vtk;
  bool active() const { return !mesh.empty() || !body.empty(); }
};

// The unit of a mesh file: --unit (m, cm, mm, in) or --mesh-scale (a factor to metres), the
// same two spellings in every command that reads a mesh.
void add_unit_options(CLI::App* app, double& scale, std::string& unit) {
  app->add_option("--mesh-scale", scale, "mesh file: factor from its coordinates to metres (1e-3 for mm)")
      ->capture_default_str();
  app->add_option("--unit", unit, "mesh file: the unit of its coordinates, m | cm | mm | in (instead of --mesh-scale)");
}

// The factor to metres, from --unit or --mesh-scale; whether the unit was stated.
double mesh_scale_of(double scale, const std::string& unit, bool& stated) {
  stated = !unit.empty() || scale != 1.0;
  if (unit.empty()) return scale;
  require(scale == 1.0, "give --unit or --mesh-scale, not both");
  return mesh::unit_scale(unit);
}

// The report's warnings (a unit hint, remeshing's change of area, open-surface mode) on
// stderr, never silence; they are in the JSON as well.
void print_warnings(const mesh::MeshReport& rep) {
  for (const auto& w : rep.warnings) std::cerr << "grft: warning: " << w << '\n';
}

void add_mesh_options(CLI::App* app, MeshOptions& o) {
  add_unit_options(app, o.mesh_scale, o.unit);
  auto& l = o.load;
  app->add_option("--remesh", o.remesh, "remesh isotropically to this edge length (m, > 0), sharp edges kept")
      ->each([&o](const std::string&) { o.remesh_given = true; });
  app->add_option("--feature-angle", o.feature_angle, "--remesh keeps edges sharper than this dihedral angle (deg)")
      ->capture_default_str();
  app->add_flag("--repair", l.repair,
                "the safe repairs: merge near-duplicate points, split non-manifold edges, drop small open pieces");
  o.merge_opt = app->add_option("--merge-vertices", o.merge_text,
                                 "merge points closer than this fraction of the box's diagonal (--merge-vertices=F, "
                                 "in (0, 1); bare: " + format_double(mesh::kNearDuplicateRelative) + ")")
                    ->expected(0, 1);
  o.drop_opt = app->add_option("--drop-small", o.drop_text,
                               "drop pieces with less than this fraction of the total area (--drop-small=F, in (0, 1); "
                               "bare: " + format_double(mesh::kSmallPieceFraction) + ")")
                   ->expected(0, 1);
  app->add_flag("--split-non-manifold", l.split_non_manifold, "pair the faces around edges with more than two faces");
  app->add_option("--fill-holes", l.fill_holes, "fill holes up to this fraction of their piece's size (CGAL, faired)");
  app->add_flag("--union", l.union_overlaps, "unite closed pieces that overlap (CGAL corefinement)");
  o.wrap_opt =
      app->add_option("--wrap", o.wrap_text,
                      "the last resort for any mesh (self-intersecting, finned, open, overlapping pieces): replace "
                      "the surface by CGAL's 3D alpha wrap, --wrap=F bridging gaps up to F of the box's diagonal "
                      "(bare: " +
                          format_double(mesh::kWrapRelative) + ")")
          ->expected(0, 1);
  app->add_flag("--open-surface", l.open_surface,
                "use an open surface as it is, oriented by the winding number; every result is flagged");
  app->add_flag_function("--light", [&l](std::int64_t) { l.check_intersections = false; },
                "skip the self-intersection and overlap tests (the costly part on large meshes)");
}

// The load options from the command line, checked.
mesh::MeshLoadOptions load_options(const MeshOptions& o) {
  mesh::MeshLoadOptions l = o.load;
  // A fraction option given bare takes its default; given a value, the whole value is the
  // number, or the option is refused.
  const auto fraction = [](const std::string& text, const std::string& name, double bare) {
    if (text.empty()) return bare;
    double v = 0.0;
    require(parse_double(text, v) && std::isfinite(v) && v > 0.0 && v < 1.0,
            name + " '" + text + "' is not a fraction in (0, 1): write " + name + "=F (e.g. " + name + "=" +
                format_double(bare) + "), or " + name + " alone for " + format_double(bare) +
                " (a file name right after it is read as its value: put the file first)");
    return v;
  };
  if (o.merge_opt && o.merge_opt->count() > 0)
    l.merge_vertices = fraction(o.merge_text, "--merge-vertices", mesh::kNearDuplicateRelative);
  if (o.drop_opt && o.drop_opt->count() > 0)
    l.drop_small = fraction(o.drop_text, "--drop-small", mesh::kSmallPieceFraction);
  if (o.wrap_opt && o.wrap_opt->count() > 0) l.wrap = fraction(o.wrap_text, "--wrap", mesh::kWrapRelative);
  l.scale = mesh_scale_of(o.mesh_scale, o.unit, l.unit_stated);
  require(!o.remesh_given || (std::isfinite(o.remesh) && o.remesh > 0.0),
          "--remesh must be a positive edge length (m)");
  l.remesh_size = o.remesh;
  l.feature_angle_deg = o.feature_angle;
  return l;
}

void add_body_options(CLI::App* app, Body3DOptions& o) {
  const std::size_t before = app->get_options().size();
  app->add_option("--mesh", o.mesh, "3D: body surface from an STL, OBJ, OFF or PLY file");
  add_mesh_options(app, o.mo);
  app->add_option("--body", o.body, "3D primitive: sphere | box | cylinder | half-cylinder | cone | ellipsoid")
      ->check(CLI::IsMember({"sphere", "box", "cylinder", "half-cylinder", "cone", "ellipsoid"}));
  app->add_option("--radius", o.radius, "3D: sphere or cone radius (m)");
  app->add_option("--body-diameter", o.diameter, "3D: cylinder or half-cylinder diameter (m)");
  app->add_option("--body-length", o.length, "3D: cylinder or half-cylinder length along y (m)");
  app->add_option("--body-height", o.height, "3D: cone height (m)");
  app->add_option("--size", o.size, "3D: box size LX,LY,LZ (m)")->expected(3)->delimiter(',');
  app->add_option("--axes", o.axes, "3D: ellipsoid semi-axes A,B,C (m)")->expected(3)->delimiter(',');
  app->add_option("--segments", o.segments, "3D: segments around curved primitives")->capture_default_str();
  app->add_option("--cell", o.cell, "3D: box cell size (m; default a tenth of the smallest side)");
  app->add_option("--pose", o.pose,
                  "3D: X,Y,Z[,ROLL,PITCH,YAW] of the body origin (m, deg; z up, surface at --surface)")
      ->expected(3, 6)
      ->delimiter(',');
  app->add_option("--velocity", o.velocity,
                  "VX,VY,VZ of the body origin (m/s); a 2D shape moves in x-z (VY = 0; a plate table: horizontal only)")
      ->expected(3)->delimiter(',')->capture_default_str();
  app->add_option("--omega", o.omega, "WX,WY,WZ angular velocity (rad/s); a 2D shape turns about y (0,WY,0)")
      ->expected(3)->delimiter(',')->capture_default_str();
  app->add_option("--lead-ramp", o.lead_ramp,
                  "3D: width w of a linear ramp of the leading weight in n.v/|v|, in [0, 1); 0 (default) is each "
                  "law's own rule, whose force jumps where n.v crosses 0 (docs/model.md)")
      ->capture_default_str();
  app->add_option("--vtk", o.vtk, "3D: write the surface with per-element forces (legacy VTK) here");
  group_options(app, before, kGroup3D);
}

TriMesh build_body(const Body3DOptions& o, mesh::MeshReport* rep) {
  if (!o.mesh.empty() && !o.body.empty()) throw InputError("give --mesh or --body, not both");
  mesh::MeshLoadOptions mo = load_options(o.mo);
  mo.unit_stated = mo.unit_stated || o.mesh.empty();
  if (!o.mesh.empty()) return mesh::load_mesh(o.mesh, mo, rep);
  const auto need = [](double v, const char* n) {
    if (std::isnan(v)) throw InputError("--body needs " + std::string(n));
    require_positive(v, n);
    return v;
  };
  require(o.segments >= 3, "--segments must be at least 3");
  TriMesh m;
  if (o.body == "sphere") m = primitives::sphere(need(o.radius, "--radius"), o.segments, o.segments / 2 + 1);
  else if (o.body == "cylinder")
    m = primitives::cylinder(need(o.diameter, "--body-diameter"), need(o.length, "--body-length"), o.segments);
  else if (o.body == "half-cylinder")
    m = primitives::half_cylinder(need(o.diameter, "--body-diameter"), need(o.length, "--body-length"), o.segments);
  else if (o.body == "cone")
    m = primitives::cone(need(o.radius, "--radius"), need(o.height, "--body-height"), o.segments);
  else if (o.body == "ellipsoid") {
    if (o.axes.size() != 3) throw InputError("--body ellipsoid needs --axes A,B,C");
    m = primitives::ellipsoid(need(o.axes[0], "--axes A"), need(o.axes[1], "--axes B"), need(o.axes[2], "--axes C"),
                              o.segments, o.segments / 2 + 1);
  } else {
    if (o.size.size() != 3) throw InputError("--body box needs --size LX,LY,LZ");
    for (double v : o.size) require_positive(v, "--size");
    const double cell = std::isnan(o.cell) ? std::min({o.size[0], o.size[1], o.size[2]}) / 10 : o.cell;
    require_positive(cell, "--cell");
    m = primitives::box(o.size[0], o.size[1], o.size[2], cell);
  }
  if (o.mo.remesh > 0) return mesh::check_mesh(m, o.body, mo, rep);
  return m;
}

Medium3D build_medium3d(const ModelOptions& mo) { return medium_3d(mo); }

Pose pose_from(const std::vector<double>& v, double depth, double surface) {
  Pose X;
  for (double x : v) require_finite(x, "--pose");
  if (v.empty()) {
    if (std::isnan(depth)) throw InputError("3D needs --pose X,Y,Z (or --depth for the body origin)");
    require_finite(depth, "--depth");
    X.p_WB = Eigen::Vector3d(0, 0, surface - depth);
    return X;
  }
  require(v.size() == 3 || v.size() == 6, "--pose takes X,Y,Z or X,Y,Z,ROLL,PITCH,YAW");
  X.p_WB = Eigen::Vector3d(v[0], v[1], v[2]);
  if (v.size() == 6)
    X.R_WB = (Eigen::AngleAxisd(deg2rad(v[5]), Eigen::Vector3d::UnitZ()) *
              Eigen::AngleAxisd(deg2rad(v[4]), Eigen::Vector3d::UnitY()) *
              Eigen::AngleAxisd(deg2rad(v[3]), Eigen::Vector3d::UnitX()))
                 .toRotationMatrix();
  return X;
}

// A box's resolution knob is its cell: n cells along its shortest edge.
double box_cell(const Body3DOptions& o, int n) {
  if (o.size.size() != 3) throw InputError("--body box needs --size LX,LY,LZ");
  return std::min({o.size[0], o.size[1], o.size[2]}) / n;
}

int cmd_force3d(const Body3DOptions& given, const ModelOptions& mo, const PlaceOptions& po, bool json, double tolerance,
                const std::string& elements_out) {
  require_finite(po.surface, "--surface");
  const Pose X = pose_from(given.pose, po.depth, po.surface);
  Twist V;
  for (double x : given.velocity) require_finite(x, "--velocity");
  for (double x : given.omega) require_finite(x, "--omega");
  V.v_WB = Eigen::Vector3d(given.velocity[0], given.velocity[1], given.velocity[2]);
  V.w_WB = Eigen::Vector3d(given.omega[0], given.omega[1], given.omega[2]);
  EvalOptions eo;
  eo.surface_z = po.surface;
  eo.lead_ramp = checked_lead_ramp(given.lead_ramp, Spelling::command);
  eo.underside_weight = underside_weight(po);
  if (!po.about.empty()) {
    if (po.about.size() != 3) throw InputError("3D --about takes X,Y,Z");
    eo.moment_point = Eigen::Vector3d(po.about[0], po.about[1], po.about[2]);
  }
  const Medium3D medium = build_medium3d(mo);
  // --tolerance: refine the primitive (segments, or the box's cell) until the estimate is met,
  // then evaluate (and write) at the chosen resolution.
  Body3DOptions o = given;
  AdaptiveResult3D chosen;
  if (tolerance > 0.0) {
    if (!o.mesh.empty())
      throw InputError(
          "--tolerance refines a primitive (--body); a mesh file has a fixed resolution (try --remesh SIZE)");
    if (o.mo.remesh > 0) throw InputError("--tolerance and --remesh exclude each other");
    const bool box = o.body == "box";
    const auto mesh_at = [&](int n) {
      Body3DOptions b = o;
      if (box) b.cell = box_cell(o, n);
      else b.segments = n;
      return build_body(b, nullptr);
    };
    chosen = evaluate_to_tolerance(mesh_at, medium, X, V, eo, tolerance, box ? 1 : 16, box ? 256 : 2048);
    if (!chosen.converged)
      throw NumericalError("--tolerance " + format_double(tolerance) + " not reached up to resolution " +
                           std::to_string(chosen.resolution) + " (estimate " + format_double(chosen.error_estimate) +
                           ")");
    if (box) o.cell = box_cell(o, chosen.resolution);
    else o.segments = chosen.resolution;
  }
  mesh::MeshReport rep;
  const TriMesh m = build_body(o, &rep);
  print_warnings(rep);
  SurfaceOptions so;
  so.allow_open = rep.open_surface;
  const Evaluator ev(std::make_shared<const Surface>(m, so), medium);
  auto ws = ev.make_workspace(!o.vtk.empty() || !elements_out.empty());
  const Wrench3D w = ev.evaluate(X, V, eo, ws);
  if (w.flags & kOutsideModel)
    throw DomainError("the plate-table model covers horizontal motion only, but " + std::to_string(w.outside_model) +
                      " leading elements move vertically; use --model li2013, rft3d or a generic table (generic:FILE)");
  if (!o.vtk.empty()) write_vtk(o.vtk, ev, X, ws, po.surface);
  if (!elements_out.empty()) write_elements_csv(elements_out, ev, X, ws, po.surface);
  if (json) {
    nlohmann::json j{{"Fx", w.F.x()}, {"Fy", w.F.y()}, {"Fz", w.F.z()},
                     {"Mx", w.M.x()}, {"My", w.M.y()}, {"Mz", w.M.z()}};
    j["units"] = {{"F", "N"}, {"M", "N m"}};
    j["moment_point"] = {w.point.x(), w.point.y(), w.point.z()};
    j["elements"] = ev.surface().size();
    j["warnings"] = rep.warnings;
    // What was not checked (--light): a force from a body whose pieces may overlap says so.
    // (A primitive as built is a clean body; remeshed or read from a file, the check says.)
    j["intersections_checked"] = rep.intersections_checked || (o.mesh.empty() && o.mo.remesh <= 0.0);
    j["open_surface"] = (w.flags & kOpenSurface) != 0;
    j["mesh_repairs"] = nlohmann::json::array();
    for (const auto& r : rep.repairs) j["mesh_repairs"].push_back(r.name);
    j["leading"] = w.leading;
    j["clipped"] = w.clipped;
    j["speed_below_floor"] = (w.flags & kSpeedBelowFloor) != 0;
    if (tolerance > 0.0) {
      j["resolution"] = chosen.resolution;
      j["error_estimate"] = chosen.error_estimate;
    }
    j["inputs"] = {{"mesh", o.mesh}, {"body", o.body}, {"model", mo.model}, {"pose", o.pose},
                   {"velocity", o.velocity}, {"omega", o.omega}, {"surface", po.surface},
                   {"lead_ramp", o.lead_ramp},
                   {"medium", report_json(model_report(mo, medium))}};
    echo_underside(j["inputs"], eo.underside_weight, default_underside_weight(medium));
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << (o.mesh.empty() ? "body " + o.body : "mesh " + o.mesh) << ", " << ev.surface().size()
              << " elements, " << w.leading << " leading and submerged (" << w.clipped << " cut by the surface)\n"
              << (tolerance > 0.0 ? "resolution " + std::to_string(chosen.resolution) +
                                        (o.body == "box" ? " cells on the shortest edge" : " segments") +
                                        ", estimated error of |F| " + fmt(chosen.error_estimate, 3) + "\n"
                                  : std::string())
              << underside_line(eo.underside_weight, default_underside_weight(medium))
              << "F = (" << fmt(w.F.x()) << ", " << fmt(w.F.y()) << ", " << fmt(w.F.z()) << ") N\n"
              << "M = (" << fmt(w.M.x()) << ", " << fmt(w.M.y()) << ", " << fmt(w.M.z()) << ") N m about ("
              << fmt(w.point.x()) << ", " << fmt(w.point.y()) << ", " << fmt(w.point.z()) << ") m\n";
    if (w.flags & kSpeedBelowFloor) std::cout << "note: some elements were at rest and felt nothing\n";
    if (w.flags & kOpenSurface)
      std::cout
          << "flag: OPEN SURFACE: the body has holes (--open-surface); its faces as oriented by the winding number\n";
    for (const auto& r : rep.repairs)
      if (r.name != "weld") std::cout << "mesh repaired: " << r.name << ": " << r.detail << "\n";
  }
  return 0;
}

// grft mesh check: the report (also of a refused mesh), then the verdict.
int cmd_mesh_check(const std::string& file, const mesh::MeshLoadOptions& opt, const std::string& write, bool json) {
  if (!write.empty()) {
    const std::string e =
        write.substr(write.find_last_of('.') == std::string::npos ? write.size() : write.find_last_of('.'));
    require(e == ".stl" || e == ".obj" || e == ".off", "--write " + write + ": expected a .stl, .obj or .off file");
  }
  mesh::MeshReport rep;
  try {
    const TriMesh body = mesh::load_mesh(file, opt, &rep);
    if (!write.empty()) mesh::write_mesh(body, write);
  } catch (const mesh::MeshError& e) {
    if (json) std::cout << e.report().json() << '\n';
    else std::cout << file << ":\n" << e.report().summary() << '\n';
    throw InputError(std::string(e.what()) + "\n(the report above has every finding and where it is)");
  }
  if (json) std::cout << rep.json() << '\n';
  else std::cout << file << ":\n" << rep.summary() << '\n';
  print_warnings(rep);
  if (!write.empty() && !json) std::cout << "wrote " << write << '\n';
  return 0;
}

}  // namespace

// The command's entry (src/cli/entry.cpp calls it from main; the fuzz harness fuzz/fuzz_cli.cpp
// calls it directly): one object file for both.
int grft_cli_main(int argc, char** argv) {
  CLI::App app{"grft: granular resistive force theory. Drag and lift on intruders moving through dry granular "
               "media, by the plate-element method of Ding, Gravish & Goldman (PRL 2011). SI units (m, N, Pa); "
               "angles in degrees on the command line. Motion is the paper's, horizontal along +x, unless --velocity "
               "and --omega say otherwise; z is up; the free surface is z = --surface."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("grft ") + GRFT_VERSION);

  ShapeOptions so;
  ModelOptions mo;
  PlaceOptions po;
  bool reference = false, json = false;
  std::string edges_out, out;

  auto* force = app.add_subcommand("force", "Force and torque on one long intruder at one depth");
  add_shape_options(force, so);
  add_model_options(force, mo);
  add_place_options(force, po, true);
  Body3DOptions bo;
  add_body_options(force, bo);
  force->add_flag("--reference", reference, "integrate the exact outline by adaptive quadrature instead of the mesh");
  force->add_flag("--json", json, "print a JSON object {Fx, Fz, My, ..., inputs}");
  double tolerance = 0.0;
  force->add_option("--tolerance", tolerance,
                    "pick the cheapest resolution (2D: segments; 3D --body: segments, or cells for a box) whose "
                    "estimated relative error of |F| is below this");
  force->add_option("--edges", edges_out,
                    "write per-edge contributions (2D), or per-element forces of a 3D body, to this CSV file");

  double from = kNaN, to = kNaN, step = kNaN;
  std::vector<double> depths;
  auto* sweep = app.add_subcommand("sweep-depth", "Force against depth of the centre, as CSV");
  add_shape_options(sweep, so);
  add_model_options(sweep, mo);
  add_place_options(sweep, po, false);
  sweep->add_option("--from", from, "first depth (m)");
  sweep->add_option("--to", to, "last depth (m)");
  sweep->add_option("--step", step, "depth step (m)");
  sweep->add_option("--depths", depths, "explicit list of depths (m), instead of --from/--to/--step")->delimiter(',');
  sweep->add_flag("--reference", reference, "use the quadrature reference instead of the mesh");
  sweep->add_option("--tolerance", tolerance, "pick the resolution per depth for this relative error of |F|");
  sweep->add_option("-o,--output", out, "write the CSV here (default: standard output)");

  double size = 0.0254, rlength = 0.10, rdepth = 0.04;
  int rres = 256;
  auto* rods = app.add_subcommand("rods", "The paper's three rods: drag and lift, and lift against depth");
  add_model_options(rods, mo);
  rods->add_option("--size", size, "cross-section diameter / side (m)")->capture_default_str();
  rods->add_option("--length", rlength, "rod length (m)")->capture_default_str();
  rods->add_option("--depth", rdepth, "depth of the centre (m)")->capture_default_str();
  rods->add_option("--resolution", rres, "segments per full turn")->capture_default_str();

  auto* meshcmd = app.add_subcommand("mesh", "Check 3D surface meshes");
  meshcmd->require_subcommand(1);
  std::string mfile, mwrite;
  MeshOptions mopts;
  bool mjson = false;
  auto* mcheck = meshcmd->add_subcommand(
      "check", "Read a mesh, report each piece and every defect with where it is, make the repairs asked for");
  mcheck->add_option("file", mfile, "STL, OBJ, OFF or PLY file")->required();
  add_mesh_options(mcheck, mopts);
  mcheck->add_option("--write", mwrite, "write the repaired body here (.stl binary, .obj or .off; atomically)");
  mcheck->add_flag("--json", mjson, "print the report as JSON (keys in docs/meshes.md)");
  mcheck->add_flag("--progress", mopts.load.progress, "progress lines on stderr");

  auto* table = app.add_subcommand("table", "Show, check, convert and generate plate stress tables");
  table->require_subcommand(1);
  std::string tin, tout;
  double tstep = 1.0;
  auto* tshow = table->add_subcommand("show", "Check a table and print its metadata and a summary");
  tshow->add_option("file", tin, "table CSV")->required();
  auto* tcheck = table->add_subcommand("check", "Check a table; exit 0 if valid, else print the problem");
  tcheck->add_option("file", tin, "table CSV")->required();
  auto* tconv = table->add_subcommand("convert", "Resample a table onto a uniform alpha grid and rewrite it");
  tconv->add_option("file", tin, "input table CSV")->required();
  tconv->add_option("-o,--output", tout, "output CSV")->required();
  tconv->add_option("--step", tstep, "alpha step (deg)")->capture_default_str();
  WedgeParameters wp = WedgeParameters::ding2011();
  double w_psi = 44, w_rep = 13, w_vp = 97;
  auto* twedge = table->add_subcommand("wedge", "Generate a table from the paper's wedge model");
  twedge->add_option("-o,--output", tout, "output CSV")->required();
  twedge->add_option("--step", tstep, "alpha step (deg)")->capture_default_str();
  twedge->add_option("--c", wp.c_N, "weight scale c in W = c sin(alpha) (N)")->capture_default_str();
  twedge->add_option("--flow-angle", w_psi, "mean flow angle psi (deg)")->capture_default_str();
  twedge->add_option("--repose-angle", w_rep, "angle of repose, the paper's gamma (deg)")->capture_default_str();
  twedge->add_option("--alpha-vp", w_vp, "virtual-plane angle alpha_vp (deg)")->capture_default_str();
  twedge->add_option("--plate-length", wp.plate_length_m, "plate length l (m)")->capture_default_str();
  twedge->add_option("--plate-width", wp.plate_width_m, "plate width w (m)")->capture_default_str();
  twedge->add_option("--depth", wp.depth_m, "reference depth d of the table (m)")->capture_default_str();
  twedge->add_option("--mu-pi", wp.mu_pi, "particle-intruder friction for the default mu_eff curve")
      ->capture_default_str();
  double li_zeta = Li2013::kZetaGlassBeads, li_depth = 0.04;
  auto* tli = table->add_subcommand("li2013", "Generate a table from Li et al. 2013 (horizontal motion)");
  tli->add_option("-o,--output", tout, "output CSV")->required();
  tli->add_option("--step", tstep, "alpha step (deg)")->capture_default_str();
  tli->add_option("--zeta", li_zeta, "medium scale zeta (N/m^3)")->capture_default_str();
  tli->add_option("--depth", li_depth, "reference depth d of the table (m)")->capture_default_str();

  bool tfit_json = false, tfit_lead = false;
  auto* tfit = table->add_subcommand(
      "fit-li2013", "Fit Li 2013's nine-term form and zeta to a generic table; compare its shape with Li's");
  tfit->add_option("file", tin, "generic table CSV (grft dem generic-sweep)")->required();
  tfit->add_flag("--leading", tfit_lead, "fit the leading-face columns instead of the whole plate");
  tfit->add_flag("--json", tfit_json, "print JSON");

  int tcoarse_every = 2;
  auto* tcoarse = table->add_subcommand(
      "coarsen-check", "How a generic table's interpolation error compares with its own statistical error on a "
                       "coarser grid: keep every K-th node, interpolate the dropped ones");
  tcoarse->add_option("file", tin, "generic table CSV with errors (grft dem generic-sweep)")->required();
  tcoarse->add_option("--every", tcoarse_every, "keep every K-th node in beta and gamma (K >= 2; 1: no coarsening, "
                                              "with --against)")->capture_default_str();
  std::vector<std::string> tcoarse_against;
  tcoarse->add_option("--against", tcoarse_against,
                      "also interpolate the whole table at the measured points of these files (a finer table, or "
                      "a sweep's OUT.probes.csv) that are not its nodes")
      ->check(CLI::ExistingFile);

  grft::cli::add_dem_commands(app);

  if (argc > 1 && argv[1][0] != '-') {
    const std::string c = argv[1];
    if (c != "force" && c != "sweep-depth" && c != "rods" && c != "table" && c != "mesh" && c != "dem") {
      std::cerr << "grft: error: unknown command '" << c
                << "'; expected force, sweep-depth, rods, table, mesh or dem (see grft --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string msg = e.what();
    for (char& c : msg)
      if (c == '\n') c = ' ';
    std::cerr << "grft: error: " << msg << " (see grft --help)\n";
    return 2;
  }

  try {
    int dem_rc = 0;
    if (grft::cli::run_dem_commands(dem_rc)) return dem_rc;
    if (tolerance != 0.0) {
      require_positive(tolerance, "--tolerance");
      require(tolerance < 1.0, "--tolerance must be below 1 (a relative error)");
      if (reference) throw InputError("--tolerance and --reference exclude each other");
    }
    const Method how{so.resolution, reference, tolerance};
    if (*force) {
      if (bo.active()) {
        refuse_group(force, kGroup2D, {}, " is a 2D shape option; it does not apply to --mesh/--body");
        if (reference) throw InputError("--reference is a 2D option");
        return cmd_force3d(bo, mo, po, json, tolerance, edges_out);
      }
      if (!bo.vtk.empty()) throw InputError("--vtk needs a 3D body (--mesh or --body)");
      // The 2D engine reads the motion (--velocity, --omega) of the 3D group, nothing else of it.
      refuse_group(force, kGroup3D, {"--velocity", "--omega"},
                   " is a 3D body option; it does not apply to a 2D shape (--shape), which takes the 2D options "
                   "(force --help)");
      return cmd_force(so, mo, po, how, json, edges_out, bo.velocity, bo.omega);
    }
    if (*mcheck) return cmd_mesh_check(mfile, load_options(mopts), mwrite, mjson);
    if (*sweep) return cmd_sweep(so, mo, po, how, depth_list(from, to, step, depths), out);
    if (*rods) return cmd_rods(mo, size, rlength, rdepth, rres);
    // A table by its path, or a shipped one by its name under data/ (tables/...).
    const std::string tname = tin;
    tin = find_data_file(tin);
    if (*tfit) return cmd_fit_li2013(tin, tfit_lead, tfit_json);
    if (*tcoarse) return cmd_coarsen_check(tin, tcoarse_every, tcoarse_against);
    if (*tshow) {
      print_table_summary(PlateTable::read_csv(tin), tname);
      return 0;
    }
    if (*tcheck && parse_model_name(tin).kind == LawKind::generic) {
      const GenericTable t = GenericTable::read_csv(tin);
      std::cout << tname << ": ok (generic table, " << t.betas_deg().size() << " x " << t.gammas_deg().size()
                << " nodes in beta, gamma, source " << t.metadata().get("source") << ")\n";
      return 0;
    }
    if (*tcheck) {
      const PlateTable t = PlateTable::read_csv(tin);
      std::cout << tname << ": ok (" << t.rows().size() << " rows, source " << t.metadata().get("source") << ")\n";
      return 0;
    }
    if (*tconv) {
      resampled(PlateTable::read_csv(tin), tstep).write_csv(tout);
      std::cout << "wrote " << tout << '\n';
      return 0;
    }
    if (*twedge) {
      for (auto [v, n] : {std::pair{w_psi, "--flow-angle"}, {w_rep, "--repose-angle"}, {w_vp, "--alpha-vp"}})
        require_finite(v, n);
      wp.flow_angle = deg2rad(w_psi);
      wp.repose_angle = deg2rad(w_rep);
      wp.alpha_vp = deg2rad(w_vp);
      const WedgeModel model(wp);
      std::cerr << model.validity_report() << '\n';
      model.to_table(tstep).write_csv(tout);
      std::cout << "wrote " << tout << '\n';
      return 0;
    }
    if (*tli) {
      Li2013(li_zeta).to_table(li_depth, tstep).write_csv(tout);
      std::cout << "wrote " << tout << '\n';
      return 0;
    }
  } catch (const InputError& e) {
    std::cerr << "grft: error: " << e.what() << '\n';
    return 2;
  } catch (const DomainError& e) {
    // Asked where the model does not apply (a singular wedge parameter set, the plate table
    // moved vertically): the request is what has to change, so bad input, as the docs say.
    std::cerr << "grft: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "grft: error: " << e.what() << '\n';
    return 1;
  }
  return 2;
}
