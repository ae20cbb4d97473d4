#pragma once
// Internal to src/dem: what the exports to other DEM engines (lammps.cpp, liggghts.cpp) share —
// directories, the scene file's `key: value` lines, one atom type per grain size, the engines'
// data file of the grains, and the "Loop time" lines of their logs. Not installed.
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "grft/angles.hpp"
#include "grft/dem/world.hpp"
#include "grft/error.hpp"
#include "grft/io.hpp"

namespace grft::dem::engine {

inline bool exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

inline void make_dir(const std::string& d) {
  if (!exists(d)) require(::mkdir(d.c_str(), 0755) == 0, "cannot create the directory " + d);
}

/// Full precision, as the decks and scene files carry every number.
inline std::string num(double x) {
  std::ostringstream s;
  s << std::setprecision(17) << x;
  return s.str();
}

/// `key: value` lines into a map; later keys win.
inline std::map<std::string, std::string> parse_keys(const std::string& text) {
  std::map<std::string, std::string> m;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto c = line.find(": ");
    if (c == std::string::npos) continue;
    m[trim(line.substr(0, c))] = trim(line.substr(c + 2));
  }
  return m;
}

inline double key_number(const std::map<std::string, std::string>& m, const std::string& key, const std::string& file,
                         const std::string& writer) {
  const auto it = m.find(key);
  require(it != m.end(), file + ": missing key '" + key + "' (was it written by " + writer + "?)");
  double x = 0;
  require(parse_double(it->second, x) && std::isfinite(x), file + ": key '" + key + "' is not a number: " + it->second);
  return x;
}

/// Distinct grain radii, ascending: the engines' atom types 1..n.
inline std::vector<double> radii(const Grains& g) {
  std::vector<double> r(g.r.begin(), g.r.end());
  std::sort(r.begin(), r.end());
  r.erase(std::unique(r.begin(), r.end()), r.end());
  return r;
}

inline int type_of(const std::vector<double>& rs, double r) {
  return static_cast<int>(std::lower_bound(rs.begin(), rs.end(), r) - rs.begin()) + 1;
}

/// The grains as a LAMMPS/LIGGGHTS data file (atom style sphere / granular: id type diameter
/// density x y z; then velocities and spins), box [0, lx] x [0, ly] x [0, zhi], `types` atom
/// types (the grain sizes first), written atomically.
inline void write_data(const std::string& path, const World& w, const std::vector<double>& rs, std::size_t types,
                       double zhi, const std::string& writer) {
  const Grains& g = w.grains();
  write_file_atomic(path, [&](std::ostream& o) {
    o << std::setprecision(17);
    o << "LAMMPS data file: grft DEM bed (" << g.size() << " grains, SI units), written by " << writer << "\n\n"
      << g.size() << " atoms\n" << types << " atom types\n\n"
      << "0 " << w.box().lx << " xlo xhi\n0 " << w.box().ly << " ylo yhi\n0 " << zhi << " zlo zhi\n\n"
      << "Atoms # sphere\n\n";
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double d = 2 * g.r[i], rho = g.m[i] / (kPi / 6 * d * d * d);
      o << i + 1 << ' ' << type_of(rs, g.r[i]) << ' ' << d << ' ' << rho << ' ' << g.x[i] << ' ' << g.y[i] << ' '
        << g.z[i] << '\n';
    }
    o << "\nVelocities\n\n";
    for (std::size_t i = 0; i < g.size(); ++i)
      o << i + 1 << ' ' << g.vx[i] << ' ' << g.vy[i] << ' ' << g.vz[i] << ' ' << g.wx[i] << ' ' << g.wy[i] << ' '
        << g.wz[i] << '\n';
  });
}

/// The numeric rows of a whitespace-separated file (lines starting with # are comments), each
/// with `columns` finite numbers (`about` says which, for the message); an InputError names the
/// file and line otherwise.
inline std::vector<std::vector<double>> read_rows(const std::string& path, std::size_t columns,
                                                  const std::string& about) {
  std::istringstream in(read_file(path));
  std::string line;
  int lineno = 0;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::istringstream ls(t);
    std::vector<double> v;
    std::string cell;
    while (ls >> cell) {
      double x = 0;
      require(parse_double(cell, x) && std::isfinite(x),
              path + ":" + std::to_string(lineno) + ": '" + cell + "' is not a finite number");
      v.push_back(x);
    }
    require(v.size() == columns, path + ":" + std::to_string(lineno) + ": expected " + std::to_string(columns) +
                                     " columns (" + about + "), got " + std::to_string(v.size()));
    rows.push_back(std::move(v));
  }
  return rows;
}

/// The runs of a log: "Loop time of X on P procs for S steps with N atoms" lines, summed.
struct LogRuns {
  double seconds = 0, steps = 0;
  int procs = 0;
  long atoms = 0;
  std::string first_line;  ///< the engine's version line
};
inline LogRuns read_log_runs(const std::string& path) {
  LogRuns r;
  if (!exists(path)) return r;
  std::istringstream in(read_file(path));
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (first) r.first_line = trim(line);
    first = false;
    double x = 0, steps = 0, atoms = 0;
    int p = 0;
    if (std::sscanf(line.c_str(), "Loop time of %lf on %d procs for %lf steps with %lf atoms", &x, &p, &steps,
                    &atoms) == 4 &&
        x > 0) {
      r.seconds += x;
      r.steps += steps;
      r.procs = p;
      r.atoms = std::lround(atoms);
    }
  }
  return r;
}

}  // namespace grft::dem::engine
