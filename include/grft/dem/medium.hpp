#pragma once
/// \file dem/medium.hpp
/// A granular medium for the DEM, read from a JSON file: the grains (sizes, density), the
/// contact law (dem/contact.hpp) and gravity, with its name and source carried into every
/// table's provenance. docs/dem.md ("The medium file") documents the format; data/media/ holds
/// the presets.
///
/// {
///   "name": "glass beads, Ding, Gravish & Goldman 2011",
///   "source": "PRL 106, 028001 (2011), Experiment and simulation",
///   "grains": {
///     "diameters_m": [0.003, 0.0034], "number_fractions": [0.5, 0.5],   (or "mass_fractions";
///                                        one diameter: a single size; up to 20 sizes, a
///                                        sieve analysis: GrainSpec's classes)
///     or "diameter_range_m": [0.0028, 0.0034],  (uniform by number; instead of diameters_m)
///     "density_kg_m3": 2470
///   },
///   "contact": {
///     "normal": "hertz",                      (optional, the default; or "hooke": F_n = k delta +
///                                             G_n delta_dot, stiffness_k in N/m, damping_gn in kg/s)
///     "stiffness_k": 2e6,                     (kg s^-2 m^-1/2), or instead
///     "youngs_modulus_Pa": 6.3e10, "poisson_ratio": 0.23,  (Hertz per pair, contact.hpp)
///     "damping_gn": 15,                       (kg s^-1 m^-1/2), or instead
///     "restitution": {"value": 0.92, "at_speed_m_s": 0.4},
///     "friction_grain_grain": 0.1, "friction_grain_intruder": 0.27,
///     "slip_speed_m_s": 0.005,                (optional; the Coulomb regularisation speed)
///     "rolling_resistance": 0.05,             (optional; mu_r of the constant directional torque
///                                             model, contact.hpp; default 0, free rolling)
///     "tangential": "regularised-coulomb"     (optional, the default; or "history-spring", with
///     "tangential_stiffness_ratio": 0.857     optional: k_t over the normal tangent stiffness;
///                                             default Mindlin's 2 (1 - nu) / (2 - nu), nu = 0.25
///                                             or the material's)
///   },
///   "gravity_m_s2": 9.81                      (optional)
/// }
/// Every key is checked: an unknown key, a missing one, a wrong type or a value out of range
/// is refused with an InputError naming the file, the key and what was expected.
#include <limits>
#include <string>

#include "grft/dem/contact.hpp"
#include "grft/dem/world.hpp"

namespace grft::dem {

struct DemMedium {
  std::string name, source;
  std::string file;        ///< where it was read from ("" if built in code)
  GrainSpec grains;
  ContactLaw law;
  double gravity = 9.81;   ///< m/s^2
  /// If the damping was given as a restitution: the target and its impact speed (G_n was
  /// solved for it, for a head-on collision of two grains of the mean diameter); else NaN.
  double restitution = std::numeric_limits<double>::quiet_NaN();
  double restitution_speed = std::numeric_limits<double>::quiet_NaN();
  /// `key: value` lines for a table's provenance (medium_name, medium_source, medium_file, and
  /// how the damping was set).
  std::string provenance() const;
};

/// The paper's glass beads (today's defaults: DemMedium{} with its name and source set).
DemMedium glass_beads_ding2011();

/// Reads and validates a medium file (the format above).
DemMedium read_medium(const std::string& path);
/// The same from text; `name` is used in messages.
DemMedium parse_medium(const std::string& json_text, const std::string& name);

/// G_n giving restitution e in a head-on collision of effective mass m_eff at speed v under
/// `law` (its k; its gn ignored), from the ODE reference collide_ode, by bisection to 1e-6 in e.
/// Throws InputError unless 0 < e <= 1 (e = 1: G_n = 0) or if e is below what the law reaches.
double damping_for_restitution(const ContactLaw& law, double m_eff, double e, double v);

}  // namespace grft::dem
