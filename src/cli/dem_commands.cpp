#include "dem_commands.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "grft/dem/checkpoint.hpp"
#include "grft/dem/generic_sweep.hpp"
#include "grft/dem/intrusion.hpp"
#include "grft/dem/lammps.hpp"
#include "grft/dem/medium.hpp"
#include "grft/dem/sweep.hpp"
#include "grft/dem/wedge_fit.hpp"
#include "grft/plane/integrate2d.hpp"
#include "grft/io.hpp"
#include "grft/dem/liggghts.hpp"
#include "grft/media/medium.hpp"
#include "grft/mesh/mesh_io.hpp"
#include "grft/mesh/polygon_file.hpp"
#include "grft/body/trimesh.hpp"
#include "grft/media/plate_table.hpp"
#include "grft/plane/section.hpp"
#include "grft/media/wedge_model.hpp"
#include "grft/angles.hpp"

namespace grft::cli {

namespace {
using namespace grft::dem;
using grft::kPi;  // grft/angles.hpp

struct DemState {
  CLI::App *generic = nullptr, *calibrate = nullptr;
  std::vector<double> betas, gammas;
  std::vector<std::string> probes;
  double beta_step = 30, gamma_step = 30, settle_pd = 3, window_pd = 6, plate_width_pd = 7.94;
  CLI::App *dem = nullptr, *bed = nullptr, *sweep = nullptr, *intruder = nullptr, *collide = nullptr, *fit = nullptr,
          *lexport = nullptr, *limport = nullptr, *dexport = nullptr, *dimport = nullptr;
  std::string engine;  // dem export: liggghts | lammps
  std::vector<double> alphas;
  double overlap_ref = 0;
  std::string rod;  // export-lammps: a rod scene instead of the plate sweep
  // Scene sizes in PD, as the paper gives them.
  double lx_pd = 64, ly_pd = 5, depth_pd = 26, fraction = 0.62, settle_speed = BedConfig{}.settle_speed;
  std::uint64_t seed = 1;
  // The contact law's options: read only when given (medium()); their help defaults are the
  // library's own, not a copy of them.
  double k = ContactLaw{}.k, gn = ContactLaw{}.gn, mu_pp = ContactLaw{}.mu_pp, mu_pi = ContactLaw{}.mu_pi,
         slip = ContactLaw{}.slip_speed, mu_roll = ContactLaw{}.mu_roll;
  double impact = 0.5, safety = 40, max_overlap = 0.02, sleep_speed = 0, sleep_force = SleepRule{}.force,
         sleep_time = SleepRule{}.time, sleep_margin = SleepRule{}.margin;
  int threads = 2;
  double speed = 0.1, drag_depth_pd = 12.5, travel_pd = 20, length_pd = 31.3;
  double alpha_step = 15;
  std::string out, bed_file;
  bool quiet = false, json = false, paper_bed = false;
  std::string shape = "cylinder";
  double size = 0.0254;
  std::string table, flow, vtk, series;
  std::string elements_file;  // --elements: the force per surface element (CSV)
  double element_size_pd = 1.0;
  double collide_speed = 0.4;
  double alpha = 90;
  int surface_bins = 18;
  // The medium file and the general intrusion.
  std::string medium_file, section_file, mesh_file, mesh_unit;
  double mesh_scale = 1;
  double gravity = DemMedium{}.gravity, height = 0, angle_deg = 0, omega = 0, duration = 0, section_scale = 1;
  std::vector<double> velocity, omega_axis;
  std::vector<std::string> motion;
  bool auto_bed = false, press = false;
  double margin_scale = 1.0;
  bool no_rotation = false;
  CLI::App* active = nullptr;  // the scene command being run (for "was this option given")
  std::optional<DemMedium> medium;  // read once per run (medium())
} S;

bool given(const char* opt) { return S.active && S.active->count(opt) > 0; }

// The medium: the file's (or the paper's glass beads), then each option given on the command
// line; read and checked once per run, every caller gets the same.
const DemMedium& medium() {
  if (S.medium) return *S.medium;
  DemMedium m = S.medium_file.empty() ? glass_beads_ding2011() : read_medium(S.medium_file);
  require(!given("--k") || !m.law.material(),
          "--k sets the paper's one Hertz constant, but the medium " + S.medium_file +
              " gives the stiffness from Young's modulus and Poisson's ratio: change those in the file");
  if (given("--k")) m.law.k = S.k;
  if (given("--gn")) m.law.gn = S.gn;
  if (given("--mu-pp")) m.law.mu_pp = S.mu_pp;
  if (given("--mu-pi")) m.law.mu_pi = S.mu_pi;
  if (given("--slip-speed")) m.law.slip_speed = S.slip;
  if (given("--mu-roll")) m.law.mu_roll = S.mu_roll;
  if (S.no_rotation) m.law.grain_rotation = false;
  if (given("--gravity")) m.gravity = S.gravity;
  m.law.validate();
  S.medium = std::move(m);
  return *S.medium;
}

BedConfig bed_config() {
  BedConfig b;
  b.lx = S.lx_pd * kPD;
  b.ly = S.ly_pd * kPD;
  b.depth = S.depth_pd * kPD;
  if (S.paper_bed) {
    // The paper's bed: 78 PD long, 75 PD wide, 55 PD deep (350,000 grains; y periodic here).
    b.lx = 78 * kPD;
    b.ly = 75 * kPD;
    b.depth = 55 * kPD;
  }
  b.target_fraction = S.fraction;
  b.seed = S.seed;
  b.settle_speed = S.settle_speed;
  const DemMedium m = medium();
  b.grains = m.grains;
  b.law = m.law;
  b.gravity = m.gravity;
  b.numerics.impact_speed = S.impact;
  b.numerics.dt_safety = S.safety;
  b.numerics.max_overlap = S.max_overlap;
  b.numerics.threads = S.threads;
  b.sleep.speed = S.sleep_speed;
  b.sleep.force = S.sleep_force;
  b.sleep.time = S.sleep_time;
  b.sleep.margin = S.sleep_margin;
  b.validate();
  return b;
}

DragConfig drag_config() {
  DragConfig d;
  d.speed = S.speed;
  d.depth = S.drag_depth_pd * kPD;
  d.travel = S.travel_pd * kPD;
  d.length = S.length_pd * kPD;
  d.validate();
  return d;
}

// A run's sleeping grains (docs/dem.md, "Sleeping grains"): its forces are not a full run's.
nlohmann::json sleep_json(const SleepReport& r) {
  if (!r.on) return {{"on", false}};
  return {{"on", true}, {"speed_m_s", r.speed}, {"force_weights", r.force}, {"time_s", r.time},
          {"margin_diameters", r.margin}, {"asleep_fraction_at_end", r.asleep_fraction}, {"wakes", r.wakes}};
}

Progress printer() {
  if (S.quiet) return {};
  auto last = std::make_shared<std::chrono::steady_clock::time_point>();
  return [last](double f, const std::string& s) {
    const auto now = std::chrono::steady_clock::now();
    if (now - *last < std::chrono::seconds(2) && f < 1.0) return;
    *last = now;
    std::ostringstream line;  // its own stream: std::cerr keeps its format for what follows
    line << "[" << std::fixed << std::setprecision(1) << std::setw(5) << 100 * f << "%] " << s << '\n';
    std::cerr << line.str();
  };
}

void add_scene_options(CLI::App* c, bool drag) {
  c->add_option("--lx", S.lx_pd, "bed length along the motion (PD = 3.2 mm)")->capture_default_str();
  c->add_option("--ly", S.ly_pd, "bed thickness along the periodic axis (PD)")->capture_default_str();
  c->add_option("--fill-depth", S.depth_pd, "fill height before settling (PD)")->capture_default_str();
  c->add_flag("--paper-bed", S.paper_bed,
              "the paper's full bed, 78 x 75 x 55 PD (about 350,000 grains), instead of --lx --ly --fill-depth");
  c->add_option("--fraction", S.fraction, "target volume fraction of the random placement")->capture_default_str();
  c->add_option("--seed", S.seed, "random seed of the placement")->capture_default_str();
  c->add_option("--settle-speed", S.settle_speed,
                "the bed is settled when its grains' rms speed falls below this (m/s); a bed of a million grains "
                "keeps rearranging near 0.01-0.03 m/s for long")
      ->capture_default_str();
  c->add_option(
       "--medium", S.medium_file,
       "medium file (JSON, docs/dem.md; data/media/): grains, contact law, gravity (default: the paper's glass beads)")
      ->check(CLI::ExistingFile);
  c->add_option("--k", S.k, "Hertz stiffness k (kg s^-2 m^-1/2); overrides the medium's")->capture_default_str();
  c->add_option("--gn", S.gn, "normal damping G_n (kg s^-1 m^-1/2); overrides the medium's")->capture_default_str();
  c->add_option("--mu-pp", S.mu_pp, "grain-grain friction; overrides the medium's")->capture_default_str();
  c->add_option("--mu-pi", S.mu_pi, "grain-intruder friction; overrides the medium's")->capture_default_str();
  c->add_option("--slip-speed", S.slip, "Coulomb regularisation speed v_reg (m/s); overrides the medium's")
      ->capture_default_str();
  c->add_option("--mu-roll", S.mu_roll,
                "rolling resistance mu_r (constant directional torque, docs/dem.md); 0: free rolling, the paper's; "
                "overrides the medium's")
      ->capture_default_str();
  c->add_flag("--no-rotation", S.no_rotation,
              "grains do not turn (their spins held at 0): every contact slides; the experiment that isolates rolling "
              "(docs/dem.md, the paper's claims)");
  c->add_option("--gravity", S.gravity, "gravity (m/s^2); overrides the medium's")->capture_default_str();
  c->add_option("--impact-speed", S.impact, "largest expected impact speed, sets dt (m/s)")->capture_default_str();
  c->add_option("--dt-safety", S.safety, "time steps per Hertz collision time")->capture_default_str();
  c->add_option("--max-overlap", S.max_overlap, "overlap bound / small diameter; exceeded: the run stops")
      ->capture_default_str();
  c->add_option("--threads", S.threads, "worker threads")->capture_default_str();
  c->add_option("--sleep-speed", S.sleep_speed,
                "sleeping grains: a grain at rest below this speed (m/s) far from the intruder stops being integrated "
                "until its net force exceeds --sleep-force of its weight (docs/dem.md, sleeping grains); 0: off")
      ->capture_default_str();
  c->add_option("--sleep-force", S.sleep_force,
                "sleeping grains: the wake threshold, a change of a sleeping grain's net force in its weights")
      ->capture_default_str();
  c->add_option("--sleep-time", S.sleep_time, "sleeping grains: how long a grain stays quiet before it sleeps (s)")
      ->capture_default_str();
  c->add_option("--sleep-margin", S.sleep_margin,
                "sleeping grains: the grains within this many mean grain diameters of the intruder stay awake")
      ->capture_default_str();
  c->add_flag("--quiet", S.quiet, "no progress lines on stderr");
  if (drag) {
    c->add_option("--bed", S.bed_file, "use this prepared bed checkpoint (grft dem bed -o FILE)");
    c->add_option("--speed", S.speed, "drag speed along +x (m/s)")->capture_default_str();
    c->add_option("--depth", S.drag_depth_pd,
                  "depth of the intruder centre below the settled surface (PD; < 0: above it)")
        ->capture_default_str();
    c->add_option("--travel", S.travel_pd, "distance dragged (PD)")->capture_default_str();
    c->add_option("--length", S.length_pd, "intruder length l the forces are reported for (PD)")->capture_default_str();
  }
}

void print_bed(const BedReport& r, const World& w, std::ostream& os = std::cout) {
  os << "bed: " << r.grains << " grains, bulk volume fraction " << std::setprecision(4) << r.bulk_fraction
            << ", free surface z = " << r.surface_z << " m (" << r.surface_z / kPD << " PD)\n"
            << "  overlap removal: " << r.overlap_iterations << " sweeps, residual " << r.overlap_residual
            << " d_small; settled after " << r.settle_time << " s simulated (rms speed " << r.rms_speed
            << " m/s), " << r.wall_seconds << " s wall\n"
            << "  time step " << w.dt() << " s = Hertz collision time " << w.collision_time() << " s (lightest pair at "
            << w.numerics().impact_speed << " m/s) / " << w.numerics().dt_safety << "\n";
}

// The bed of a run: --bed FILE (checked against the scene's configuration `bc`), or prepared.
World bed_for(const BedConfig& bc, BedInfo& info) {
  if (!S.bed_file.empty()) {
    World w = read_checkpoint(S.bed_file, info, S.threads);
    // A bed's size is its own unless an option asks for another (a sized or exported scene's bed
    // then reruns with --bed alone).
    BedConfig asked = bc;
    if (!given("--lx") && !S.paper_bed) asked.lx = w.box().lx;
    if (!given("--ly") && !S.paper_bed) asked.ly = w.box().ly;
    require_bed_matches(w, asked, S.bed_file);
    w.set_sleep(bc.sleep);
    return w;
  }
  BedReport rep;
  World w = prepare_bed(bc, rep, printer());
  print_bed(rep, w, std::cerr);  // stdout carries the result (and may be JSON)
  info = {rep.surface_z, rep.bulk_fraction, S.seed};
  w.set_sleep(bc.sleep);
  return w;
}

World load_or_prepare(BedInfo& info) { return bed_for(bed_config(), info); }

int run_bed() {
  require_writable(S.out, "-o", std::size_t(1) << 20);  // before the bed is prepared (a checkpoint: about 1 MB)
  BedReport rep;
  World w = prepare_bed(bed_config(), rep, printer());
  print_bed(rep, w);
  write_checkpoint(S.out, w, {rep.surface_z, rep.bulk_fraction, S.seed});
  std::cout << "wrote " << S.out << '\n';
  return 0;
}

int run_sweep() {
  SweepConfig c;
  c.bed = bed_config();
  c.drag = drag_config();
  c.alpha_deg = S.alphas.empty() ? alpha_grid_deg(S.alpha_step, "--alpha-step") : S.alphas;
  require(S.alphas.empty() || !given("--alpha-step"), "give --alphas or --alpha-step, not both");
  c.bed_file = S.bed_file;
  c.medium = medium().provenance();
  c.validate();  // before a bed is prepared
  require_writable(S.out, "-o", std::size_t(1) << 20);  // the table, and the bed checkpoint beside it
  const auto t0 = std::chrono::steady_clock::now();
  const auto rows = plate_sweep(c, S.out, printer());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "alpha_deg  sigma_Pa (+-)      tau_Pa (+-)       W_N    psi_deg  drift   steady_from_PD\n";
  for (const auto& r : rows)
    std::cout << std::fixed << std::setprecision(1) << std::setw(7) << r.alpha_deg << std::setw(9) << r.stress.sigma
              << " (" << std::setw(5) << r.stress.sigma_err << ")" << std::setw(9) << r.stress.tau << " ("
              << std::setw(5) << r.stress.tau_err << ")" << std::setprecision(2) << std::setw(8) << r.weight
              << std::setprecision(1) << std::setw(8) << r.psi * 180 / kPi << std::setprecision(3) << std::setw(8)
              << r.drift << std::setprecision(1) << std::setw(8) << r.steady_travel / kPD << '\n';
  std::cout << "wrote " << S.out << " and " << S.out << ".flow.csv (wall time of this invocation "
            << std::setprecision(0) << wall << " s)\n";
  return 0;
}

// -90 + the angles of a plate table's grid: a symmetric grid over [-90, 90].
std::vector<double> generic_grid(const std::vector<double>& given_list, double step, const char* list_opt,
                                 const char* step_opt) {
  require(given_list.empty() || !given(step_opt), std::string("give ") + list_opt + " or " + step_opt + ", not both");
  if (!given_list.empty()) return given_list;
  std::vector<double> g = alpha_grid_deg(step, step_opt);
  for (double& x : g) x -= 90.0;
  return g;
}

// The generic plate scene of generic-sweep and calibrate, from the options.
GenericSweepConfig generic_config() {
  GenericSweepConfig c;
  c.bed = bed_config();
  c.depth = S.drag_depth_pd * kPD;
  c.speed = S.speed;
  c.settle_travel = S.settle_pd * kPD;
  c.window_travel = S.window_pd * kPD;
  c.length = S.length_pd * kPD;
  c.plate_width = S.plate_width_pd * kPD;
  c.bed_file = S.bed_file;
  c.medium = medium().provenance();
  return c;
}

int run_generic_sweep() {
  // --probe B,G: nodes off the grid, checked before anything runs.
  std::vector<std::pair<double, double>> probe_list;
  for (const std::string& p : S.probes) {
    double b = 0, g = 0;
    const auto comma = p.find(',');
    require(comma != std::string::npos && parse_double(trim(p.substr(0, comma)), b) &&
                parse_double(trim(p.substr(comma + 1)), g) && std::abs(b) <= 90.0 && std::abs(g) <= 90.0,
            "--probe takes BETA,GAMMA in degrees within [-90, 90], got '" + p + "'");
    probe_list.emplace_back(b, g);
  }
  GenericSweepConfig c = generic_config();
  c.beta_deg = generic_grid(S.betas, S.beta_step, "--betas", "--beta-step");
  c.gamma_deg = generic_grid(S.gammas, S.gamma_step, "--gammas", "--gamma-step");
  // The bed: sized for the grid's paths, unless a bed file or its extent is given.
  if (S.bed_file.empty() && !given("--lx") && !given("--fill-depth")) {
    c.validate();  // the grid and the travels, before sizing on them
    const std::string report = size_generic_bed(c);
    if (!S.quiet) std::cerr << report << '\n';
  }
  c.validate();
  require_writable(S.out, "-o", std::size_t(1) << 20);
  const auto t0 = std::chrono::steady_clock::now();
  const auto pts = generic_sweep(c, S.out, printer());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "beta_deg gamma_deg  alpha_x (+-)            alpha_z (+-)  N/cm^3   lead: alpha_x  alpha_z   drift\n";
  for (const auto& p : pts) {
    if (p.beta_deg == -90.0) continue;  // the beta = 90 plate
    std::cout << std::fixed << std::setprecision(0) << std::setw(8) << p.beta_deg << std::setw(10) << p.gamma_deg
              << std::setprecision(4) << std::setw(9) << p.ax * 1e-6 << " (" << std::setw(6) << p.ax_err * 1e-6 << ")"
              << std::setw(9) << p.az * 1e-6 << " (" << std::setw(6) << p.az_err * 1e-6 << ")" << std::setw(15)
              << p.lead_ax * 1e-6 << std::setw(9) << p.lead_az * 1e-6 << std::setprecision(3) << std::setw(8)
              << p.drift << '\n';
  }
  std::cout << "wrote " << S.out << " and " << S.out << ".runs.csv (wall time of this invocation "
            << std::setprecision(0) << wall << " s)\n";
  if (!probe_list.empty()) {
    const auto pr = probe_generic(c, S.out, probe_list, printer());
    std::cout << "probes off the grid: measured against the table's interpolation (N/cm^3; sigmas = (table - "
                 "measured) / standard error)\n";
    for (const auto& q : pr)
      std::cout << std::setprecision(0) << std::setw(8) << q.node.beta_deg << std::setw(10) << q.node.gamma_deg
                << std::setprecision(4) << "  alpha_x " << q.node.ax * 1e-6 << " +- " << q.node.ax_err * 1e-6
                << " (table " << q.table_ax * 1e-6 << ", " << std::setprecision(1) << q.sigmas_x << " sigma)"
                << std::setprecision(4) << "  alpha_z " << q.node.az * 1e-6 << " +- " << q.node.az_err * 1e-6
                << " (table " << q.table_az * 1e-6 << ", " << std::setprecision(1) << q.sigmas_z << " sigma)\n";
    std::cout << "wrote " << S.out << ".probes.csv\n";
  }
  return 0;
}

int run_calibrate() {
  GenericSweepConfig c = generic_config();
  c.beta_deg = {-90, 0, 90};
  c.gamma_deg = {-90, 0, 90};
  c.validate();  // before any bed
  require(S.bed_file.empty() || (given("--lx") && given("--fill-depth")),
          "--bed FILE needs the bed's --lx and --fill-depth too (a calibration bed is otherwise sized for its scene)");
  const Calibration r = calibrate_zeta(c, printer());
  const GenericPoint& p = r.node;
  if (S.json) {
    nlohmann::json j{
        {"zeta_N_m3", r.zeta},
        {"zeta_err_N_m3", r.zeta_err},
        {"zeta_N_cm3", r.zeta * 1e-6},
        {"lead_alpha_z_N_m3", p.lead_az},
        {"slope_alpha_z_N_m3", std::isfinite(p.slope_az) ? nlohmann::json(p.slope_az) : nlohmann::json()},
        {"slope_alpha_z_err_N_m3", std::isfinite(p.slope_az_err) ? nlohmann::json(p.slope_az_err) : nlohmann::json()},
        {"alpha_x_N_m3", p.ax},
        {"max_overlap_of_d_small", p.max_overlap},
        {"depth_m", c.depth},
        {"grains", r.grains},
        {"bed_s", r.bed_seconds},
        {"total_s", r.total_seconds},
        {"bed", r.bed_report},
        {"medium", medium().name}};
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  std::cout << std::setprecision(4) << "zeta = " << r.zeta * 1e-6 << " +- " << r.zeta_err * 1e-6
            << " N/cm^3 (alpha_z of a horizontal plate pushed straight down through " << c.depth / kPD
            << " PD; Li 2013's glass beads: 0.33 as used by Treers et al.)\n"
            << "  leading face alone " << p.lead_az * 1e-6 << " N/cm^3; slope over the window " << p.slope_az * 1e-6
            << " +- " << p.slope_az_err * 1e-6 << " N/cm^3; alpha_x " << p.ax * 1e-6 << " +- " << p.ax_err * 1e-6
            << " N/cm^3 (0 by symmetry)\n"
            << "  largest overlap " << std::setprecision(3) << 100 * p.max_overlap << "% of the small diameter (bound "
            << 100 * c.bed.numerics.max_overlap << "%)\n"
            << "  " << r.grains << " grains; bed " << std::setprecision(3) << r.bed_seconds << " s, in all "
            << r.total_seconds << " s\n"
            << "use it: grft force ... --model li2013 --zeta " << std::setprecision(6) << r.zeta << '\n';
  return 0;
}

CrossSection rod_section() {
  if (S.shape == "cylinder") return CrossSection::cylinder(S.size);
  if (S.shape == "square") return CrossSection::square(S.size);
  if (S.shape == "half-cylinder") return CrossSection::half_cylinder(S.size, true);
  if (S.shape == "plate") return CrossSection::plate(S.size, 0.1 * kPD, S.alpha * kPi / 180);
  throw InputError("--shape must be cylinder, square, half-cylinder, plate or ellipse (or give --section FILE)");
}

// Any section, any motion (dem/intrusion.hpp): used when the command asks for more than the
// paper's drag along +x.
bool general_intrusion() {
  return !S.section_file.empty() || S.shape == "ellipse" || given("--velocity") || given("--omega") ||
         given("--motion") || given("--angle") || given("--duration") || S.auto_bed || !S.elements_file.empty();
}

CrossSection general_section() {
  if (!S.section_file.empty()) {
    require(!given("--shape"), "give --section FILE or --shape, not both");
    return grft::mesh::read_polygon_file(S.section_file, S.section_scale);
  }
  if (S.shape == "ellipse") {
    require(S.height > 0.0, "--shape ellipse needs --height H (m), its extent along z (--size is along x)");
    return CrossSection::ellipse(S.size, S.height);
  }
  require(S.height == 0.0, "--height is for --shape ellipse");
  return rod_section();
}

std::vector<MotionSegment> general_motion() {
  std::vector<MotionSegment> out;
  if (!S.motion.empty()) {
    require(!given("--velocity") && !given("--omega") && !given("--duration") && !given("--speed"),
            "give --motion segments or --velocity/--omega/--duration, not both");
    for (const std::string& m : S.motion) {
      std::vector<double> v;
      std::stringstream ss(m);
      std::string item;
      while (std::getline(ss, item, ',')) {
        std::size_t used = 0;
        double x = 0;
        try {
          x = std::stod(item, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        require(used == item.size() && !item.empty(), "--motion '" + m + "': '" + item + "' is not a number");
        v.push_back(x);
      }
      require(v.size() == 4, "--motion '" + m + "': expected VX,VZ,OMEGA,DURATION (m/s, m/s, rad/s, s)");
      out.push_back({{v[0], v[1]}, v[2], v[3]});
    }
    return out;
  }
  MotionSegment m;
  // Each number first, so a NaN or an infinity is named as what it is, not mistaken for a
  // body at rest.
  if (given("--speed"))
    require(std::isfinite(S.speed) && S.speed > 0.0,
            "--speed, the drag speed, must be positive and finite (m/s), got " + format_double(S.speed));
  if (given("--velocity"))
    for (double x : S.velocity) require(std::isfinite(x), "--velocity must be finite (m/s), got " + format_double(x));
  if (given("--omega"))
    require(std::isfinite(S.omega), "--omega must be finite (rad/s), got " + format_double(S.omega));
  if (given("--duration"))
    require(std::isfinite(S.duration) && S.duration > 0.0,
            "--duration must be positive and finite (s), got " + format_double(S.duration));
  if (given("--travel"))
    require(std::isfinite(S.travel_pd) && S.travel_pd > 0.0,
            "--travel must be positive and finite (PD), got " + format_double(S.travel_pd));
  if (given("--velocity")) {
    require(S.velocity.size() == 2, "--velocity takes VX,VZ (m/s)");
    require(!given("--speed"), "give --velocity or --speed, not both");
    m.velocity = {S.velocity[0], S.velocity[1]};
  } else if (!given("--omega")) {
    m.velocity = {S.speed, 0.0};
  }
  m.omega = S.omega;
  const double speed = m.velocity.norm();
  if (given("--duration")) {
    m.duration = S.duration;
  } else {
    require(speed > 0.0, "a rotation in place needs --duration (s)");
    m.duration = S.travel_pd * kPD / speed;
  }
  out.push_back(m);
  return out;
}

// The output files a run will write, checked before it starts.
void require_outputs_writable() {
  if (!S.series.empty()) require_writable(S.series, "--series");
  if (!S.vtk.empty()) require_writable(S.vtk, "--vtk");
  if (!S.elements_file.empty()) require_writable(S.elements_file, "--elements");
}

// --elements: per motion segment and surface element, the mean force over the window the
// benchmark compares at (element_window: the steady window, or +-1 PD about a depth fit's
// middle), with block errors. Body coordinates; written whole or not at all.
void write_elements(const IntrusionResult& r, const std::string& what) {
  if (S.elements_file.empty()) return;
  const SurfaceElements& el = r.elements;
  write_file_atomic(S.elements_file, [&](std::ostream& o) {
    o << "# grft dem intruder " << what << ": the DEM's force on each surface element (" << el.size()
      << (el.dim == 2 ? " outline pieces, forces per length l" : " mesh faces")
      << "), the mean over each segment's window (the steady window; a segment through depth: the samples within 1 PD "
         "of the force-depth fit's middle depth), N, with 10-block standard errors; body coordinates (m); "
      << (el.dim == 2 ? "size: the piece's length (m); a, b: its ends (x z)" : "size: the face's area (m^2)")
      << "; depth: the centroid's mean depth below the settled surface (m)\n";
    o << "segment,element,cx_m,cy_m,cz_m,nx,ny,nz,size,ax_m,az_m,bx_m,bz_m,depth_m,Fx_N,Fy_N,Fz_N,Fx_err_N,Fy_err_N,"
         "Fz_err_N,samples\n"
      << std::setprecision(10);
    for (std::size_t k = 0; k < r.segments.size(); ++k) {
      const std::vector<std::size_t> win = element_window(r, r.segments[k], kPD);
      const std::vector<ElementMean> m = element_means(el, win);
      for (std::size_t e = 0; e < el.size(); ++e) {
        const Eigen::Vector3d& c = el.centroid[e];
        const Eigen::Vector3d& n = el.normal[e];
        o << k + 1 << ',' << e << ',' << c.x() << ',' << c.y() << ',' << c.z() << ',' << n.x() << ',' << n.y() << ','
          << n.z() << ',' << el.area[e] << ',';
        if (el.dim == 2)
          o << el.a[e].x() << ',' << el.a[e].z() << ',' << el.b[e].x() << ',' << el.b[e].z() << ',';
        else
          o << "nan,nan,nan,nan,";
        o << m[e].depth << ',' << m[e].force.x() << ',' << m[e].force.y() << ',' << m[e].force.z() << ','
          << m[e].error.x() << ',' << m[e].error.y() << ',' << m[e].error.z() << ',' << win.size() << '\n';
      }
    }
  });
}

// A section's scene through the periodic slab (any section, any motion): what `dem intruder`
// runs and `dem export` writes for another engine.
struct SectionSetup {
  CrossSection sec;
  IntrusionConfig ic;
  std::string sized;
  BedInfo info;
  World bed;
};
SectionSetup section_setup() {
  // Everything is checked before the bed is prepared.
  require_outputs_writable();
  const CrossSection sec = general_section();
  IntrusionConfig ic;
  ic.motion = general_motion();
  ic.depth = S.drag_depth_pd * kPD;
  ic.angle = S.angle_deg * kPi / 180;
  ic.length = S.length_pd * kPD;
  ic.snapshot_vtk = S.vtk;
  ic.margin_scale = S.margin_scale;
  if (!S.elements_file.empty()) {
    require(std::isfinite(S.element_size_pd) && S.element_size_pd > 0.0,
            "--element-size must be a positive length (PD), got " + std::to_string(S.element_size_pd));
    ic.element_size = S.element_size_pd * kPD;
  } else {
    require(!given("--element-size"), "--element-size sizes the pieces of --elements FILE: give --elements");
  }
  ic.validate();
  const Intruder body(sec);
  BedConfig bc = bed_config();
  std::string sized;
  if (S.auto_bed) {
    require(S.bed_file.empty(), "--auto-bed sizes a new bed; it cannot be used with --bed");
    require(!given("--lx") && !given("--fill-depth") && !S.paper_bed,
            "--auto-bed sets the bed's length and fill height");
    const SceneSize sz = size_scene(sec, ic, bc.grains);
    bc.lx = sz.lx;
    bc.depth = sz.fill_depth;
    bc.validate();
    sized = sz.report;
    if (!S.quiet) std::cerr << sized << '\n';
  }
  if (S.bed_file.empty())  // the expected surface: the fill height less a grain
    plan_start(Box{bc.lx, bc.ly}, bc.grains, bc.depth - bc.grains.mean_diameter(), body, ic);
  BedInfo info;
  World bed = bed_for(bc, info);
  return SectionSetup{sec, std::move(ic), std::move(sized), info, std::move(bed)};
}

// The result of a section's intrusion, run here or imported from another engine.
int print_section_result(const IntrusionResult& r, const IntrusionConfig& ic, const std::string& medium_name, double lx,
                         double ly, double surface_z, double dt, const std::string& sized,
                         const nlohmann::json& engine = nullptr) {
  nlohmann::json j;
  j["intruder"] = r.intruder;
  j["medium"] = medium_name;
  j["section_file"] = S.section_file;
  if (!S.elements_file.empty()) j["elements_file"] = S.elements_file;
  j["length_m"] = ic.length;
  j["start_depth_m"] = ic.depth;
  j["bed"] = {{"lx_m", lx}, {"ly_m", ly}, {"surface_z_m", surface_z},
              {"grains", r.grains}, {"removed", r.removed}, {"dt_s", dt}, {"sized", sized}};
  if (!engine.is_null()) j["engine"] = engine;
  nlohmann::json segs = nlohmann::json::array();
  for (std::size_t k = 0; k < r.segments.size(); ++k) {
    const SegmentSummary& s = r.segments[k];
    const MotionSegment& m = ic.motion[k];
    nlohmann::json js{{"velocity_m_s", {m.velocity.x(), m.velocity.y()}}, {"omega_rad_s", m.omega},
                      {"duration_s", m.duration}, {"samples", s.end - s.first}, {"depth_varying", s.depth_varying},
                      {"note", s.note}};
    if (s.has_stats) {
      js["steady"] = s.steady;
      js["steady_from_s"] = r.time[s.steady_from];
      js["Fx"] = s.fx.mean;
      js["Fx_err"] = s.fx.stderr_;
      js["Fz"] = s.fz.mean;
      js["Fz_err"] = s.fz.stderr_;
      js["My"] = s.torque.mean;
      js["My_err"] = s.torque.stderr_;
      js["drift"] = s.drift;
    }
    if (s.has_fit)
      js["force_depth_fit"] = {{"dFx_ddepth_N_m", s.fit.fx.slope}, {"dFx_ddepth_err", s.fit.fx.slope_err},
                               {"dFz_ddepth_N_m", s.fit.fz.slope}, {"dFz_ddepth_err", s.fit.fz.slope_err},
                               {"Fz_at_zero_depth_N", s.fit.fz.intercept},
                               {"depth_from_m", s.fit.depth_from}, {"depth_to_m", s.fit.depth_to},
                               {"depth_mid_m", s.fit.depth_mid},
                               {"Fx_at_mid_N", s.fit.fx_mid.intercept}, {"Fx_at_mid_err", s.fit.fx_mid.intercept_err},
                               {"Fz_at_mid_N", s.fit.fz_mid.intercept}, {"Fz_at_mid_err", s.fit.fz_mid.intercept_err}};
    segs.push_back(js);
  }
  j["segments"] = segs;
  j["max_overlap"] = r.max_overlap;
  j["particle_steps_per_s"] = r.particle_steps_per_second;
  j["sleep"] = sleep_json(r.sleep);
  j["wall_s"] = r.wall_seconds;
  if (!S.series.empty()) {
    write_file_atomic(S.series, [&](std::ostream& o) {
      o << "# grft dem intruder " << r.intruder << " in " << medium_name << ": per sample, forces per length l = "
        << ic.length << " m (N), torque M_y about the body origin (N m)\n";
      o << "time_s,segment,x_m,z_m,angle_rad,depth_m,Fx,Fz,My\n" << std::setprecision(10);
      for (std::size_t k = 0; k < r.time.size(); ++k)
        o << r.time[k] << ',' << r.segment[k] + 1 << ',' << r.x[k] << ',' << r.z[k] << ',' << r.angle[k] << ','
          << r.depth[k] << ',' << r.fx_at(k) << ',' << r.fz_at(k) << ',' << r.torque[k] << '\n';
    });
  }
  if (S.json) {
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  std::cout << std::setprecision(4) << r.intruder << " in " << medium_name << ", l = " << ic.length
            << " m, start depth " << ic.depth << " m (" << ic.depth / kPD << " PD), " << r.grains << " grains:\n";
  for (std::size_t k = 0; k < r.segments.size(); ++k) {
    const SegmentSummary& s = r.segments[k];
    const MotionSegment& m = ic.motion[k];
    std::cout << "  segment " << k + 1 << ": v = (" << m.velocity.x() << ", " << m.velocity.y() << ") m/s, omega "
              << m.omega << " rad/s, " << m.duration << " s\n";
    if (s.has_fit)
      std::cout << "    force against depth: dFz/ddepth = " << s.fit.fz.slope << " +- " << s.fit.fz.slope_err
                << " N/m, dFx/ddepth = " << s.fit.fx.slope << " +- " << s.fit.fx.slope_err << " N/m (depth "
                << s.fit.depth_from << " to " << s.fit.depth_to << " m)\n";
    else if (s.has_stats)
      std::cout << "    Fx = " << s.fx.mean << " +- " << s.fx.stderr_ << " N, Fz = " << s.fz.mean << " +- "
                << s.fz.stderr_ << " N, My = " << s.torque.mean << " +- " << s.torque.stderr_ << " N m (drift "
                << s.drift << (s.steady ? ", steady" : "") << ")\n";
    if (!s.note.empty()) std::cout << "    " << s.note << '\n';
  }
  return 0;
}

int run_general_intrusion() {
  SectionSetup m = section_setup();
  const IntrusionResult r = intrude(m.bed, m.info.surface_z, m.sec, m.ic, printer());
  write_elements(r, r.intruder);
  return print_section_result(r, m.ic, medium().name, m.bed.box().lx, m.bed.box().ly, m.info.surface_z, m.bed.dt(),
                              m.sized);
}

// The axis of --omega: +y, or --omega-axis (a mesh intruder's, any direction; normalised).
Eigen::Vector3d omega_axis() {
  if (!given("--omega-axis")) return Eigen::Vector3d::UnitY();
  require(S.omega_axis.size() == 3, "--omega-axis takes AX,AY,AZ (a direction; it is normalised)");
  const Eigen::Vector3d a(S.omega_axis[0], S.omega_axis[1], S.omega_axis[2]);
  require(a.allFinite() && a.norm() > 0.0, "--omega-axis must be a finite, non-zero direction");
  return a.normalized();
}

// A mesh intruder's scene (a mesh file, or --shape sphere) in a 3D bed with walls in y: what
// `dem intruder` runs and `dem export` writes for another engine.
struct MeshSetup {
  TriMesh mesh;
  std::string name, sized;
  MeshIntrusionConfig mc;
  BedInfo info;
  World bed;
};
MeshSetup mesh_setup() {
  require(S.section_file.empty(), "give --mesh or --section, not both");
  require_outputs_writable();
  TriMesh mesh;
  std::string name;
  if (!S.mesh_file.empty()) {
    require(!given("--shape"), "give --mesh FILE or --shape, not both");
    grft::mesh::MeshLoadOptions o;
    o.scale = S.mesh_scale;
    o.unit_stated = S.mesh_scale != 1.0 || !S.mesh_unit.empty();
    if (!S.mesh_unit.empty()) {
      require(S.mesh_scale == 1.0, "give --unit or --mesh-scale, not both");
      o.scale = grft::mesh::unit_scale(S.mesh_unit);
    }
    grft::mesh::MeshReport rep;
    mesh = grft::mesh::load_mesh(S.mesh_file, o, &rep);
    for (const auto& w : rep.warnings) std::cerr << "grft: warning: " << w << '\n';
    name = S.mesh_file;
  } else {
    require_positive(S.size, "--size (the sphere's diameter, m)");
    // About 1 mm facets on a 2.54 cm sphere (80 x 40): a third of a grain radius.
    const int seg = std::max(16, static_cast<int>(std::ceil(3.14159265358979323846 * S.size / 1e-3)));
    mesh = grft::primitives::sphere(0.5 * S.size, seg, seg / 2);
    name = "sphere";
  }
  MeshIntrusionConfig mc;
  const Eigen::Vector3d axis = omega_axis();
  for (const MotionSegment& m : general_motion())
    mc.motion.push_back({{m.velocity.x(), 0.0, m.velocity.y()}, m.omega * axis, m.duration});
  mc.depth = S.drag_depth_pd * kPD;
  const double a = S.angle_deg * kPi / 180, ca = std::cos(a), sa = std::sin(a);
  mc.rotation << ca, 0, sa, 0, 1, 0, -sa, 0, ca;
  mc.snapshot_vtk = S.vtk;
  mc.margin_scale = S.margin_scale;
  mc.record_elements = !S.elements_file.empty();
  require(!given("--element-size"), "--element-size is for a section's outline: a mesh's elements are its faces");
  mc.validate();
  BedConfig bc = bed_config();
  bc.periodic_y = false;
  std::string sized;
  if (S.auto_bed) {
    require(S.bed_file.empty(), "--auto-bed sizes a new bed; it cannot be used with --bed");
    require(!given("--lx") && !given("--ly") && !given("--fill-depth") && !S.paper_bed,
            "--auto-bed sets the bed's length, width and fill height");
    double ly = 0;
    const SceneSize sz = size_mesh_scene(mesh, mc, bc.grains, ly);
    bc.lx = sz.lx;
    bc.ly = ly;
    bc.depth = sz.fill_depth;
    sized = sz.report;
    if (!S.quiet) std::cerr << sized << '\n';
  } else {
    require(given("--ly") || !S.bed_file.empty(),
            "a mesh intruder needs a 3D bed: give --auto-bed (sized for the body and its motion) or --lx --ly "
            "--fill-depth");
  }
  bc.validate();
  BedInfo info;
  World bed = bed_for(bc, info);
  return MeshSetup{std::move(mesh), std::move(name), std::move(sized), std::move(mc), info, std::move(bed)};
}

// The result of a mesh intrusion, run here or imported from another engine: JSON or text, and
// the series CSV if asked.
int print_mesh_result(const IntrusionResult& r, const std::vector<MeshMotionSegment>& motion, const std::string& name,
                      const std::string& medium_name, double lx, double ly, double surface_z, double dt,
                      const std::string& sized, const nlohmann::json& engine = nullptr) {
  nlohmann::json j;
  j["intruder"] = name;
  if (!S.elements_file.empty()) j["elements_file"] = S.elements_file;
  j["medium"] = medium_name;
  j["bed"] = {{"lx_m", lx}, {"ly_m", ly}, {"surface_z_m", surface_z}, {"grains", r.grains},
              {"removed", r.removed}, {"dt_s", dt}, {"walls_in_y", true}, {"sized", sized}};
  if (!engine.is_null()) j["engine"] = engine;
  nlohmann::json segs = nlohmann::json::array();
  for (std::size_t k = 0; k < r.segments.size(); ++k) {
    const SegmentSummary& s = r.segments[k];
    const MeshMotionSegment& mk = motion[k];
    nlohmann::json js{{"velocity_m_s", {mk.velocity.x(), mk.velocity.y(), mk.velocity.z()}},
                      {"omega_rad_s", {mk.omega.x(), mk.omega.y(), mk.omega.z()}},
                      {"duration_s", mk.duration}, {"samples", s.end - s.first},
                      {"depth_varying", s.depth_varying}, {"note", s.note}};
    if (s.has_stats)
      js.update({{"steady", s.steady}, {"Fx", s.fx.mean}, {"Fx_err", s.fx.stderr_}, {"Fy", s.fy.mean},
                 {"Fy_err", s.fy.stderr_}, {"Fz", s.fz.mean}, {"Fz_err", s.fz.stderr_}, {"Mx", s.mx.mean},
                 {"My", s.torque.mean}, {"Mz", s.mz.mean}, {"drift", s.drift}});
    if (s.has_fit)
      js["force_depth_fit"] = {{"dFz_ddepth_N_m", s.fit.fz.slope}, {"dFz_ddepth_err", s.fit.fz.slope_err},
                               {"dFx_ddepth_N_m", s.fit.fx.slope}, {"dFx_ddepth_err", s.fit.fx.slope_err},
                               {"depth_mid_m", s.fit.depth_mid},
                               {"Fx_at_mid_N", s.fit.fx_mid.intercept}, {"Fx_at_mid_err", s.fit.fx_mid.intercept_err},
                               {"Fz_at_mid_N", s.fit.fz_mid.intercept}, {"Fz_at_mid_err", s.fit.fz_mid.intercept_err}};
    segs.push_back(js);
  }
  j["segments"] = segs;
  j["max_overlap"] = r.max_overlap;
  j["particle_steps_per_s"] = r.particle_steps_per_second;
  j["sleep"] = sleep_json(r.sleep);
  j["wall_s"] = r.wall_seconds;
  if (!S.series.empty()) {
    write_file_atomic(S.series, [&](std::ostream& o) {
      o << "# grft dem intruder " << name << " in a 3D bed (" << medium_name
        << "): per sample, the whole body's force (N) and torque about its origin (N m)\n";
      o << "time_s,segment,x_m,y_m,z_m,depth_m,Fx,Fy,Fz,Mx,My,Mz\n" << std::setprecision(10);
      for (std::size_t k = 0; k < r.time.size(); ++k)
        o << r.time[k] << ',' << r.segment[k] + 1 << ',' << r.x[k] << ',' << r.y[k] << ',' << r.z[k] << ','
          << r.depth[k] << ',' << r.lead_fx[k] << ',' << r.fy[k] << ',' << r.lead_fz[k] << ',' << r.mx[k] << ','
          << r.torque[k] << ',' << r.mz[k] << '\n';
    });
  }
  if (S.json) {
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  std::cout << std::setprecision(4) << name << " in a 3D bed " << lx << " x " << ly << " m, "
            << r.grains << " grains:\n";
  for (std::size_t k = 0; k < r.segments.size(); ++k) {
    const SegmentSummary& s = r.segments[k];
    if (s.has_fit)
      std::cout << "  segment " << k + 1 << ": dFz/ddepth = " << s.fit.fz.slope << " +- " << s.fit.fz.slope_err
                << " N/m\n";
    else if (s.has_stats)
      std::cout << "  segment " << k + 1 << ": F = (" << s.fx.mean << " +- " << s.fx.stderr_ << ", " << s.fy.mean
                << " +- " << s.fy.stderr_ << ", " << s.fz.mean << " +- " << s.fz.stderr_ << ") N (drift " << s.drift
                << (s.steady ? ", steady" : "") << ")\n";
    if (!s.note.empty()) std::cout << "    " << s.note << '\n';
  }
  return 0;
}


int run_mesh_intrusion() {
  MeshSetup m = mesh_setup();
  const IntrusionResult r = intrude_mesh(m.bed, m.info.surface_z, m.mesh, m.name, m.mc, printer());
  write_elements(r, m.name);
  return print_mesh_result(r, m.mc.motion, m.name, medium().name, m.bed.box().lx, m.bed.box().ly, m.info.surface_z,
                           m.bed.dt(), m.sized);
}

// `dem export --engine E`: a `dem intruder` scene written for another engine.
int run_export() {
  require(S.engine == "liggghts" || S.engine == "lammps", "--engine '" + S.engine + "': expected liggghts or lammps");
  require(
      S.engine == "liggghts",
      "--engine lammps: a `dem intruder` scene is not written for LAMMPS yet; `grft dem export-lammps` writes the "
      "plate sweep and the cylinder and square rods, dragged or pressed, and --engine liggghts any scene (a mesh or "
      "a section) with any motion");
  check_liggghts_law(medium().law);  // before minutes go into a bed
  for (const char* o : {"--table", "--series", "--elements", "--vtk", "--surface-bins", "--json"})
    require(!given(o), std::string(o) + " is for a run here (grft dem intruder); an exported scene runs in the engine "
                                        "(then grft dem import DIR --series ... reads it back)");
  const bool mesh = !S.mesh_file.empty() || S.shape == "sphere";
  EngineExportReport rep;
  std::size_t segments = 0;
  if (mesh) {
    MeshSetup m = mesh_setup();
    rep = export_liggghts(m.bed, m.info, m.mesh, m.name, m.mc, medium().name, S.out, S.overlap_ref);
    segments = m.mc.motion.size();
  } else {
    require(!given("--omega-axis"), "--omega-axis is for a mesh intruder: a section through the periodic slab turns "
                                    "about y only");
    SectionSetup m = section_setup();
    rep = export_liggghts(m.bed, m.info, m.sec, m.ic, medium().name, S.out, S.overlap_ref);
    segments = m.ic.motion.size();
  }
  std::cout << "wrote " << S.out << " for LIGGGHTS: " << rep.grains << " grains (" << rep.removed
            << " removed at the body's insertion), " << rep.types << " atom types, " << rep.steps << " steps in "
            << segments << " segment(s)\n";
  for (const std::string& n : rep.notes) std::cout << "  mapped approximately: " << n << '\n';
  std::cout << "run: " << S.out << "/run-liggghts [RANKS]; then: grft dem import " << S.out << '\n';
  return 0;
}

// `dem import DIR`: the engine's run read back as `dem intruder` reports its own.
int run_import() {
  const EngineImport im = import_liggghts(S.bed_file);
  const nlohmann::json engine{{"name", im.engine}, {"version", im.version}, {"dir", S.bed_file},
                              {"max_origin_error_m", im.max_origin_error}};
  if (!S.json && im.max_origin_error > 1e-6)
    std::cerr << "grft: warning: the engine moved the body's origin up to " << im.max_origin_error
              << " m from grft's kinematics\n";
  if (im.section)
    return print_section_result(im.result, im.section_cfg, im.medium, im.lx, im.ly, im.result.surface_z, im.dt, "",
                                engine);
  return print_mesh_result(im.result, im.cfg.motion, im.result.intruder, im.medium, im.lx, im.ly, im.result.surface_z,
                           im.dt, "", engine);
}

int run_intruder() {
  require(!given("--margin-scale") || S.auto_bed,
          "--margin-scale scales the margins of the bed --auto-bed sizes: give --auto-bed");
  if (!S.mesh_file.empty() || S.shape == "sphere") return run_mesh_intrusion();
  require(!given("--omega-axis"), "--omega-axis is for a mesh intruder (--mesh or --shape sphere): a section through "
                                  "the periodic slab turns about y only");
  if (general_intrusion()) return run_general_intrusion();
  // The paper's drag along +x; everything is checked before the bed is prepared.
  const CrossSection sec = rod_section();
  require(S.shape == "plate" || S.alpha == 90.0, "--alpha is for --shape plate");
  require(std::isfinite(S.alpha) && S.alpha >= 0 && S.alpha <= 180, "--alpha must be in [0, 180] degrees");
  drag_config();
  require_outputs_writable();
  BedInfo info;
  World bed = load_or_prepare(info);
  DragConfig dc = drag_config();
  dc.snapshot_vtk = S.vtk;
  dc.surface_bins = S.surface_bins;
  const double a = S.alpha * kPi / 180;
  const Eigen::Vector2d lead =
      S.shape == "plate" ? Eigen::Vector2d(std::sin(a), -std::cos(a)) : Eigen::Vector2d::Zero();
  const DragResult r = drag(bed, info.surface_z, sec, lead, dc, printer());
  nlohmann::json j;
  j["shape"] = S.shape;
  j["size_m"] = S.size;
  j["length_m"] = dc.length;
  j["depth_m"] = dc.depth;
  j["speed_m_s"] = dc.speed;
  j["Fx"] = r.fx.mean;
  j["Fx_err"] = r.fx.stderr_;
  j["Fz"] = r.fz.mean;
  j["Fz_err"] = r.fz.stderr_;
  j["drift"] = r.drift;
  j["steady_from_m"] = r.travel[r.steady_from];
  j["grains"] = r.grains;
  j["removed"] = r.removed;
  j["max_overlap"] = r.max_overlap;
  j["particle_steps_per_s"] = r.particle_steps_per_second;
  j["sleep"] = sleep_json(r.sleep);
  j["wall_s"] = r.wall_seconds;
  j["dt_s"] = bed.dt();
  if (!r.surface.alpha_deg.empty()) {
    nlohmann::json sj;
    sj["alpha_deg"] = r.surface.alpha_deg;
    sj["sigma_Pa"] = r.surface.sigma;
    sj["sigma_err_Pa"] = r.surface.sigma_err;
    sj["tau_Pa"] = r.surface.tau;
    sj["tau_err_Pa"] = r.surface.tau_err;
    sj["area_m2"] = r.surface.area;
    sj["note"] = "local stress on the leading surface per bin of alpha, corrected to depth_m by depth/z";
    j["surface"] = sj;
  }
  if (S.shape == "plate") {
    const PlateStress ps = plate_stress(r, a, S.size, dc.length);
    j["alpha_deg"] = S.alpha;
    j["sigma_Pa"] = ps.sigma;
    j["sigma_err_Pa"] = ps.sigma_err;
    j["tau_Pa"] = ps.tau;
    j["tau_err_Pa"] = ps.tau_err;
    j["W_N"] = r.flow.weight;
    j["psi_deg"] = r.flow.psi * 180 / kPi;
  }
  if (!S.table.empty()) {
    // The RFT sum with a plate table, same rod, same depth, same length.
    const PlateTable t = PlateTable::read_csv(S.table);
    const Polygon2 poly = sec.discretise(512);
    Placement2D where;
    where.depth = dc.depth;
    where.length = dc.length;
    const Wrench2D f = integrate(Medium2D(t), poly, where);
    j["rft_table"] = S.table;
    j["rft_Fx"] = f.Fx;
    j["rft_Fz"] = f.Fz;
  }
  if (!S.series.empty()) {
    write_file_atomic(S.series, [&](std::ostream& o) {
      o << "# grft dem intruder " << S.shape << ": force per sample (N, for length l = " << dc.length
        << " m); steady from sample " << r.steady_from << "\n";
      o << "travel_m,lead_Fx,lead_Fz,trail_Fx,trail_Fz,edge_Fx,edge_Fz\n";
      o << std::setprecision(10);
      for (std::size_t k = 0; k < r.travel.size(); ++k)
        o << r.travel[k] << ',' << r.lead_fx[k] << ',' << r.lead_fz[k] << ',' << r.trail_fx[k] << ','
          << r.trail_fz[k] << ',' << r.edge_fx[k] << ',' << r.edge_fz[k] << '\n';
    });
  }
  if (S.json) {
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << std::setprecision(4) << S.shape << " (" << S.size << " m), l = " << dc.length << " m, depth "
              << dc.depth << " m, " << dc.speed << " m/s:\n  DEM  Fx = " << r.fx.mean << " +- " << r.fx.stderr_
              << " N, Fz = " << r.fz.mean << " +- " << r.fz.stderr_ << " N (drift " << r.drift << ", steady from "
              << r.travel[r.steady_from] / kPD << " PD)\n";
    if (j.contains("sigma_Pa"))
      std::cout << "  leading face at alpha = " << S.alpha << " deg: sigma = " << j["sigma_Pa"].get<double>() << " +- "
                << j["sigma_err_Pa"].get<double>() << " Pa, tau = " << j["tau_Pa"].get<double>() << " +- "
                << j["tau_err_Pa"].get<double>() << " Pa\n";
    if (j.contains("rft_Fx"))
      std::cout << "  RFT  Fx = " << j["rft_Fx"].get<double>() << " N, Fz = " << j["rft_Fz"].get<double>()
                << " N (table " << S.table << ")\n";
  }
  return 0;
}

int run_collide() {
  const ContactLaw law{S.k, S.gn, S.mu_pp, S.mu_pi, S.slip};
  law.validate();
  const GrainSpec spec;
  const double ms = spec.mass(spec.d_small), ml = spec.mass(spec.d_large);
  struct Case { const char* name; double m; };
  const Case cases[] = {{"small-small", ms / 2}, {"small-large", ms * ml / (ms + ml)}, {"large-large", ml / 2},
                        {"small-wall", ms}, {"large-wall", ml}};
  std::cout << "pair          m_eff_kg    e(DEM dt)  e(ODE)    contact_s   max_overlap/d_small   (v = "
            << S.collide_speed << " m/s, paper's measured e: 0.92 +- 0.05 at 0.4 m/s)\n";
  for (const auto& c : cases) {
    const HertzCollision hz = undamped_collision(law, law.k, ms / 2, S.impact);
    const double dt = hz.duration / S.safety;
    const CollisionResult a = collide_verlet(law, c.m, S.collide_speed, dt), b = collide_ode(law, c.m, S.collide_speed);
    std::cout << std::left << std::setw(14) << c.name << std::right << std::scientific << std::setprecision(3)
              << c.m << std::fixed << std::setprecision(4) << std::setw(10) << a.restitution << std::setw(10)
              << b.restitution << std::scientific << std::setprecision(3) << std::setw(12) << b.duration
              << std::fixed << std::setprecision(5) << std::setw(12) << b.max_overlap / spec.d_small << '\n';
  }
  return 0;
}

int run_fit() {
  const PlateTable t = PlateTable::read_csv(S.table);
  const std::string flow = S.flow.empty() ? S.table + ".flow.csv" : S.flow;
  const WedgeFit f = fit_wedge(t, read_flow_csv(flow));
  std::cout << std::setprecision(4) << "wedge-model fit to " << S.table << " and " << flow << ":\n"
            << "  c        = " << f.c_N << " +- " << f.c_err << " N      (paper: 5.7 N)\n"
            << "  alpha_vp = " << f.alpha_vp * 180 / kPi << " +- " << f.alpha_vp_err * 180 / kPi
            << " deg   (paper: 97 deg)\n"
            << "  rms residual of sigma " << f.sigma_rms << " Pa, of W " << f.weight_rms << " N; " << f.iterations
            << " iterations (GSL multifit_nlinear, trust region)\n";
  if (!S.out.empty()) {
    // The fitted model's curve, with the DEM's own mu_eff (what the fit used), at 1-degree
    // steps where the model is valid (a fit may leave it singular near 0 or 180 degrees, so
    // this is a curve for plots and checks, not a PlateTable).
    const WedgeModel m(f.parameters, mu_eff_from_table(t));
    write_file_atomic(S.out, [&](std::ostream& o) {
      o << "# wedge model fitted to " << S.table << ": c_N " << format_double(f.c_N) << ", alpha_vp_deg "
        << format_double(f.alpha_vp * 180 / kPi) << "; " << m.validity_report() << "\n";
      o << "alpha_deg,sigma_Pa,tau_Pa\n";
      for (int a = 0; a <= 180; ++a) {
        const double r = a * kPi / 180;
        if (m.valid_at(r)) o << a << ',' << format_double(m.sigma(r)) << ',' << format_double(m.tau(r)) << '\n';
      }
    });
    std::cout << "wrote " << S.out << " (" << m.validity_report() << ")\n";
  }
  return 0;
}
int run_export_lammps() {
  SweepConfig c;
  c.bed = bed_config();
  c.drag = drag_config();
  c.alpha_deg = S.alphas.empty() ? alpha_grid_deg(S.alpha_step, "--alpha-step") : S.alphas;
  c.bed_file = S.bed_file;
  require(S.overlap_ref >= 0 && std::isfinite(S.overlap_ref), "--overlap-ref must be >= 0 (0: measured in the bed)");
  // Checked before a bed is prepared (that takes a while).
  for (double a : c.alpha_deg)
    require(std::isfinite(a) && a >= 0 && a <= 180,
            "--alphas: plate angles must be in [0, 180] degrees, got " + format_double(a));
  LammpsRod rod{S.rod, S.size, S.press};
  require(!S.press || !S.rod.empty(), "--press is for a --rod scene");
  if (!S.rod.empty()) {
    require(S.alphas.empty(), "--alphas is for plates; a --rod scene has no angle");
    require(S.rod != "half-cylinder",
            "--rod half-cylinder is not exported: this LAMMPS cannot move the intersect region it needs "
            "(docs/lammps.md); cylinder and square are");
    require(S.rod == "cylinder" || S.rod == "square", "--rod must be cylinder or square");
    require_positive(S.size, "--size");
  }
  BedInfo info;
  World bed = load_or_prepare(info);
  const LammpsExportReport r = export_lammps(bed, info, c, S.out, S.overlap_ref, S.rod.empty() ? nullptr : &rod);
  // The same bed for grft's own run of the scene (grft dem intruder --bed DIR/bed.grftdem).
  write_checkpoint(S.out + "/bed.grftdem", bed, info);
  std::cout << "exported " << (S.rod.empty() ? std::to_string(r.decks.size()) + " plate angle(s)" : "the " + S.rod)
            << " to " << S.out << " (" << r.grains
            << " grains in the bed, " << r.steps << " steps of " << bed.dt() << " s per angle; tangential regimes "
            << "matched at overlap " << r.overlap_ref << " m)\n"
            << "run: " << S.out << "/run-lammps [RANKS]; then: grft dem import-lammps " << S.out
            << (S.rod.empty() ? " -o TABLE.csv" : "") << "\n"
            << "grft's own run of the same scene: grft dem intruder --shape "
            << (S.rod.empty() ? "plate --size 0.025408 --alpha A" : S.rod + " --size " + format_double(S.size))
            << (S.press ? " --velocity 0," + format_double(-S.speed) : "") << " --bed " << S.out
            << "/bed.grftdem (same --travel, --depth" << (S.press ? "" : ", --speed") << ")\n";
  return 0;
}

int run_import_lammps() {
  std::vector<double> missing;
  const std::vector<LammpsAngle> angles = import_lammps(S.bed_file, &missing);
  require(!angles.empty(), S.bed_file + ": no angle has a forces.txt yet (run " + S.bed_file + "/run-lammps)");
  if (!angles.front().rod.empty() && !angles.front().depth.empty()) {  // a pressed rod: the force-depth fit
    const LammpsAngle& a = angles.front();
    const nlohmann::json j{{"rod", a.rod}, {"press", true}, {"dFz_ddepth_N_m", a.fit_z.slope},
                           {"dFz_ddepth_err", a.fit_z.slope_err}, {"dFx_ddepth_N_m", a.fit_x.slope},
                           {"dFx_ddepth_err", a.fit_x.slope_err}, {"Fz_at_zero_depth_N", a.fit_z.intercept},
                           {"depth_from_m", a.depth.front()}, {"depth_to_m", a.depth.back()}, {"procs", a.procs},
                           {"atoms", a.atoms}, {"wall_s", a.wall_seconds},
                           {"particle_steps_per_s", a.particle_steps_per_second}};
    if (S.json)
      std::cout << j.dump(2) << '\n';
    else
      std::cout << std::setprecision(4) << a.rod << " pressed (LAMMPS): dFz/ddepth = " << a.fit_z.slope << " +- "
                << a.fit_z.slope_err << " N/m, dFx/ddepth = " << a.fit_x.slope << " +- " << a.fit_x.slope_err
                << " N/m, " << a.particle_steps_per_second << " particle-steps/s on " << a.procs << " rank(s)\n";
    require(S.out.empty(), "-o: a rod scene has no plate table");
    return 0;
  }
  if (!angles.front().rod.empty()) {
    const DragResult& r = angles.front().result;
    if (S.json) {
      std::cout << nlohmann::json{{"rod", angles.front().rod}, {"Fx", r.fx.mean}, {"Fx_err", r.fx.stderr_},
                                  {"Fz", r.fz.mean}, {"Fz_err", r.fz.stderr_}, {"drift", r.drift},
                                  {"steady_from_m", r.travel[r.steady_from]}, {"procs", angles.front().procs},
                                  {"atoms", angles.front().atoms}, {"wall_s", angles.front().wall_seconds},
                                  {"particle_steps_per_s", angles.front().particle_steps_per_second}}
                       .dump(2)
                << '\n';
    } else {
      std::cout << std::setprecision(4) << angles.front().rod << " (LAMMPS): Fx = " << r.fx.mean << " +- "
                << r.fx.stderr_ << " N, Fz = " << r.fz.mean << " +- " << r.fz.stderr_ << " N (drift " << r.drift
                << ", steady from " << r.travel[r.steady_from] / kPD << " PD), "
                << angles.front().particle_steps_per_second << " particle-steps/s on " << angles.front().procs
                << " rank(s)\n";
    }
    require(S.out.empty(), "-o: a rod scene has no plate table");
    return 0;
  }
  nlohmann::json j = nlohmann::json::array();
  if (!S.json)
    std::cout << "alpha_deg  sigma_Pa (+-)      tau_Pa (+-)       drift   steady_from_PD  ranks  particle-steps/s\n";
  for (const auto& a : angles) {
    if (S.json) {
      j.push_back({{"alpha_deg", a.alpha_deg}, {"sigma_Pa", a.stress.sigma}, {"sigma_err_Pa", a.stress.sigma_err},
                   {"tau_Pa", a.stress.tau}, {"tau_err_Pa", a.stress.tau_err}, {"drift", a.result.drift},
                   {"steady_from_m", a.result.travel[a.result.steady_from]}, {"samples", a.result.travel.size()},
                   {"Fx", a.result.fx.mean}, {"Fz", a.result.fz.mean}, {"procs", a.procs}, {"atoms", a.atoms},
                   {"wall_s", a.wall_seconds}, {"particle_steps_per_s", a.particle_steps_per_second}});
      continue;
    }
    std::cout << std::fixed << std::setprecision(1) << std::setw(7) << a.alpha_deg << std::setw(9) << a.stress.sigma
              << " (" << std::setw(5) << a.stress.sigma_err << ")" << std::setw(9) << a.stress.tau << " ("
              << std::setw(5) << a.stress.tau_err << ")" << std::setprecision(3) << std::setw(8) << a.result.drift
              << std::setprecision(1) << std::setw(10) << a.result.travel[a.result.steady_from] / kPD << std::setw(8)
              << a.procs << std::scientific << std::setprecision(3) << std::setw(14) << a.particle_steps_per_second
              << std::defaultfloat << '\n';
  }
  if (S.json) std::cout << j.dump(2) << '\n';
  if (!missing.empty()) {
    std::cerr << "not run yet (no forces.txt):";
    for (double a : missing) std::cerr << ' ' << a;
    std::cerr << " deg\n";
  }
  if (!S.out.empty()) {
    require(missing.empty(),
            "-o: " + std::to_string(missing.size()) + " angle(s) have no forces.txt; a table needs all");
    lammps_table(S.bed_file, angles).write_csv(S.out);
    std::cerr << "wrote " << S.out << '\n';
  }
  return 0;
}

// The generic plate scene's options (generic-sweep, calibrate): the bed, the plate and its travels.
void add_generic_scene_options(CLI::App* c) {
  add_scene_options(c, false);
  c->add_option("--bed", S.bed_file, "use this prepared bed checkpoint (give its --lx --ly --fill-depth too)");
  c->add_option("--speed", S.speed, "plate speed (m/s)")->capture_default_str();
  c->add_option("--depth", S.drag_depth_pd, "reference depth of the plate's centre (PD)")->capture_default_str();
  c->add_option("--length", S.length_pd, "plate length l the forces are reported for (PD)")->capture_default_str();
  c->add_option("--plate-width", S.plate_width_pd, "plate width (PD; thickness 0.1 PD)")->capture_default_str();
  c->add_option("--settle-travel", S.settle_pd, "travel before the measuring window (PD)")->capture_default_str();
  c->add_option("--window-travel", S.window_pd, "the measuring window, centred on --depth (PD)")->capture_default_str();
}
}  // namespace

// The options of a `dem intruder` scene: what `dem intruder` runs and `dem export` writes.
void add_intruder_options(CLI::App* c) {
  add_scene_options(c, true);
  c->add_option("--shape", S.shape,
                         "cylinder | square | half-cylinder | plate | ellipse (prisms through the slab) | sphere (3D)")
      ->capture_default_str();
  c->add_option("--size", S.size,
                         "diameter or side in METRES (the bed's lengths are in PD); plate: width (thickness 0.1 PD); "
                         "ellipse: width along x")
      ->capture_default_str();
  c->add_option("--height", S.height, "--shape ellipse: its height along z (m)");
  c->add_option("--section", S.section_file, "a polygon file (x z per line, metres; convex or concave)")
      ->check(CLI::ExistingFile);
  c->add_option("--mesh", S.mesh_file,
                         "a closed triangle mesh (STL, OBJ, OFF, PLY) as the intruder, in a 3D bed with walls in y")
      ->check(CLI::ExistingFile);
  c->add_option("--mesh-scale", S.mesh_scale, "multiply the mesh's coordinates (0.001 for mm)")->capture_default_str();
  c->add_option("--unit", S.mesh_unit, "the mesh file's unit, m | cm | mm | in (instead of --mesh-scale)");
  c->add_option("--section-scale", S.section_scale, "multiply the polygon file's coordinates (e.g. 0.001 for mm)")
      ->capture_default_str();
  c->add_option("--velocity", S.velocity, "velocity VX,VZ (m/s) in the xz plane, e.g. 0,-0.05 to press down")
      ->delimiter(',');
  c->add_option("--omega", S.omega, "angular velocity about +y (rad/s; > 0 turns +x towards -z)")
      ->capture_default_str();
  c->add_option("--omega-axis", S.omega_axis,
                         "a mesh intruder's axis of --omega (and of --motion's OMEGA) AX,AY,AZ, any direction (default "
                         "0,1,0; a section through the slab turns about y only)")
      ->delimiter(',');
  c->add_option("--duration", S.duration, "duration of the motion (s); default --travel / speed");
  c->add_option("--motion", S.motion,
                         "a motion segment VX,VZ,OMEGA,DURATION (m/s, m/s, rad/s, s); repeat for a sequence, e.g. "
                         "--motion 0,-0.05,0,0.1 --motion 0.1,0,0,0.2 (press, then drag)");
  c->add_option("--angle", S.angle_deg, "initial rotation of the section about +y (deg)")->capture_default_str();
  c->add_flag("--auto-bed", S.auto_bed, "size the bed for the intruder and its motion (docs/dem.md margins)");
  c->add_option("--margin-scale", S.margin_scale,
                         "multiply --auto-bed's margins (behind, ahead, below, sides) and the planned start's: the "
                         "sized bed's convergence knob (scripts/dem-convergence --scene)")
      ->capture_default_str();
  c->add_option("--alpha", S.alpha, "plate: angle from the motion (deg); sigma, tau of its leading face")
      ->capture_default_str();
  c->add_option("--table", S.table, "also integrate this plate table over the rod (RFT) for comparison");
  c->add_flag("--json", S.json, "print JSON");
  c->add_option("--surface-bins", S.surface_bins, "bins of alpha for the local surface stress (0: off)")
      ->capture_default_str();
  c->add_option("--series", S.series, "write the force time series (CSV)");
  c->add_option("--elements", S.elements_file,
                         "write the force on each surface element (CSV: outline pieces of a section, faces of a mesh), "
                         "the mean over each segment's window: the per-element truth RFT laws are compared with");
  c->add_option("--element-size", S.element_size_pd,
                         "--elements of a section: the pieces' largest length (PD)")
      ->capture_default_str();
  c->add_option("--vtk", S.vtk, "write the grains at the end of the drag (legacy VTK, ParaView)");
}

void add_dem_commands(CLI::App& app) {
  S.dem = app.add_subcommand("dem", "The reduced DEM: prepare beds, drag plates and rods, make plate stress tables");
  S.dem->require_subcommand(1);
  S.bed =
      S.dem->add_subcommand("bed", "Prepare a settled bed (random placement, overlap removal, settling) and save it");
  add_scene_options(S.bed, false);
  S.bed->add_option("-o,--output", S.out, "checkpoint file to write")->required();
  S.sweep =
      S.dem->add_subcommand("plate-sweep", "Drag a plate at every angle of a grid; write a PlateTable CSV (resumable)");
  add_scene_options(S.sweep, true);
  S.sweep->add_option("--alpha-step", S.alpha_step, "angle step (deg), dividing 180")->capture_default_str();
  S.sweep
      ->add_option("--alphas", S.alphas,
                   "these angles instead (deg, including 0 and 180), e.g. --alphas 0,45,90,135,180")
      ->delimiter(',');
  S.sweep->add_option("-o,--output", S.out, "table CSV to write (work kept in OUTPUT.parts/)")->required();
  S.generic = S.dem->add_subcommand(
      "generic-sweep",
      "Move a plate at every attack angle beta and direction gamma of a grid (Li 2013's frame); write a generic "
      "table alpha_x, alpha_z(beta, gamma) (resumable)");
  add_generic_scene_options(S.generic);
  S.generic->add_option("--beta-step", S.beta_step, "attack-angle step (deg) over [-90, 90], dividing 180")
      ->capture_default_str();
  S.generic->add_option("--gamma-step", S.gamma_step, "direction step (deg) over [-90, 90], dividing 180")
      ->capture_default_str();
  S.generic->add_option("--betas", S.betas, "these attack angles instead (deg, from -90 to 90, symmetric about 0)")
      ->delimiter(',');
  S.generic->add_option("--gammas", S.gammas, "these directions instead (deg, from -90 to 90; > 0 down)")
      ->delimiter(',');
  S.generic->add_option("--probe", S.probes,
                        "BETA,GAMMA (deg): after the sweep, run this node off the grid and compare it with the table's "
                        "interpolation (repeat; OUTPUT.probes.csv)");
  S.generic->add_option("-o,--output", S.out, "generic table CSV to write (work kept in OUTPUT.parts/)")->required();
  S.calibrate = S.dem->add_subcommand(
      "calibrate", "Li 2013's zeta for a medium in one run: a horizontal plate pushed straight down (Li's recipe)");
  add_generic_scene_options(S.calibrate);
  S.calibrate->add_flag("--json", S.json, "print JSON");
  S.intruder =
      S.dem->add_subcommand("intruder",
                            "Move one intruder (any section: a rod, a plate, a polygon file) through a bed: a "
                            "drag, a press, any velocity and rotation, segments; measure its force and torque");
  add_intruder_options(S.intruder);
  S.dexport = S.dem->add_subcommand(
      "export", "Write a `dem intruder` scene for another DEM engine: the bed, the deck, the intruder, a run script "
                "and a cluster recipe (docs/liggghts.md); read its run back with `grft dem import`");
  add_intruder_options(S.dexport);
  S.dexport->add_option("--engine", S.engine, "liggghts (a mesh intruder, any motion) | lammps")->required();
  S.dexport->add_option("--overlap-ref", S.overlap_ref,
                        "overlap (m) at which the engine's viscous tangential regime is matched to grft's regularised "
                        "Coulomb law (0: measured in the bed)")
      ->capture_default_str();
  S.dexport->add_option("-o,--output", S.out, "directory to write (created)")->required();
  S.dimport = S.dem->add_subcommand("import",
                                    "Read another engine's run of an exported scene: the same JSON as `dem intruder`");
  S.dimport->add_option("dir", S.bed_file, "directory written by `grft dem export` and run by the engine")->required();
  S.dimport->add_option("--series", S.series, "write the force time series (CSV)");
  S.dimport->add_flag("--json", S.json, "print JSON");
  S.collide = S.dem->add_subcommand("collide", "Restitution and contact time of head-on collisions (DEM step and ODE)");
  S.collide->add_option("--speed", S.collide_speed, "impact speed (m/s)")->capture_default_str();
  S.collide->add_option("--k", S.k, "Hertz stiffness k")->capture_default_str();
  S.collide->add_option("--gn", S.gn, "normal damping G_n")->capture_default_str();
  S.collide->add_option("--impact-speed", S.impact, "speed that sets dt (m/s)")->capture_default_str();
  S.collide->add_option("--dt-safety", S.safety, "time steps per collision time")->capture_default_str();
  S.lexport = S.dem->add_subcommand("export-lammps",
                                    "Write the plate-drag scene (per angle: data file, input deck) for LAMMPS");
  add_scene_options(S.lexport, true);
  S.lexport->add_option("--alpha-step", S.alpha_step, "angle step (deg), dividing 180 (the whole sweep)")
      ->capture_default_str();
  S.lexport->add_option("--alphas", S.alphas, "these angles only (deg), e.g. --alphas 45,90")->delimiter(',');
  S.lexport->add_option("--rod", S.rod, "a rod scene instead: cylinder | square (with --size)");
  S.lexport->add_option("--size", S.size, "--rod: diameter or side (m)")->capture_default_str();
  S.lexport->add_flag("--press", S.press,
                      "--rod: press it down (-z) at --speed over --travel from --depth (PD; < 0: above the surface) "
                      "instead of dragging it along +x");
  S.lexport->add_option("--overlap-ref", S.overlap_ref,
                        "overlap (m) at which LAMMPS's tangential regime is matched to grft's (0: measured)")
      ->capture_default_str();
  S.lexport->add_option("-o,--output", S.out, "directory to write (created)")->required();
  S.limport = S.dem->add_subcommand(
      "import-lammps", "Read LAMMPS's plate forces from an exported directory: sigma, tau per angle, the table");
  S.limport->add_option("dir", S.bed_file, "directory written by export-lammps and run by LAMMPS")->required();
  S.limport->add_option("-o,--output", S.out, "write the PlateTable CSV (needs every angle from 0 to 180)");
  S.limport->add_flag("--json", S.json, "print JSON");
  S.fit = S.dem->add_subcommand("wedge-fit", "Fit the wedge model's c and alpha_vp to a DEM table and its W(alpha)");
  S.fit->add_option("--table", S.table, "DEM plate table (from plate-sweep)")->required();
  S.fit->add_option("--flow", S.flow, "flow CSV (default TABLE.flow.csv)");
  S.fit->add_option("-o,--output", S.out, "also write the fitted model's sigma, tau (CSV, 1-degree steps where valid)");
}

bool run_dem_commands(int& rc) {
  if (!S.dem || !*S.dem) return false;
  S.medium.reset();
  for (CLI::App* c : {S.bed, S.sweep, S.generic, S.calibrate, S.intruder, S.lexport, S.dexport})
    if (*c) S.active = c;
  if (*S.bed) rc = run_bed();
  else if (*S.sweep) rc = run_sweep();
  else if (*S.generic) rc = run_generic_sweep();
  else if (*S.calibrate) rc = run_calibrate();
  else if (*S.intruder) rc = run_intruder();
  else if (*S.collide) rc = run_collide();
  else if (*S.fit) rc = run_fit();
  else if (*S.lexport) rc = run_export_lammps();
  else if (*S.limport) rc = run_import_lammps();
  else if (*S.dexport) rc = run_export();
  else if (*S.dimport) rc = run_import();
  else rc = 2;
  return true;
}

}  // namespace grft::cli
