#include "grft/dem/medium.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "grft/error.hpp"
#include "grft/io.hpp"
#include "grft/angles.hpp"

namespace grft::dem {

namespace {
using grft::kPi;  // grft/angles.hpp
using nlohmann::json;

class Reader {
 public:
  explicit Reader(std::string name) : name_(std::move(name)) {}
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(name_ + ": medium " + where + ": " + what);
  }
  // Refuses keys other than `known` in object `o` (at `where`).
  void only(const json& o, const std::string& where, const std::set<std::string>& known) const {
    if (!o.is_object()) fail(where, "must be a JSON object");
    for (auto it = o.begin(); it != o.end(); ++it)
      if (!known.count(it.key())) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(where, "unknown key '" + it.key() + "' (known: " + list + ")");
      }
  }
  double number(const json& o, const std::string& key, const std::string& where) const {
    if (!o.contains(key)) fail(where, "missing '" + key + "'");
    const json& v = o.at(key);
    if (!v.is_number()) fail(where + "." + key, "must be a number, got " + v.dump());
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(where + "." + key, "must be finite");
    return x;
  }
  std::vector<double> numbers(const json& o, const std::string& key, const std::string& where) const {
    const json& v = o.at(key);
    if (!v.is_array() || v.empty()) fail(where + "." + key, "must be a non-empty array of numbers");
    std::vector<double> out;
    for (const auto& e : v) {
      if (!e.is_number() || !std::isfinite(e.get<double>()))
        fail(where + "." + key, "must hold finite numbers, got " + e.dump());
      out.push_back(e.get<double>());
    }
    return out;
  }
  std::string text(const json& o, const std::string& key, const std::string& where) const {
    const json& v = o.at(key);
    if (!v.is_string()) fail(where + "." + key, "must be a string");
    return v.get<std::string>();
  }

 private:
  std::string name_;
};

double sphere_volume(double d) { return kPi / 6.0 * d * d * d; }
}  // namespace

std::string DemMedium::provenance() const {
  std::ostringstream s;
  s << "medium_name: " << name << "\nmedium_source: " << source << "\n";
  if (!file.empty()) s << "medium_file: " << file << "\n";
  if (std::isfinite(restitution))
    s << "medium_damping: G_n " << format_double(law.gn) << " solved for restitution " << format_double(restitution)
      << " at " << format_double(restitution_speed) << " m/s (two grains of the mean diameter, head on)\n";
  return s.str();
}

DemMedium glass_beads_ding2011() {
  DemMedium m;
  m.name = "glass beads (Ding, Gravish & Goldman 2011)";
  m.source = "Ding, Gravish & Goldman, PRL 106, 028001 (2011), Experiment and simulation";
  return m;
}

double damping_for_restitution(const ContactLaw& law, double m_eff, double e, double v) {
  require(std::isfinite(e) && e > 0.0 && e <= 1.0, "restitution must be in (0, 1], got " + format_double(e));
  require_positive(m_eff, "restitution: effective mass");
  require(std::isfinite(v) && v > 0.0 && v <= 10.0, "restitution: the impact speed must be in (0, 10] m/s");
  ContactLaw l = law;
  auto rest = [&](double gn) {
    l.gn = gn;
    return collide_ode(l, m_eff, v).restitution;
  };
  if (e == 1.0) return 0.0;
  double lo = 0.0, hi = 1.0;
  while (rest(hi) > e) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e9)
      throw InputError("restitution " + format_double(e) + " at " + format_double(v) +
                       " m/s is below what the contact law's damping reaches (G_n > 1e9); raise the restitution");
  }
  for (int it = 0; it < 100 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double r = rest(mid);
    if (std::abs(r - e) < 1e-6) return mid;
    (r > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

DemMedium parse_medium(const std::string& text, const std::string& name) {
  const Reader R(name);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(name + ": not valid JSON (" + e.what() + ")");
  }
  R.only(j, "file", {"name", "source", "grains", "contact", "gravity_m_s2"});
  DemMedium m;
  m.file = name;
  if (!j.contains("name") || !j.contains("source"))
    R.fail("file", "needs 'name' and 'source' (where its parameters come from: a citation)");
  m.name = R.text(j, "name", "file");
  m.source = R.text(j, "source", "file");
  if (j.contains("gravity_m_s2")) m.gravity = R.number(j, "gravity_m_s2", "file");
  if (!(m.gravity > 0.0 && m.gravity <= 100.0)) R.fail("gravity_m_s2", "must be in (0, 100] m/s^2");
  // Grains.
  if (!j.contains("grains")) R.fail("file", "missing 'grains'");
  const json& g = j.at("grains");
  R.only(g, "grains", {"diameters_m", "number_fractions", "mass_fractions", "diameter_range_m", "density_kg_m3"});
  m.grains.density = R.number(g, "density_kg_m3", "grains");
  if (g.contains("diameter_range_m") == g.contains("diameters_m"))
    R.fail("grains", "give either 'diameters_m' (with fractions) or 'diameter_range_m' (uniform by number)");
  if (g.contains("diameter_range_m")) {
    if (g.contains("number_fractions") || g.contains("mass_fractions"))
      R.fail("grains", "a diameter_range_m is uniform by number and takes no fractions");
    const auto r = R.numbers(g, "diameter_range_m", "grains");
    if (r.size() != 2 || !(r[0] > 0.0 && r[1] > r[0]))
      R.fail("grains.diameter_range_m", "must be [d_min, d_max] with 0 < d_min < d_max (m)");
    m.grains.d_small = r[0];
    m.grains.d_large = r[1];
    m.grains.uniform = true;
  } else {
    auto d = R.numbers(g, "diameters_m", "grains");
    if (d.empty() || d.size() > 20)
      R.fail("grains.diameters_m", "give 1 to 20 diameters (or a diameter_range_m); got " + std::to_string(d.size()));
    for (double x : d)
      if (!(x > 0.0)) R.fail("grains.diameters_m", "diameters must be > 0 m");
    if (g.contains("number_fractions") && g.contains("mass_fractions"))
      R.fail("grains", "give number_fractions or mass_fractions, not both");
    const std::size_t n = d.size();
    const std::string count = n == 2 ? "two" : std::to_string(n);
    std::vector<double> f(n, 1.0);
    if (n == 1) {
      if (g.contains("number_fractions") || g.contains("mass_fractions"))
        R.fail("grains", "one size takes no fractions");
    } else {  // by number (mass fractions converted: n_k proportional to m_k / d_k^3), ascending in size
      if (!g.contains("number_fractions") && !g.contains("mass_fractions"))
        R.fail("grains", count + " sizes need number_fractions or mass_fractions");
      const std::string key = g.contains("number_fractions") ? "number_fractions" : "mass_fractions";
      f = R.numbers(g, key, "grains");
      double sum = 0.0;
      for (double x : f) sum += x;
      if (f.size() != n || std::any_of(f.begin(), f.end(), [](double x) { return !(x >= 0.0); }) ||
          std::abs(sum - 1.0) > 1e-9)
        R.fail("grains." + key, "must be " + count + " fractions >= 0 summing to 1, one per diameter");
      if (key == "mass_fractions") {
        double t = 0.0;
        for (std::size_t k = 0; k < n; ++k) t += f[k] / sphere_volume(d[k]);
        for (std::size_t k = 0; k < n; ++k) f[k] = f[k] / sphere_volume(d[k]) / t;
      }
      std::vector<std::size_t> order(n);
      for (std::size_t k = 0; k < n; ++k) order[k] = k;
      std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return d[x] < d[y]; });
      std::vector<double> ds(n), fs(n);
      for (std::size_t k = 0; k < n; ++k) {
        ds[k] = d[order[k]];
        fs[k] = f[order[k]];
      }
      d = ds;
      f = fs;
    }
    m.grains.d_small = d.front();
    m.grains.d_large = d.back();
    if (n > 2) {  // classes (a sieve analysis)
      m.grains.class_diameters = d;
      m.grains.class_fractions = f;
    } else {
      m.grains.fraction_small = n == 2 ? f[0] : 1.0;
    }
  }
  try {
    m.grains.validate();
  } catch (const InputError& e) {
    R.fail("grains", e.what());
  }
  // Contact law.
  if (!j.contains("contact")) R.fail("file", "missing 'contact'");
  const json& c = j.at("contact");
  R.only(c, "contact", {"stiffness_k", "youngs_modulus_Pa", "poisson_ratio", "damping_gn", "restitution",
                        "friction_grain_grain", "friction_grain_intruder", "slip_speed_m_s", "tangential",
                        "tangential_stiffness_ratio", "rolling_resistance", "normal"});
  // A two-way choice of the law: the key's value (`first` if absent), refused unless one of the two.
  auto second_of = [&](const char* key, const std::string& first, const std::string& second, const std::string& what) {
    const std::string v = c.contains(key) ? R.text(c, key, "contact") : first;
    if (v != first && v != second) R.fail(std::string("contact.") + key, "'" + v + "' is not a " + what);
    return v == second;
  };
  m.law.hooke = second_of("normal", "hertz", "hooke",
                          "normal law grft's DEM has: 'hertz' (the paper's, the default) or 'hooke' (linear spring and "
                          "dashpot: stiffness_k in N/m, damping_gn in kg/s; dem/contact.hpp)");
  m.law.history = second_of("tangential", "regularised-coulomb", "history-spring",
                            "tangential law grft's DEM has: 'regularised-coulomb' (the paper's, the default) or "
                            "'history-spring' (Cundall-Strack with a Coulomb cap; dem/contact.hpp)");
  if (c.contains("tangential_stiffness_ratio")) {
    if (!m.law.history) R.fail("contact.tangential_stiffness_ratio", "is for \"tangential\": \"history-spring\"");
    m.law.tangential_ratio = R.number(c, "tangential_stiffness_ratio", "contact");
  }
  if (c.contains("stiffness_k") == c.contains("youngs_modulus_Pa"))
    R.fail("contact", "give either 'stiffness_k' (the paper's one Hertz constant) or 'youngs_modulus_Pa' with "
                      "'poisson_ratio' (Hertz per pair from the material)");
  if (c.contains("stiffness_k")) {
    if (c.contains("poisson_ratio"))
      R.fail("contact", "'poisson_ratio' goes with 'youngs_modulus_Pa', not 'stiffness_k'");
    m.law.k = R.number(c, "stiffness_k", "contact");
  } else {
    if (m.law.hooke)
      R.fail("contact.youngs_modulus_Pa", "gives Hertz's stiffness; the Hookean law (\"normal\": \"hooke\") takes "
                                          "'stiffness_k' in N/m");
    m.law.youngs_modulus = R.number(c, "youngs_modulus_Pa", "contact");
    m.law.poisson_ratio = R.number(c, "poisson_ratio", "contact");
    // Mindlin's ratio of the material, unless given.
    if (m.law.history && !c.contains("tangential_stiffness_ratio"))
      m.law.tangential_ratio = 2.0 * (1.0 - m.law.poisson_ratio) / (2.0 - m.law.poisson_ratio);
    if (!(m.law.youngs_modulus > 0.0)) R.fail("contact.youngs_modulus_Pa", "must be > 0 Pa");
    // k reports the small-small pair's stiffness (and keeps validate's k > 0).
    m.law.k = m.law.e_star_43(false) * std::sqrt(0.25 * m.grains.d_small);
  }
  m.law.mu_pp = R.number(c, "friction_grain_grain", "contact");
  m.law.mu_pi = R.number(c, "friction_grain_intruder", "contact");
  if (c.contains("slip_speed_m_s")) m.law.slip_speed = R.number(c, "slip_speed_m_s", "contact");
  if (c.contains("rolling_resistance")) m.law.mu_roll = R.number(c, "rolling_resistance", "contact");
  if (c.contains("damping_gn") == c.contains("restitution"))
    R.fail("contact", "give either 'damping_gn' or 'restitution' ({\"value\": e, \"at_speed_m_s\": v})");
  if (c.contains("damping_gn")) {
    m.law.gn = R.number(c, "damping_gn", "contact");
  } else {
    const json& r = c.at("restitution");
    R.only(r, "contact.restitution", {"value", "at_speed_m_s"});
    m.restitution = R.number(r, "value", "contact.restitution");
    m.restitution_speed = R.number(r, "at_speed_m_s", "contact.restitution");
    m.law.gn = 0.0;
    try {
      m.law.validate();
      const double dm = m.grains.mean_diameter();
      ContactLaw pair = m.law;  // the mean pair's stiffness (the material law's differs by pair)
      pair.k = m.law.pair_k(0.5 * dm, 0.5 * dm);
      m.law.gn = damping_for_restitution(pair, 0.5 * m.grains.mass(dm), m.restitution, m.restitution_speed);
    } catch (const InputError& e) {
      R.fail("contact.restitution", e.what());
    }
  }
  try {
    m.law.validate();
  } catch (const InputError& e) {
    R.fail("contact", e.what());
  }
  return m;
}

DemMedium read_medium(const std::string& path) { return parse_medium(read_file(path), path); }

}  // namespace grft::dem
