#include "grft/dem/checkpoint.hpp"

#include <cmath>
#include <cstring>
#include <ostream>
#include <vector>

#include "grft/io.hpp"

namespace grft::dem {

namespace {
// Version 2 adds five scalars (periodic in y: 1, walls in y: 0; the contact law's Young's
// modulus and Poisson's ratio, 0 for the paper's k; the tangential law, 1 for the history
// spring, and its stiffness ratio); version 1 files (20 scalars, always periodic, the paper's
// law) are still read. Version 3 adds the rolling resistance (version 1 and 2 files: 0);
// version 4 the grain classes after the scalars (a uint64 count K, then K diameters and K
// number fractions; K = 0 for one or two sizes or a range); version 5 a scalar for the normal
// law (1: Hooke's, 0: Hertz's; earlier files: Hertz's). The springs themselves are not stored:
// a bed is saved at rest.
constexpr char kMagic[8] = {'G', 'R', 'F', 'T', 'D', 'E', 'M', '5'};
constexpr std::size_t kScalars = 27;
constexpr std::size_t kArrays = 11;

template <class T>
void put(std::string& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
}  // namespace

std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
  return h;
}

void write_checkpoint(const std::string& path, const World& w, const BedInfo& info) {
  require(info.seed <= (1ULL << 53), "write_checkpoint: the seed must be at most 2^53 (stored as a double)");
  const Grains& g = w.grains();
  const std::uint64_t n = g.size();
  std::string s(kMagic, 8);
  put(s, n);
  const Box& b = w.box();
  const GrainSpec& sp = w.spec();
  const ContactLaw& l = w.law();
  const Numerics& nu = w.numerics();
  const double sc[kScalars] = {b.lx, b.ly, sp.d_small, sp.d_large, sp.density, sp.uniform ? -1.0 : sp.fraction_small,
                               l.k, l.gn, l.mu_pp, l.mu_pi, l.slip_speed,
                               nu.impact_speed, nu.dt_safety, nu.skin, nu.max_overlap,
                               w.time(), w.gravity(), info.surface_z, info.bulk_fraction,
                               static_cast<double>(info.seed), b.periodic_y ? 1.0 : 0.0, l.youngs_modulus,
                               l.poisson_ratio, l.history ? 1.0 : 0.0, l.tangential_ratio, l.mu_roll,
                               l.hooke ? 1.0 : 0.0};
  s.append(reinterpret_cast<const char*>(sc), sizeof sc);
  const std::uint64_t nk = sp.class_diameters.size();
  put(s, nk);
  for (const auto* v : {&sp.class_diameters, &sp.class_fractions})
    if (nk > 0) s.append(reinterpret_cast<const char*>(v->data()), nk * sizeof(double));
  if (n > 0) {
    for (const auto* v : {&g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz, &g.r, &g.m})
      s.append(reinterpret_cast<const char*>(v->data()), v->size() * sizeof(double));
    s.append(reinterpret_cast<const char*>(g.id.data()), g.id.size() * sizeof(std::int32_t));
  }
  put(s, fnv1a64(s.data(), s.size()));
  write_file_atomic(path, [&](std::ostream& o) { o.write(s.data(), static_cast<std::streamsize>(s.size())); });
}

World read_checkpoint(const std::string& path, BedInfo& info, int threads) {
  return parse_checkpoint(read_file(path), path, info, threads);
}

World parse_checkpoint(const std::string& s, const std::string& path, BedInfo& info, int threads) {
  auto fail = [&](const std::string& why) { throw InputError(path + ": not a valid grft DEM checkpoint: " + why); };
  if (s.size() < 16 || std::memcmp(s.data(), kMagic, 7) != 0) fail("missing the GRFTDEM magic bytes");
  if (s[7] < '1' || s[7] > '5') fail(std::string("version '") + s[7] + "' is not supported (expected 1 to 5)");
  const std::size_t scalars = s[7] == '1' ? 20 : s[7] == '2' ? 25 : s[7] < '5' ? 26 : kScalars;
  std::uint64_t n;
  std::memcpy(&n, s.data() + 8, 8);
  if (n > 100000000ULL) fail("grain count " + std::to_string(n) + " is implausible (> 1e8)");
  // Version 4: the grain classes follow the scalars.
  std::uint64_t nk = 0;
  std::size_t classes_bytes = 0;
  if (s[7] >= '4') {
    if (s.size() < 16 + scalars * 8 + 8) fail("truncated before its grain classes");
    std::memcpy(&nk, s.data() + 16 + scalars * 8, 8);
    if (nk > 1000) fail("grain class count " + std::to_string(nk) + " is implausible (> 1000)");
    classes_bytes = 8 + 16 * nk;
  }
  const std::size_t expect = 16 + scalars * 8 + classes_bytes + n * (kArrays * 8 + 4) + 8;
  if (s.size() != expect)
    fail("size " + std::to_string(s.size()) + " bytes, expected " + std::to_string(expect) + " for " +
         std::to_string(n) + " grains (truncated or padded)");
  std::uint64_t stored;
  std::memcpy(&stored, s.data() + s.size() - 8, 8);
  if (fnv1a64(s.data(), s.size() - 8) != stored) fail("checksum mismatch (the file is corrupted)");
  double sc[kScalars] = {};
  sc[20] = 1.0;  // version 1: periodic, the paper's law
  sc[24] = ContactLaw{}.tangential_ratio;
  std::memcpy(sc, s.data() + 16, scalars * 8);
  std::vector<double> class_d(nk), class_f(nk);
  if (nk > 0) {
    std::memcpy(class_d.data(), s.data() + 16 + scalars * 8 + 8, nk * 8);
    std::memcpy(class_f.data(), s.data() + 16 + scalars * 8 + 8 + nk * 8, nk * 8);
  }
  const char* p = s.data() + 16 + scalars * 8 + classes_bytes;
  Grains g;
  g.resize(n);
  if (n > 0) {  // memcpy with a null pointer (an empty vector's data) is undefined even for 0 bytes
    for (auto* v : {&g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz, &g.r, &g.m}) {
      std::memcpy(v->data(), p, n * 8);
      p += n * 8;
    }
    std::memcpy(g.id.data(), p, n * 4);
  }
  for (double v : sc)
    if (!std::isfinite(v)) fail("a parameter is not finite");
  if (sc[20] != 0.0 && sc[20] != 1.0) fail("the periodic-y flag is neither 0 nor 1");
  Box box{sc[0], sc[1], sc[20] == 1.0};
  GrainSpec spec{sc[2], sc[3], sc[4], sc[5] == -1.0 ? 0.5 : sc[5], sc[5] == -1.0, class_d, class_f};
  if (sc[23] != 0.0 && sc[23] != 1.0) fail("the tangential-law flag is neither 0 nor 1");
  if (sc[26] != 0.0 && sc[26] != 1.0) fail("the normal-law flag is neither 0 nor 1");
  ContactLaw law{sc[6], sc[7], sc[8], sc[9], sc[10], sc[21], sc[22], sc[23] == 1.0, sc[24], sc[25]};
  law.hooke = sc[26] == 1.0;
  Numerics num{sc[11], sc[12], sc[13], sc[14], threads};
  info.surface_z = sc[17];
  info.bulk_fraction = sc[18];
  // The seed is stored as a double: an integer in [0, 2^53] (write_checkpoint enforces it).
  if (!(sc[19] >= 0.0 && sc[19] <= 9007199254740992.0 && sc[19] == std::floor(sc[19])))
    fail("the seed is not an integer in [0, 2^53]");
  info.seed = static_cast<std::uint64_t>(sc[19]);
  try {
    World w(box, spec, law, num, std::move(g));
    w.set_gravity(sc[16]);
    w.set_time(sc[15]);
    return w;
  } catch (const InputError& e) {
    fail(e.what());
  }
  throw InputError(path);  // not reached
}

}  // namespace grft::dem
