// Runs the grft command as a user would and compares with direct library calls.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <fstream>
#include <vector>
#include <thread>
#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

#include "grft/dem/checkpoint.hpp"
#include "grft/dem/scene.hpp"
#include "grft/dem/world.hpp"
#include "grft/grft.hpp"
#include "test_common.hpp"
#include "front/refusal_matrix.hpp"

using namespace grft;
using Catch::Contains;

namespace {
struct Run {
  int status;
  std::string out;  // stdout and stderr together
};
// The output of a shell command line (stdout, and stderr too if asked) and its exit status.
Run shell(const std::string& cmd) {
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}
Run run(const std::string& args, bool with_stderr = true) {
  return shell(std::string(GRFT_CLI) + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null"));
}
// The command run from the folder dir (not the source tree's).
Run run_in(const std::string& dir, const std::string& args) {
  return shell("cd '" + dir + "' && " + std::string(GRFT_CLI) + " " + args + " 2>&1");
}
int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }
// `base` with `option` set to each bad value: exit 2 and a message that contains `says`.
void check_refused(const std::string& base, const std::string& option, std::initializer_list<const char*> values,
                   const std::string& says) {
  for (const char* v : values) {
    const Run r = run(base + " " + option + " " + v);
    INFO(option << " " << v);
    CHECK(r.status == 2);
    CHECK_THAT(r.out, Contains(says));
  }
}
struct Refusal {
  const char* args;
  const char* says;
};
// `base` with each case's arguments: exit 2, the case's message, and no bed prepared first.
void refused_before_bed(const std::string& base, std::initializer_list<Refusal> cases) {
  for (const Refusal& c : cases) {
    const Run r = run(base + " " + c.args);
    INFO(c.args << "\n" << r.out);
    CHECK(r.status == 2);
    CHECK_THAT(r.out, Contains(c.says));
    CHECK_THAT(r.out, !Contains("bed:"));
  }
}
}  // namespace

TEST_CASE("force --json matches the library", "[cli]") {
  const Run r = run("force --shape cylinder --diameter 0.0254 --length 0.1 --depth 0.04 --json");
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  const Medium2D m = WedgeModel().to_table(1.0);
  const Wrench2D w = integrate(m, CrossSection::cylinder(0.0254).discretise(256), {0.04, 0.1});
  CHECK(j.at("Fx").get<double>() == w.Fx);
  CHECK(j.at("Fz").get<double>() == w.Fz);
  CHECK(j.at("My").get<double>() == w.My);
  CHECK(j.at("inputs").at("shape") == "cylinder");
  CHECK(j.at("inputs").at("depth").get<double>() == 0.04);
  CHECK(j.at("inputs").at("diameter").get<double>() == 0.0254);
}

TEST_CASE("the mesh sum and --reference agree, and a shipped table and 'wedge' are the same", "[cli]") {
  const auto fz = [](const std::string& a) { return nlohmann::json::parse(run(a).out).at("Fz").get<double>(); };
  const std::string base = "force --shape half-cylinder --diameter 0.0254 --depth 0.03 --json";
  const double ref = fz(base + " --reference"), mesh = fz(base + " --resolution 2048");
  CHECK(mesh == Approx(ref).epsilon(1e-5));
  CHECK(fz(base + " --model " + test::source_path("data/tables/wedge_ding2011.csv")) == fz(base));
  CHECK(fz(base + " --model li2013") != fz(base));
}

TEST_CASE("the --about option moves the torque point by the r x F rule", "[cli]") {
  const auto j0 = nlohmann::json::parse(run("force --shape square --side 0.02 --depth 0.03 --json").out);
  const auto j1 =
      nlohmann::json::parse(run("force --shape square --side 0.02 --depth 0.03 --about 0.1,0.02 --json").out);
  Wrench2D w;
  w.Fx = j0.at("Fx").get<double>();
  w.Fz = j0.at("Fz").get<double>();
  w.My = j0.at("My").get<double>();
  w.point = Eigen::Vector2d(j0.at("moment_point")[0].get<double>(), j0.at("moment_point")[1].get<double>());
  CHECK(w.point.y() == Approx(-0.03));
  CHECK(j1.at("My").get<double>() == Approx(w.about(Eigen::Vector2d(0.1, 0.02)).My).epsilon(1e-12));
  CHECK(run("force --shape square --side 0.02 --depth 0.03 --about 0.1").status != 0);
}

TEST_CASE("every shape runs", "[cli]") {
  for (const std::string& a : std::vector<std::string>{
           "--shape square --side 0.02", "--shape plate --width 0.02 --angle 45",
           "--shape plate --width 0.02 --thickness 0.001 --angle 120", "--shape ellipse --width 0.03 --height 0.01",
           "--shape half-cylinder --diameter 0.02 --flip",
           "--shape polygon --polygon " + test::source_path("data/shapes/wedge_nose.txt")}) {
    INFO(a);
    const Run r = run("force " + a + " --depth 0.05 --json");
    CHECK(r.status == 0);
    CHECK(nlohmann::json::parse(r.out).at("Fx").get<double>() < 0.0);
  }
}

TEST_CASE("sweep-depth writes a CSV that matches force", "[cli]") {
  const std::string out = std::string(GRFT_TEST_TMP) + "/sweep.csv";
  std::remove(out.c_str());
  const Run r = run("sweep-depth --shape square --side 0.0254 --from 0 --to 0.08 --step 0.02 -o " + out);
  REQUIRE(r.status == 0);
  const std::string csv = read_file(out);
  CHECK(csv.find("depth_m,Fx_N,Fz_N,My_Nm\n") != std::string::npos);
  const auto j = nlohmann::json::parse(run("force --shape square --side 0.0254 --depth 0.04 --json").out);
  CHECK(csv.find("\n0.04," + format_double(j.at("Fx").get<double>()) + ",") != std::string::npos);
  CHECK(lines(csv) == 5 + 1 + 5);  // metadata, header, 5 depths
}

TEST_CASE("table wedge writes the shipped table, and show and check accept it", "[cli]") {
  const std::string out = std::string(GRFT_TEST_TMP) + "/wedge.csv";
  REQUIRE(run("table wedge -o " + out).status == 0);
  const PlateTable fresh = PlateTable::read_csv(out);
  const PlateTable shipped = PlateTable::read_csv(test::source_path("data/tables/wedge_ding2011.csv"));
  CHECK(fresh.metadata().entries() == shipped.metadata().entries());
  for (std::size_t i = 0; i < fresh.rows().size(); ++i)
    CHECK(fresh.rows()[i].sigma_Pa == Approx(shipped.rows()[i].sigma_Pa).epsilon(1e-13).margin(1e-9));
  CHECK(run("table check " + out).status == 0);
  const Run show = run("table show " + out);
  CHECK(show.status == 0);
  CHECK_THAT(show.out, Contains("alpha_vp_deg: 97"));
  const std::string conv = std::string(GRFT_TEST_TMP) + "/wedge5.csv";
  REQUIRE(run("table convert " + out + " --step 5 -o " + conv).status == 0);
  CHECK(PlateTable::read_csv(conv).rows().size() == 37);
  const std::string li = std::string(GRFT_TEST_TMP) + "/li.csv";
  REQUIRE(run("table li2013 -o " + li).status == 0);
  CHECK(PlateTable::read_csv(li).metadata().get("source") == "li2013");
  // A singular wedge parameter set is refused and writes nothing.
  const std::string bad = std::string(GRFT_TEST_TMP) + "/bad_wedge.csv";
  std::remove(bad.c_str());
  const Run b = run("table wedge --repose-angle 20 -o " + bad);
  CHECK(b.status == 2);  // a model's domain refusal is bad input (docs/architecture.md, Errors)
  CHECK_THAT(b.out, Contains("cannot tabulate"));
  CHECK_FALSE(std::ifstream(bad).good());
}

TEST_CASE("bad input gives one line naming the culprit and a non-zero exit", "[cli][errors]") {
  struct Case {
    std::string args, expect;
  };
  const std::string bad_table = std::string(GRFT_TEST_TMP) + "/bad_table.csv";
  write_file_atomic(bad_table, [](std::ostream& o) {
    o << "# depth_m: 0.04\n# source: file\nalpha_deg,sigma_Pa,tau_Pa\n0,1,0\n90,-1,0\n180,0,0\n";
  });
  const Case cases[] = {
      {"force --shape cylinder --diameter -1 --depth 0.04", "--diameter must be > 0"},
      {"force --shape cylinder --diameter nan --depth 0.04", "--diameter must be a finite number"},
      {"force --shape cylinder --diameter 0.02 --depth inf", "--depth must be a finite number"},
      {"force --shape cylinder --diameter 0.02 --depth 0.04 --length 0", "--length must be > 0"},
      {"force --shape cylinder --depth 0.04", "needs --diameter"},
      {"force --shape cylinder --side 0.02 --diameter 0.02 --depth 0.04", "--side does not apply"},
      {"force --shape blob --depth 0.04", "--shape: blob not in"},
      {"force --shape cylinder --diameter 0.02", "--depth is required"},
      {"force --shape cylinder --diameter 0.02 --depth 0.04 --frobnicate", "--frobnicate"},
      {"force --shape cylinder --diameter abc --depth 0.04", "--diameter"},
      {"force --shape plate --width 0.02 --angle 200 --depth 0.04", "--angle must be in [0, 180]"},
      {"force --shape polygon --polygon /nonexistent.txt --depth 0.04", "cannot open '/nonexistent.txt'"},
      {"force --shape cylinder --diameter 0.02 --depth 0.04 --model /nonexistent.csv",
       "cannot open '/nonexistent.csv'"},
      {"force --shape cylinder --diameter 0.02 --depth 0.04 --model " + bad_table, "row 2: sigma_Pa -1 is negative"},
      {"force --shape cylinder --diameter 0.02 --depth 0.04 --resolution 2", "at least 3 segments"},
      {"sweep-depth --shape square --side 0.02 --from 0.1 --to 0 --step 0.01", "--to must be >= --from"},
      {"table check " + bad_table, "row 2"},
      {"nonsense", "nonsense"},
  };
  for (const auto& c : cases) {
    INFO(c.args);
    const Run r = run(c.args);
    CHECK(r.status != 0);
    CHECK_THAT(r.out, Contains("grft: error:") && Contains(c.expect));
    CHECK(lines(r.out) == 1);
  }
}

TEST_CASE("help names every subcommand and option", "[cli]") {
  const Run h = run("--help");
  CHECK(h.status == 0);
  for (const char* s : {"force", "sweep-depth", "rods", "table"}) CHECK_THAT(h.out, Contains(s));
  const Run f = run("force --help");
  for (const char* s : {"--shape", "--diameter", "--side", "--width", "--thickness", "--angle", "--length", "--depth",
                        "--model", "--resolution", "--reference", "--json"})
    CHECK_THAT(f.out, Contains(s));
  CHECK(run("table --help").status == 0);
  CHECK_THAT(run("--version").out, Contains("grft"));
}

TEST_CASE("3D force --json has the six wrench keys and matches the library", "[cli][3d]") {
  const Run r = run("force --body sphere --radius 0.02 --segments 48 --pose 0.1,0.2,-0.01 --velocity 0.1,0.05,0 "
                    "--model rft3d --json");
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  const Evaluator ev(std::make_shared<const Surface>(primitives::sphere(0.02, 48, 25)), Rft3D());
  auto ws = ev.make_workspace();
  Pose X;
  X.p_WB = Eigen::Vector3d(0.1, 0.2, -0.01);
  Twist V;
  V.v_WB = Eigen::Vector3d(0.1, 0.05, 0);
  const Wrench3D w = ev.evaluate(X, V, {}, ws);
  for (const char* k : {"Fx", "Fy", "Fz", "Mx", "My", "Mz"}) CHECK(j.contains(k));
  CHECK(j.at("Fx").get<double>() == Approx(w.F.x()).epsilon(1e-12));
  CHECK(j.at("Fz").get<double>() == Approx(w.F.z()).epsilon(1e-12));
  CHECK(j.at("Mz").get<double>() == Approx(w.M.z()).epsilon(1e-9).margin(1e-15));
  CHECK(j.at("elements").get<int>() == static_cast<int>(ev.surface().size()));
  CHECK(j.at("clipped").get<int>() > 0);
}

TEST_CASE("3D: per-element CSV (--edges) adds up to the body's force", "[cli][3d]") {
  // The sphere moving obliquely under Li 2013: every element one row, in the wrench's frame;
  // the rows' forces add up to the JSON's F (the same per-element forces summed in another
  // order: rounding, 1e-12 of |F|), and the inactive rows carry nothing.
  const std::string csv = std::string(GRFT_TEST_TMP) + "/sphere_elements.csv";
  std::remove(csv.c_str());
  const Run r =
      run("force --body sphere --radius 0.02 --segments 24 --depth 0.05 --velocity 0.1,0,-0.05 --model li2013 --json "
          "--edges " +
          csv);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  std::istringstream in(read_file(csv));
  std::string line;
  std::getline(in, line);
  CHECK_THAT(line, Contains("per-element forces"));
  std::getline(in, line);
  CHECK(line == "element,cx_m,cy_m,cz_m,nx,ny,nz,area_m2,depth_m,active,Fx_N,Fy_N,Fz_N");
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int rows = 0, active = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::istringstream ls(line);
    for (std::string item; std::getline(ls, item, ',');) v.push_back(std::stod(item));
    REQUIRE(v.size() == 13);
    CHECK(v[8] == Approx(-v[3]).margin(1e-12));  // the centroid's depth below the surface z = 0
    const Eigen::Vector3d f(v[10], v[11], v[12]);
    if (v[9] == 0.0) CHECK(f.norm() == 0.0);
    active += v[9] != 0.0;
    sum += f;
    ++rows;
  }
  CHECK(rows == j.at("elements").get<int>());
  CHECK(active == j.at("leading").get<int>());
  const Eigen::Vector3d F(j.at("Fx").get<double>(), j.at("Fy").get<double>(), j.at("Fz").get<double>());
  CHECK((sum - F).norm() < 1e-12 * F.norm());
}

TEST_CASE("mesh options: --merge-vertices and --drop-small take their whole value, or refuse it", "[cli][3d][errors]") {
  // An octahedron (0.05 m) with a seam: one vertex repeated 1e-7 m away for the lower four faces.
  // Merging at the default 1e-6 of the diagonal (1.7e-7 m) closes it, and its force is then the
  // seamless octahedron's. Before session 20 the option read only the leading integer of its
  // value: bare and =1e-5 merged within a whole diagonal (the body collapsed), =0.00001 nothing.
  const std::string seam = std::string(GRFT_TEST_TMP) + "/seam.off", clean = std::string(GRFT_TEST_TMP) + "/octa.off";
  const char* pts = "0.05 0 0\n-0.05 0 0\n0 0.05 0\n0 -0.05 0\n0 0 0.05\n0 0 -0.05\n";
  write_file_atomic(seam, [&](std::ostream& o) {
    o << "OFF\n7 8 0\n" << pts << "0.0500001 0 0\n"
      << "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 6 5 2\n3 2 5 1\n3 1 5 3\n3 3 5 6\n";
  });
  write_file_atomic(clean, [&](std::ostream& o) {
    o << "OFF\n6 8 0\n" << pts << "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 0 5 2\n3 2 5 1\n3 1 5 3\n3 3 5 0\n";
  });
  const std::string force = " --unit m --depth 0.1 --model li2013 --json";
  const auto fx = [](const Run& r) { return nlohmann::json::parse(r.out).at("Fx").get<double>(); };
  const Run ref = run("force --mesh " + clean + force, false);
  REQUIRE(ref.status == 0);
  CHECK(run("force --mesh " + seam + force).status == 2);  // open: refused, advising the merge
  for (const char* opt :
       {"--merge-vertices", "--merge-vertices=1e-5", "--merge-vertices=0.00001", "--merge-vertices 2e-6"}) {
    INFO(opt);
    const Run r = run("force --mesh " + seam + force + " " + opt, false);
    REQUIRE(r.status == 0);
    // The seam's 1e-7 m moves the merged vertex by at most that: 1e-5 of the 0.05 m body.
    CHECK(fx(r) == Approx(fx(ref)).epsilon(1e-5));
  }
  for (const char* bad : {"=abc", "=0", "=1", "=-1e-6", "=nan", "=1e-5x"}) {
    const Run r = run("mesh check " + seam + " --unit m --merge-vertices" + bad);
    INFO(bad << ": " << r.out);
    CHECK(r.status == 2);
    CHECK_THAT(r.out, Contains("--merge-vertices '") && Contains("is not a fraction in (0, 1)"));
  }
  // --drop-small: bare and with a value (=1e-3 was refused as "must be in (0,1)" when read as
  // its leading integer 0); the octahedron has one piece, so nothing is dropped.
  for (const char* opt : {"--drop-small", "--drop-small=1e-3", "--drop-small=0.01"}) {
    INFO(opt);
    const Run r = run("force --mesh " + clean + force + " " + opt, false);
    REQUIRE(r.status == 0);
    CHECK(fx(r) == Approx(fx(ref)).epsilon(1e-12));
  }
  const Run d = run("mesh check " + clean + " --unit m --drop-small=2");
  CHECK(d.status == 2);
  CHECK_THAT(d.out, Contains("--drop-small '2' is not a fraction in (0, 1)"));
}

TEST_CASE("3D: a force from the light check says what it skipped", "[cli][3d]") {
  // Two overlapping boxes (the second moved half its side): summed as they are, the overlap
  // counts twice. The full check refuses them, naming the overlap; the light check gives a
  // force, but flagged: a warning on stderr and intersections_checked false in the JSON.
  const std::string two = std::string(GRFT_TEST_TMP) + "/two_boxes.off";
  write_file_atomic(two, [](std::ostream& o) {
    o << "OFF\n16 12 0\n";
    for (double dx : {0.0, 0.01})
      for (int k = 0; k < 8; ++k)
        o << dx + 0.02 * (k & 1) << ' ' << 0.02 * ((k >> 1) & 1) << ' ' << 0.02 * (k >> 2) << '\n';
    for (int b : {0, 8})
      for (const char* q : {"0 2 3 1", "4 5 7 6", "0 1 5 4", "2 6 7 3", "0 4 6 2", "1 3 7 5"}) {
        std::istringstream in(q);
        int i[4];
        in >> i[0] >> i[1] >> i[2] >> i[3];
        o << "4 " << i[0] + b << ' ' << i[1] + b << ' ' << i[2] + b << ' ' << i[3] + b << '\n';
      }
  });
  const Run full = run("force --mesh " + two + " --unit m --depth 0.05 --json");
  CHECK(full.status == 2);
  CHECK_THAT(full.out, Contains("overlap"));
  const Run light = run("force --mesh " + two + " --unit m --depth 0.05 --json --light", false);
  REQUIRE(light.status == 0);
  const auto j = nlohmann::json::parse(light.out);
  CHECK_FALSE(j.at("intersections_checked").get<bool>());
  REQUIRE(j.at("warnings").size() >= 1);
  CHECK_THAT(j.at("warnings").dump(), Contains("not checked") && Contains("count twice"));
  CHECK_THAT(run("force --mesh " + two + " --unit m --depth 0.05 --light").out,
             Contains("warning: self-intersections"));
  // The refusal names the way forward, and --wrap takes it: one body around both boxes.
  CHECK_THAT(full.out, Contains("--wrap"));
  const Run wrapped = run("force --mesh " + two + " --unit m --depth 0.05 --json --wrap=0.05", false);
  REQUIRE(wrapped.status == 0);
  const auto jw = nlohmann::json::parse(wrapped.out);
  CHECK(jw.at("intersections_checked").get<bool>());
  CHECK(jw.at("mesh_repairs").dump() == "[\"wrap\"]");
  for (const char* bad : {"=1", "=0", "=abc", "=0.01x"}) {
    const Run r = run("force --mesh " + two + " --unit m --depth 0.05 --wrap" + bad);
    INFO(bad);
    CHECK(r.status == 2);
    CHECK_THAT(r.out, Contains("--wrap '") && Contains("is not a fraction in (0, 1)"));
  }
  // A checked body says it was checked.
  const Run one = run("force --body box --size 0.02,0.02,0.02 --depth 0.05 --json", false);
  CHECK(nlohmann::json::parse(one.out).at("intersections_checked").get<bool>());
}

TEST_CASE("3D: vtk output, mesh check, and refusals", "[cli][3d][errors]") {
  const std::string vtk = std::string(GRFT_TEST_TMP) + "/box.vtk";
  std::remove(vtk.c_str());
  REQUIRE(run("force --body box --size 0.1,0.05,0.02 --depth 0.05 --model li2013 --vtk " + vtk).status == 0);
  const std::string v = read_file(vtk);
  CHECK_THAT(v, Contains("DATASET POLYDATA") && Contains("CELL_DATA") && Contains("VECTORS force double"));
  // A table model moved vertically is refused with the reason, and no VTK is written.
  std::remove(vtk.c_str());
  const Run t = run("force --body sphere --radius 0.02 --depth 0.05 --velocity 0.1,0,0.05 --vtk " + vtk);
  CHECK(t.status == 2);
  CHECK_THAT(t.out, Contains("horizontal motion only"));
  CHECK_FALSE(std::ifstream(vtk).good());
  const std::string off = std::string(GRFT_TEST_TMP) + "/tet.off";
  write_file_atomic(off, [](std::ostream& o) {
    o << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  });
  const Run c = run("mesh check " + off + " --unit m");
  CHECK(c.status == 0);
  CHECK_THAT(c.out, Contains("closed, consistently and outward wound") && Contains("piece 0: 4 faces"));
  const std::string open = std::string(GRFT_TEST_TMP) + "/open.off";
  write_file_atomic(
      open, [](std::ostream& o) { o << "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n"; });
  // A refusal prints the report (the piece, the hole and what would help), then the error.
  const Run b = run("mesh check " + open);
  CHECK(b.status == 2);
  CHECK_THAT(b.out, Contains("[refused] open: piece 0 is open: 1 hole (3 border edges)") &&
                        Contains("--open-surface") && Contains("result: refused") && Contains("grft: error:"));
  const auto bj = nlohmann::json::parse(run("mesh check " + open + " --json", false).out);
  CHECK_FALSE(bj.at("accepted").get<bool>());
  CHECK(bj.at("defects").at(0).at("kind") == "open");
  // A face on the hole, by its line in the file (the faces are lines 7 to 9, all on the hole).
  const int hole_line = bj.at("defects").at(0).at("lines").at(0).get<int>();
  CHECK((hole_line >= 7 && hole_line <= 9));
  // Accepted open, flagged; and the force command says so.
  CHECK(run("mesh check " + open + " --open-surface").status == 0);
  const Run fo =
      run("force --mesh " + open + " --unit m --open-surface --pose 0,0,-0.5 --velocity 0.1,0,0 --model rft3d");
  CHECK(fo.status == 0);
  CHECK_THAT(fo.out, Contains("OPEN SURFACE"));
  CHECK(run("mesh check " + open + " --fill-holes -1").status == 2);
  CHECK(run("mesh check " + open + " --write " + open + ".xyz").status == 2);
  for (const std::string a :
       {"force --body sphere --depth 0.05", "force --body box --size 1,2 --depth 0.1",
        "force --body sphere --radius 0.01 --pose 0,0", "force --body sphere --radius 0.01 --depth 0.1 --model nope",
        "force --mesh /nonexistent.stl --depth 0.1",
        "force --body sphere --radius 0.01 --depth 0.1 --velocity 1,nan,0"}) {
    INFO(a);
    const Run e = run(a);
    CHECK(e.status != 0);
    CHECK_THAT(e.out, Contains("grft: error:"));
    CHECK(lines(e.out) == 1);
  }
}

TEST_CASE("the --tolerance option picks a resolution whose estimate meets the target", "[cli][tolerance]") {
  const auto j = nlohmann::json::parse(
      run("force --shape half-cylinder --diameter 0.0254 --depth 0.04 --tolerance 1e-4 --json").out);
  CHECK(j.at("error_estimate").get<double>() <= 1e-4);
  const int n = j.at("segments").get<int>();
  CHECK(n >= 64);
  const auto ref =
      nlohmann::json::parse(run("force --shape half-cylinder --diameter 0.0254 --depth 0.04 --reference --json").out);
  const double err = std::hypot(j.at("Fx").get<double>() - ref.at("Fx").get<double>(),
                                j.at("Fz").get<double>() - ref.at("Fz").get<double>()) /
                     std::hypot(ref.at("Fx").get<double>(), ref.at("Fz").get<double>());
  CHECK(err <= 1e-4);
  CHECK(run("force --shape cylinder --diameter 0.02 --depth 0.04 --tolerance -1").status == 2);
  CHECK(run("force --shape cylinder --diameter 0.02 --depth 0.04 --tolerance 1e-3 --reference").status == 2);
}

TEST_CASE("3D --tolerance refines a primitive and meets the target against the quadrature", "[cli][tolerance]") {
  const auto j = nlohmann::json::parse(
      run("force --body sphere --radius 0.02 --depth 0.05 --model li2013 --velocity 0.1,0,0 --tolerance 1e-2 --json")
          .out);
  CHECK(j.at("error_estimate").get<double>() <= 1e-2);
  const int n = j.at("resolution").get<int>();
  CHECK(n >= 32);
  CHECK(j.at("elements").get<int>() == 2 * n * (n / 2));  // the UV sphere at the chosen resolution
  Quadrature3DOptions q;
  q.rel_tol = 1e-7;  // far below the 1e-2 target
  const Eigen::Vector3d ref = reference_sphere_force(Li3D(), 0.02, 0.05, {0.1, 0, 0}, q);
  const Eigen::Vector3d F(j.at("Fx").get<double>(), j.at("Fy").get<double>(), j.at("Fz").get<double>());
  CHECK((F - ref).norm() / ref.norm() <= j.at("error_estimate").get<double>());
  // A file has a fixed resolution; an unreachable target names the estimate it reached.
  const std::string off = std::string(GRFT_TEST_TMP) + "/tol_tet.off";
  {
    std::ofstream f(off);
    f << "OFF\n4 4 0\n0 0 0\n0.01 0 0\n0 0.01 0\n0 0 0.01\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  }
  const Run m = run("force --mesh " + off + " --depth 0.05 --tolerance 1e-3");
  CHECK(m.status == 2);
  CHECK_THAT(m.out, Catch::Contains("--tolerance refines a primitive"));
  const Run u = run("force --body cylinder --body-diameter 0.02 --body-length 0.1 --depth 0.05 --tolerance 1e-12");
  CHECK(u.status != 0);
  CHECK_THAT(u.out, Catch::Contains("not reached"));
}

TEST_CASE("dem collide prints the DEM's and the ODE's restitution side by side", "[cli][dem]") {
  const Run r = run("dem collide --speed 0.4");
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("small-small") && Contains("large-wall") && Contains("0.92"));
  // The values are the library's (tests/dem/test_contact.cpp checks them against GSL).
  CHECK_THAT(r.out, Contains("0.831"));
}

TEST_CASE("dem export-lammps and import-lammps: a small scene out and refusals", "[cli][dem][lammps]") {
  // A tiny bed (about 1,500 grains, 2-3 s to settle) exported at one angle; the import of a
  // scene LAMMPS has not run names what is missing, and impossible inputs are refused.
  const std::string dir = std::string(GRFT_TEST_TMP) + "/cli_lammps";
  std::system(("rm -rf '" + dir + "'").c_str());
  const Run e =
      run("dem export-lammps --lx 24 --ly 4 --fill-depth 14 --depth 6 --travel 2 --alphas 90 --quiet -o " + dir);
  REQUIRE(e.status == 0);
  CHECK_THAT(e.out, Contains("exported 1 plate angle(s)"));
  CHECK(std::ifstream(dir + "/alpha_90.000/in.drag").good());
  CHECK(std::ifstream(dir + "/alpha_90.000/data.grains").good());
  CHECK(std::ifstream(dir + "/bed.grftdem").good());
  const Run i = run("dem import-lammps " + dir);
  CHECK(i.status == 2);
  CHECK_THAT(i.out, Contains("no angle has a forces.txt yet"));
  const Run n = run("dem import-lammps " + dir + "/missing");
  CHECK(n.status == 2);
  CHECK_THAT(n.out, Contains("not a directory written by grft dem export-lammps"));
  const Run a = run("dem export-lammps --alphas 200 --quiet -o " + dir + "_bad");
  CHECK(a.status == 2);
  CHECK_THAT(a.out, Contains("[0, 180]"));
}

TEST_CASE("dem export --engine liggghts and dem import: small scenes out, and refusals", "[cli][dem][liggghts]") {
  // Every refusal before a bed is prepared; then a tiny mesh scene and a tiny section scene
  // written (about 900 and 600 grains), and the import of a scene LIGGGHTS has not run.
  const std::string dir = std::string(GRFT_TEST_TMP) + "/cli_liggghts";
  std::system(("rm -rf '" + dir + "' '" + dir + "_section'").c_str());
  refused_before_bed("dem export --quiet -o " + dir, {
      {"--engine lammps --shape cylinder", "not written for LAMMPS yet"},
      {"--engine foo", "expected liggghts or lammps"},
      {"--engine liggghts --series x.csv", "is for a run here"},
      {"--engine liggghts --json", "is for a run here"},
      {"--engine liggghts --no-rotation", "turning"},
      {"--engine liggghts --shape cylinder --omega-axis 0,0,1 --omega 1 --duration 0.1", "turns about y only"},
  });
  const std::string rolling = std::string(GRFT_SOURCE_DIR) + "/data/media/glass_ding2011_rolling.json";
  refused_before_bed("dem export --quiet -o " + dir, {{("--engine liggghts --medium " + rolling).c_str(), "rolling"}});
  const Run m = run("dem export --engine liggghts --shape sphere --size 0.0096 --lx 12 --ly 8 --fill-depth 8 --depth 3 "
                    "--travel 0.3 --quiet -o " + dir);
  INFO(m.out);
  REQUIRE(m.status == 0);
  CHECK_THAT(m.out, Contains("wrote " + dir + " for LIGGGHTS") && Contains("mapped approximately"));
  for (const char* f : {"/in.liggghts", "/data.grains", "/intruder.stl", "/bed.grftdem", "/run-liggghts", "/slurm.sh",
                        "/grft-scene.txt", "/grft-samples.txt"})
    CHECK(std::ifstream(dir + f).good());
  const Run i = run("dem import " + dir);
  CHECK(i.status == 2);
  CHECK_THAT(i.out, Contains("forces.txt: missing"));
  const Run s = run("dem export --engine liggghts --shape cylinder --size 0.0128 --lx 16 --ly 4 --fill-depth 10 "
                    "--depth 4 --velocity 0.1,0 --travel 0.3 --quiet -o " + dir + "_section");
  INFO(s.out);
  REQUIRE(s.status == 0);
  std::ifstream deck(dir + "_section/in.liggghts");
  const std::string text((std::istreambuf_iterator<char>(deck)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Contains("boundary f p fm") && !Contains("yplane"));
  const Run n = run("dem import " + dir + "/missing");
  CHECK(n.status == 2);
  CHECK_THAT(n.out, Contains("not a directory written by grft dem export --engine liggghts"));
}

TEST_CASE("dem commands refuse impossible parameters before running anything", "[cli][dem]") {
  const std::string out = std::string(GRFT_TEST_TMP) + "/never_written.grftdem";
  std::remove(out.c_str());
  Run r = run("dem bed --fraction 0.9 -o " + out);
  CHECK(r.status == 2);
  CHECK_THAT(r.out, Contains("target_fraction"));
  r = run("dem bed --ly 2 -o " + out);
  CHECK(r.status != 0);
  CHECK_THAT(r.out, Contains("too thin"));
  r = run("dem bed --dt-safety 2 -o " + out);
  CHECK(r.status == 2);
  CHECK_THAT(r.out, Contains("dt_safety"));
  r = run("dem plate-sweep --alpha-step 7 -o " + out + ".csv --quiet");
  CHECK(r.status == 2);
  CHECK_THAT(r.out, Contains("--alpha-step"));
  r = run("dem intruder --shape ellipse --bed " + out);
  CHECK(r.status != 0);
  r = run("dem wedge-fit --table " + out + ".missing.csv");
  CHECK(r.status == 2);
  CHECK_THAT(r.out, Contains("missing.csv"));
  CHECK_FALSE(std::ifstream(out).good());
}

TEST_CASE("dem intruder checks every option before it prepares a bed (issue 18)", "[cli][dem]") {
  // Each refusal exits 2 with the option's problem, and no bed is prepared first (no "bed:" line).
  const std::string base = "dem intruder --quiet";
  refused_before_bed(base, {
      {"--shape ellipse --size 0.02", "--height"},
      {"--speed 0", "drag speed"},
      // A NaN or an infinity is named as such, not taken for a body at rest (issue 37): on the
      // plain drag's path and on the motion path (--auto-bed takes it).
      {"--speed nan", "drag speed must be a finite number, got nan"},
      {"--speed nan --auto-bed", "--speed, the drag speed, must be positive and finite (m/s), got nan"},
      {"--velocity nan,0", "--velocity must be finite (m/s), got nan"},
      {"--omega inf --duration 0.1", "--omega must be finite (rad/s), got inf"},
      {"--omega 1 --duration nan", "--duration must be positive and finite (s), got nan"},
      {"--travel -1 --auto-bed", "--travel must be positive and finite (PD), got -1"},
      {"--shape cylinder --alpha 45", "--alpha is for --shape plate"},
      {"--velocity 0,-5", "at most 2 m/s"},
      {"--velocity 0", "VX,VZ"},
      {"--motion 1,2,3", "VX,VZ,OMEGA,DURATION"},
      {"--motion 0.1,0,0,x", "not a number"},
      {"--omega 10", "--duration"},
      {"--velocity 0,-0.1 --travel 200", "floor"},
      {"--velocity 0.1,0 --travel 500", "wall"},
      {"--section /nonexistent.txt", "nonexistent"},
      {"--medium /nonexistent.json", "nonexistent"},
      {"--shape hexagon", "--shape must be"},
      {"--sleep-speed -1", "sleep speed"},
      {"--sleep-speed 0.01 --sleep-force 0", "sleep force"},
      {"--sleep-speed 0.01 --sleep-time -1", "sleep time"},
      {"--sleep-speed 0.01 --sleep-margin -2", "sleep margin"},
      {"--mu-roll 2", "mu_roll"},
      {"--settle-speed 0", "settle_speed"},
      {"--settle-speed nan", "settle_speed"},
      {"--mu-roll -0.1", "mu_roll"},
      {"--omega 3 --duration 0.1 --omega-axis 0,0,1", "mesh intruder"},
      {"--shape sphere --omega 3 --duration 0.1 --omega-axis 0,0,0 --auto-bed", "non-zero"},
      {"--shape sphere --omega 3 --duration 0.1 --omega-axis 1,2 --auto-bed", "AX,AY,AZ"},
      {"--margin-scale 2", "give --auto-bed"},
      {"--auto-bed --margin-scale 0.1", "margin_scale"},
      {"--shape sphere --auto-bed --margin-scale 20", "margin_scale"}});
  // A mesh file's unit: the same --unit as force and mesh check, checked before the bed.
  const std::string tet = std::string(GRFT_TEST_TMP) + "/dem_tet.off";
  std::ofstream(tet) << "OFF\n4 4 0\n0 0 0\n10 0 0\n0 10 0\n0 0 10\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string both = "--mesh " + tet + " --unit mm --mesh-scale 0.001", feet = "--mesh " + tet + " --unit ft";
  refused_before_bed(base, {{both.c_str(), "not both"}, {feet.c_str(), "expected m, cm, mm or in"}});
  // --k on a medium whose stiffness comes from the material is refused, not silently ignored.
  const std::string mat = std::string(GRFT_TEST_TMP) + "/material.json";
  std::ofstream(mat) << R"({"name": "m", "source": "s", "grains": {"diameters_m": [0.003], "density_kg_m3": 2500},
    "contact": {"youngs_modulus_Pa": 1e8, "poisson_ratio": 0.3, "damping_gn": 15, "friction_grain_grain": 0.3,
    "friction_grain_intruder": 0.3}})";
  const Run k = run(base + " --medium " + mat + " --k 1e6");
  CHECK(k.status == 2);
  CHECK_THAT(k.out, Contains("Young's modulus"));
  CHECK_THAT(k.out, !Contains("bed:"));
  // plate-sweep takes --alphas, and checks them before the bed too.
  const Run a = run("dem plate-sweep --alphas 30,45,90 --quiet -o " + std::string(GRFT_TEST_TMP) + "/never.csv");
  CHECK(a.status == 2);
  CHECK_THAT(a.out, Contains("start at 0 and end at 180"));
  CHECK_THAT(a.out, !Contains("bed:"));
}

TEST_CASE("dem generic-sweep refuses grids and paths that cannot make a table, before any bed (issue 19)",
          "[cli][dem]") {
  const std::string base = "dem generic-sweep --quiet -o " + std::string(GRFT_TEST_TMP) + "/never_generic.csv";
  refused_before_bed(base, {{"--betas -90,0,45,90", "symmetric"},
                            {"--gammas 0,45,90", "[-90, 90]"},
                            {"--betas -90,90 --gammas -90,0,90", "at least 3"},
                            {"--betas -90,0,90 --beta-step 30", "not both"},
                            {"--beta-step 7", "divide 180"},
                            {"--depth 5", "below the surface"},
                            {"--window-travel 0", "window_travel"},
                            {"--speed 3", "2 m/s"}});
  refused_before_bed(base, {{"--probe 100,0", "--probe takes BETA,GAMMA"},
                            {"--probe 45", "--probe takes BETA,GAMMA"},
                            {"--probe x,45", "--probe takes BETA,GAMMA"}});
  refused_before_bed("dem calibrate --quiet", {{"--depth 5", "below the surface"},
                                               {"--plate-width 0", "plate_width"},
                                               {"--bed /nonexistent.grftdem", "--fill-depth"}});
}

TEST_CASE("dem: the medium preset runs the paper's scene to the bit, and progress leaves stderr's format alone",
          "[cli][dem]") {
  // One bed, made with progress on: the bed's report after the progress lines keeps its own
  // number format (the time step in seconds, not "0.0000").
  const std::string bed = std::string(GRFT_TEST_TMP) + "/fmt_bed.grftdem";
  const std::string box = " --lx 12 --ly 3.6 --fill-depth 7";
  const Run p = run("dem bed" + box + " -o " + bed);
  REQUIRE(p.status == 0);
  CHECK_THAT(p.out, Contains("time step 3.48"));
  CHECK_THAT(p.out, !Contains("time step 0.0000"));
  // The same tiny drag in it with the default medium and with data/media/glass_ding2011.json:
  // identical JSON apart from the timings and the medium's name.
  const std::string scene = "dem intruder" + box + " --bed " + bed + " --depth 2.5 --travel 1 --shape square "
                            "--size 0.005 --json --threads 2";
  const Run a = run(scene + " --quiet", false);
  const Run b =
      run(scene + " --quiet --medium " + std::string(GRFT_SOURCE_DIR) + "/data/media/glass_ding2011.json", false);
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  for (auto* j : {&ja, &jb})
    for (const char* k : {"wall_s", "particle_steps_per_s"}) j->erase(k);
  CHECK(ja == jb);
  // A run with sleeping grains says so in its JSON (its forces are not a full run's).
  CHECK(ja["sleep"]["on"] == false);
  const Run c = run(scene + " --quiet --sleep-speed 0.05 --sleep-margin 2", false);
  REQUIRE(c.status == 0);
  const auto jc = nlohmann::json::parse(c.out);
  CHECK(jc["sleep"]["on"] == true);
  CHECK(jc["sleep"]["speed_m_s"] == 0.05);
  CHECK(jc["sleep"]["margin_diameters"] == 2.0);
  CHECK(jc["sleep"]["asleep_fraction_at_end"].get<double>() >= 0.0);
  CHECK(jc["sleep"]["asleep_fraction_at_end"].get<double>() <= 1.0);
}

namespace {
// A table's data rows and its metadata without the timing and per-run lines (what a resumed run
// may legitimately differ in).
std::string table_content(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream out;
  std::string line;
  while (std::getline(in, line))
    if (line.find("wall") == std::string::npos && line.find("particle_steps") == std::string::npos &&
        line.find("rate") == std::string::npos)
      out << line << '\n';
  return out.str();
}
}  // namespace

namespace {
// The number of finished angles of a sweep writing `out` (its part files in out.parts/).
int parts_done(const std::string& out) {
  int n = 0;
  for (const char* a : {"0.000", "90.000", "180.000"}) n += std::ifstream(out + ".parts/alpha_" + a + ".csv").good();
  return n;
}
// Runs the CLI with `args` in the background and kills it with SIGKILL (no chance to clean up)
// `delay_s` after `parts` angles of the sweep writing `out` are done. Returns false if the run
// ended by itself first (the kill point was not reached).
bool kill_after_parts(const std::string& args, const std::string& out, int parts, double delay_s) {
  const std::string cmd = "exec " + std::string(GRFT_CLI) + " " + args + " > /dev/null 2>&1";
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int st = 0;
  while (parts_done(out) < parts) {
    if (waitpid(pid, &st, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
  if (waitpid(pid, &st, WNOHANG) == pid) return false;
  ::kill(pid, SIGKILL);
  waitpid(pid, &st, 0);
  return WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL;
}
}  // namespace

TEST_CASE("dem plate-sweep killed with SIGKILL at several points and resumed ends with the same table (issue 18)",
          "[cli][dem]") {
  // A tiny sweep (3 angles, 1 PD each, in a 1,200-grain bed) run whole, then from scratch killed
  // (SIGKILL) at points set by its progress, not by the clock (a loaded machine moves the clock):
  // just as the first angle's part is written, and a tenth of an angle's time into the last
  // angle; then run again to the end: every resumed table equals the uninterrupted one, row by
  // row and in every parameter (wall times aside).
  const std::string dir = std::string(GRFT_TEST_TMP) + "/kill", bed = dir + "/bed.grftdem";
  std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str());
  const std::string scene = "--lx 20 --ly 3.6 --fill-depth 14 --seed 7 --quiet --threads 1";
  REQUIRE(run("dem bed " + scene + " -o " + bed).status == 0);
  const std::string sweep =
      "dem plate-sweep " + scene + " --bed " + bed + " --depth 5 --travel 1 --alphas 0,90,180 -o ";
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(run(sweep + dir + "/whole.csv").status == 0);
  const double angle_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 3;
  const std::string reference = table_content(dir + "/whole.csv");
  REQUIRE(reference.find("alpha_deg") != std::string::npos);
  struct Point {
    int parts;
    double delay_s;
  };
  for (const Point p : {Point{1, 0.0}, Point{2, 0.1 * angle_s}}) {
    const std::string out = dir + "/killed_after_" + std::to_string(p.parts) + ".csv";
    INFO("killed " << p.delay_s << " s after " << p.parts << " of 3 angles (an angle takes about " << angle_s << " s)");
    REQUIRE(kill_after_parts(sweep + out, out, p.parts, p.delay_s));
    CHECK(parts_done(out) < 3);
    CHECK_FALSE(std::ifstream(out).good());  // killed before the end: no table, not half of one
    const Run resumed = run(sweep + out);
    REQUIRE(resumed.status == 0);
    CHECK(table_content(out) == reference);
  }
}

TEST_CASE("force: a 2D shape in any direction and turning, with li2013 and a generic table, as the library gives it "
          "(issue 19)", "[cli]") {
  const std::string gen = std::string(GRFT_TEST_TMP) + "/generic_li.csv";
  GenericTable::from_li2013(Li2013(), 15.0).write_csv(gen);
  const std::string base =
      "force --shape cylinder --diameter 0.0254 --depth 0.04 --json --velocity 0.05,0,-0.1 --omega 0,4,0";
  Options2D o;
  o.velocity = {0.05, -0.1};
  o.omega = 4.0;
  const Polygon2 poly = CrossSection::cylinder(0.0254).discretise(256);
  for (const auto& [model, medium] : {std::pair<std::string, Medium2D>{"li2013", Li2013()},
                                      {"generic:" + gen, GenericTable::read_csv(gen)},
                                      {gen, GenericTable::read_csv(gen)}}) {
    const Run r = run(base + " --model " + model);
    INFO(model << "\n" << r.out);
    REQUIRE(r.status == 0);
    const auto j = nlohmann::json::parse(r.out);
    const Wrench2D w = integrate(medium, poly, {0.04, 0.1}, o);
    CHECK(j.at("Fx").get<double>() == w.Fx);
    CHECK(j.at("Fz").get<double>() == w.Fz);
    CHECK(j.at("My").get<double>() == w.My);
    CHECK(j.at("inputs").at("omega").at(1).get<double>() == 4.0);
  }
  // The leading-face columns of a table that has none, a plate table moving down, motions out
  // of the plane: refused, saying why.
  const std::string shape = "force --shape cylinder --diameter 0.0254 --depth 0.04";
  check_refused(shape + " --model generic-leading:" + gen, "--velocity", {"0,0,-0.1"}, "lead_alpha_x_N_m3");
  check_refused(shape, "--velocity", {"0,0,-0.1"}, "horizontal drag only");
  check_refused(shape + " --model li2013", "--velocity", {"0,0.1,0"}, "x-z plane");
  check_refused(shape + " --model li2013", "--omega", {"1,0,0", "0,0,2"}, "about y only");
  check_refused(shape, "--model", {"generic:/nonexistent.csv"}, "cannot open");
}

TEST_CASE("force: Li 2013's tension rule, clipped by default, published with --tension allowed (issue 20)", "[cli]") {
  // The command against the library in 2D (to the bit: the same code path) for both rules; the
  // published law pulls the cylinder's bottom down, the clipped one does not, so they differ.
  const Polygon2 poly = CrossSection::cylinder(0.0254).discretise(256);
  const std::string base = "force --shape cylinder --diameter 0.0254 --depth 0.04 --json --model li2013";
  double fz[2];
  int k = 0;
  for (const auto& [flag, rule] : {std::pair<std::string, TensionRule>{"", TensionRule::clipped},
                                   {" --tension allowed", TensionRule::allowed}}) {
    const Run r = run(base + flag);
    INFO(flag << "\n" << r.out);
    REQUIRE(r.status == 0);
    const auto j = nlohmann::json::parse(r.out);
    const Wrench2D w =
        integrate(Li2013(Li2013::kZetaGlassBeads, Li2013Coefficients::generic(), rule), poly, {0.04, 0.1});
    CHECK(j.at("Fx").get<double>() == w.Fx);
    CHECK(j.at("Fz").get<double>() == w.Fz);
    CHECK(j.at("inputs").at("tension").get<std::string>() == (rule == TensionRule::clipped ? "clipped" : "allowed"));
    fz[k++] = w.Fz;
  }
  CHECK(std::abs(fz[0] - fz[1]) > 1e-3 * std::abs(fz[1]));
  // Only Li has the rule; an unknown rule is refused.
  check_refused("force --shape cylinder --diameter 0.0254 --depth 0.04 --tension allowed", "--model", {"wedge"},
                "--tension is Li 2013's rule");
  check_refused("force --body sphere --radius 0.02 --pose 0,0,-0.01 --tension allowed", "--model", {"rft3d"},
                "--tension is Li 2013's rule");
  check_refused(base, "--tension", {"off"}, "--tension");
}

TEST_CASE("force: a 3D body under a generic table, as the library gives it, and refusals (issue 19)", "[cli]") {
  // --model generic:FILE (and a generic table's bare file name) on a 3D body: Generic3D of the
  // same table, to the bit (the same code path); the JSON names the law and its table.
  const std::string gen = test::source_path("data/tables/generic_glass_ding2011.csv");
  const std::string base =
      "force --body sphere --radius 0.02 --segments 32 --pose 0,0,-0.01 --json --velocity 0.06,0.02,-0.08";
  const Evaluator ev(std::make_shared<const Surface>(primitives::sphere(0.02, 32, 17)),
                     Generic3D(GenericTable::read_csv(gen)));
  auto ws = ev.make_workspace();
  Pose X;
  X.p_WB = Eigen::Vector3d(0, 0, -0.01);
  Twist V;
  V.v_WB = Eigen::Vector3d(0.06, 0.02, -0.08);
  const Wrench3D w = ev.evaluate(X, V, {}, ws);
  REQUIRE(w.F.z() > 0);
  for (const std::string& model : {"generic:" + gen, gen}) {
    const Run r = run(base + " --model " + model);
    INFO(model << "\n" << r.out);
    REQUIRE(r.status == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j.at("Fx").get<double>() == w.F.x());
    CHECK(j.at("Fz").get<double>() == w.F.z());
    CHECK(j.at("inputs").at("medium").at("law").get<std::string>() == "generic table (Treers 3D decomposition)");
    CHECK(j.at("inputs").at("medium").at("table_source").get<std::string>() == "dem");
  }
  const std::string body = "force --body sphere --radius 0.02 --pose 0,0,-0.01";
  check_refused(body, "--model", {"generic:/nonexistent.csv"}, "cannot open");
  check_refused(body, "--model", {"/nonexistent.csv"}, "cannot open");
  const std::string plate = "generic-leading:" + test::source_path("data/tables/dem_glass_ding2011.csv");
  check_refused(body, "--model", {plate.c_str()}, "beta_deg");
}

TEST_CASE("table fit-li2013: Li's own table fitted gives Li's coefficients and zeta, and its shape distance is 0 "
          "(issue 19)", "[cli]") {
  const std::string gen = std::string(GRFT_TEST_TMP) + "/generic_fit.csv";
  GenericTable::from_li2013(Li2013(2.5e5), 15.0).write_csv(gen);
  const Run r = run("table fit-li2013 --json " + gen);
  INFO(r.out);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j.at("zeta_N_m3").get<double>() == Approx(2.5e5).epsilon(1e-9));
  CHECK(j.at("coefficients").at("D10").at("value").get<double>() == Approx(0.088).margin(1e-9));
  CHECK(j.at("coefficients").at("B-11").at("li2013").get<double>() == 0.055);
  CHECK(j.at("rms_vs_li_published_over_zeta").get<double>() < 1e-9);
  CHECK(j.at("chi2_dof").is_null());  // no errors in the table
  const Run c = run("table check " + gen);
  CHECK(c.status == 0);
  CHECK_THAT(c.out, Contains("generic table, 13 x 13 nodes"));
}

TEST_CASE("table coarsen-check: the interpolation error of a coarser grid against the table's own errors (issue 19)",
          "[cli]") {
  // Li's law every 15 degrees with errors of 5% and of 0.001% of zeta: a 30-degree grid
  // interpolates the dropped nodes well within the first (rms below 1), far outside the second.
  const Li2013 li;
  for (const double rel : {0.05, 1e-5}) {
    std::vector<GenericRow> rows = GenericTable::from_li2013(li, 15.0).rows();
    for (auto& r : rows) r.alpha_x_err = r.alpha_z_err = rel * li.zeta();
    TableMetadata m;
    m.set("source", "file");
    const std::string f = std::string(GRFT_TEST_TMP) + "/coarsen.csv";
    GenericTable(rows, m).write_csv(f);
    const Run r = run("table coarsen-check --every 2 " + f);
    INFO(r.out);
    REQUIRE(r.status == 0);
    for (const char* how : {"tensor: rms ", "crease: rms "}) {  // the 30-degree grid admits both
      const auto at = r.out.find(how);
      REQUIRE(at != std::string::npos);
      const double rms = std::stod(r.out.substr(at + std::string(how).size()));
      CHECK((rel > 1e-3 ? rms < 1.0 : rms > 10.0));
    }
    CHECK_THAT(r.out, Contains("30 x 30 deg"));
  }
  // --against: the whole table at another file's points that are not its nodes, each counted
  // once (here the 15-degree table's, against its own 30-degree subset written out: 120 such
  // nodes, 12 of them mirror copies on the rows gamma = +-90, so 108, as --every 2 drops).
  {
    const std::string fine = std::string(GRFT_TEST_TMP) + "/coarsen.csv";
    const GenericTable t = GenericTable::read_csv(fine);
    std::vector<GenericRow> rows;
    for (const GenericRow& r : t.rows())
      if (std::fmod(r.beta_deg, 30.0) == 0.0 && std::fmod(r.gamma_deg, 30.0) == 0.0) rows.push_back(r);
    TableMetadata m;
    m.set("source", "file");
    const std::string coarse = std::string(GRFT_TEST_TMP) + "/coarsen30.csv";
    GenericTable(rows, m).write_csv(coarse);
    const Run r = run("table coarsen-check --every 1 " + coarse + " --against " + fine);
    INFO(r.out);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.out, Contains("at the 108 points of"));
    CHECK_THAT(r.out, Contains("crease: rms "));
    check_refused("table coarsen-check", "--every 1", {fine.c_str()}, "only with --against");
    // The decision the default rests on (docs/model.md 5b): the shipped 30-degree table at its
    // own six DEM probes, rms 4.59 standard errors under the tensor interpolant and 2.01 under
    // the crease one (the probes file's columns in another order than a table's).
    const std::string shipped = std::string(GRFT_SOURCE_DIR) + "/data/tables/generic_glass_ding2011.csv";
    const Run p = run("table coarsen-check --every 1 " + shipped + " --against " + shipped + ".probes.csv");
    INFO(p.out);
    REQUIRE(p.status == 0);
    CHECK_THAT(p.out, Contains("at the 6 points of"));
    const auto rms_of = [&](const std::string& how) {
      const auto at = p.out.find(how + ": rms ");
      REQUIRE(at != std::string::npos);
      return std::stod(p.out.substr(at + how.size() + 6));
    };
    CHECK(rms_of("tensor") == Approx(4.59).margin(0.005));
    CHECK(rms_of("crease") == Approx(2.01).margin(0.005));
    check_refused("table coarsen-check --every 1 " + fine, "--against", {fine.c_str()}, "nothing is held out");
    // A points file that cannot be read as measured points is refused, naming the file and line.
    const std::string dir = std::string(GRFT_TEST_TMP);
    const std::string no_err = dir + "/points_no_err.csv", out_of = dir + "/points_out.csv",
                      negative = dir + "/points_neg.csv", empty = dir + "/points_empty.csv";
    const std::string head = "beta_deg,gamma_deg,alpha_x_N_m3,alpha_z_N_m3,alpha_x_err_N_m3,alpha_z_err_N_m3\n";
    std::ofstream(no_err) << "beta_deg,gamma_deg,alpha_x_N_m3,alpha_z_N_m3\n7.5,7.5,1,2\n";
    std::ofstream(out_of) << head << "7.5,7.5,1,2,0.1,0.1\n100,7.5,1,2,0.1,0.1\n";
    std::ofstream(negative) << head << "7.5,7.5,1,2,-0.1,0.1\n";
    std::ofstream(empty) << head;
    check_refused("table coarsen-check --every 1 " + coarse, "--against", {no_err.c_str()}, "alpha_x_err_N_m3");
    check_refused("table coarsen-check --every 1 " + coarse, "--against", {out_of.c_str()}, "points_out.csv:3");
    check_refused("table coarsen-check --every 1 " + coarse, "--against", {negative.c_str()}, "errors >= 0");
    check_refused("table coarsen-check --every 1 " + coarse, "--against", {empty.c_str()}, "no rows");
  }
  CHECK(run("table coarsen-check --every 5 " + std::string(GRFT_TEST_TMP) + "/coarsen.csv").status == 2);
  // A table without errors has nothing to compare with; a plate table is not a generic table.
  const std::string plain = std::string(GRFT_TEST_TMP) + "/coarsen_plain.csv";
  GenericTable::from_li2013(Li2013(), 15.0).write_csv(plain);
  check_refused("table coarsen-check", "--every 2", {plain.c_str()}, "no error columns");
  const std::string wedge = std::string(GRFT_SOURCE_DIR) + "/data/tables/wedge_ding2011.csv";
  check_refused("table coarsen-check", "--every 2", {wedge.c_str()}, "beta_deg,gamma_deg");
  check_refused("table fit-li2013", "", {wedge.c_str()}, "beta_deg,gamma_deg");
  check_refused("force --shape cylinder --diameter 0.0254 --depth 0.04 --velocity 0,0,-0.1", "--model",
                {("generic:" + wedge).c_str()}, "beta_deg,gamma_deg");
}

TEST_CASE("2D and 3D share model names, or the refusal lists what runs where (issue 17)", "[cli][errors]") {
  // A 3D law asked of the 2D engine names the models it takes and how to run the law in 3D.
  const Run r = run("force --shape cylinder --diameter 0.0254 --depth 0.04 --model rft3d");
  CHECK(r.status == 2);
  CHECK_THAT(r.out, Contains(std::string("takes ") + grft::model_names_2d()) && Contains("--body"));
  CHECK(lines(r.out) == 1);
  // "table" names a plate table in both engines (its --table; none: the wedge model), so the
  // 2D sweep under it is the wedge model's to the last digit.
  const std::string sweep = "sweep-depth --shape square --side 0.02 --from 0.02 --to 0.04 --step 0.01 --model ";
  const Run t = run(sweep + "table"), w = run(sweep + "wedge");
  CHECK(t.status == 0);
  CHECK(t.out == w.out);
  const Run tt = run(sweep + "table --table " + std::string(GRFT_SOURCE_DIR) + "/data/tables/dem_glass_ding2011.csv"),
            td = run(sweep + std::string(GRFT_SOURCE_DIR) + "/data/tables/dem_glass_ding2011.csv");
  CHECK(tt.status == 0);
  CHECK(tt.out.substr(tt.out.find("depth_m")) == td.out.substr(td.out.find("depth_m")));
  // A name that is neither a model nor a file says both.
  const Run m = run("force --shape cylinder --diameter 0.0254 --depth 0.04 --model rtf3d");
  CHECK(m.status == 2);
  CHECK_THAT(m.out, Contains("not a model name, and cannot open 'rtf3d'"));
  // --help groups the 2D and the 3D options.
  const Run h = run("force --help");
  CHECK(h.status == 0);
  CHECK_THAT(h.out, Contains("2D: a long intruder's cross-section") && Contains("3D: a body (--mesh or --body)"));
  CHECK(h.out.find("2D: a long") < h.out.find("--diameter"));
  CHECK(h.out.find("3D: a body") < h.out.find("--body-diameter"));
}

TEST_CASE("3D: gravity is a medium parameter, and the JSON echoes every medium parameter (issue 17)",
          "[cli][3d]") {
  const std::string base = "force --body sphere --radius 0.02 --pose 0,0,-0.03 --model rft3d --json";
  const auto j = nlohmann::json::parse(run(base).out);
  const auto moon = nlohmann::json::parse(run(base + " --gravity 1.62").out);
  // xi_n = rho_c g (...) is linear in g, and so is every element's stress.
  CHECK(moon.at("Fx").get<double>() == Approx(j.at("Fx").get<double>() * 1.62 / 9.81).epsilon(1e-12));
  CHECK(moon.at("Fz").get<double>() == Approx(j.at("Fz").get<double>() * 1.62 / 9.81).epsilon(1e-12));
  const auto& m = moon.at("inputs").at("medium");
  CHECK(m.at("gravity").get<double>() == 1.62);
  CHECK(m.at("rft_density").get<double>() == 1530.0);
  CHECK(m.at("rft_mu").get<double>() == 0.36);
  CHECK(m.at("rft_mu_surface").get<double>() == 0.27);
  CHECK(m.at("xi_n").get<double>() == Approx(Rft3D(Rft3D::Parameters{1530.0, 0.36, 0.27, 1.62}).xi_n()));
  const auto li =
      nlohmann::json::parse(run("force --body sphere --radius 0.02 --pose 0,0,-0.03 --model li2013 --json").out);
  CHECK(li.at("inputs").at("medium").at("zeta").get<double>() == Li2013::kZetaGlassBeads);
  const auto tb = nlohmann::json::parse(run("force --body sphere --radius 0.02 --pose 0,0,-0.03 --json").out);
  CHECK(tb.at("inputs").at("medium").at("table_source") == "wedge");
  CHECK(tb.at("inputs").at("medium").at("horizontal_tolerance").get<double>() == kHorizontalTolerance);
  check_refused(base, "--gravity", {"0", "-9.81", "nan"}, "gravity");
}

TEST_CASE("3D: --lead-ramp is validated, echoed and makes the force continuous (issue 17)", "[cli][3d]") {
  const std::string foot = "force --body box --size 0.04,0.04,0.01 --cell 0.005 --pose 0,0,-0.03 --model li2013 --json";
  const auto fz = [&](const std::string& extra) {
    return nlohmann::json::parse(run(foot + extra).out).at("Fz").get<double>();
  };
  const double a = fz(" --lead-ramp 0.05 --velocity 0.1,0,0"), b = fz(" --lead-ramp 0.05 --velocity 0.1,0,-1e-8");
  CHECK(std::abs(a - b) <= 1e-4 * std::abs(a));
  CHECK(std::abs(fz(" --velocity 0.1,0,0") - fz(" --velocity 0.1,0,-1e-8")) > 0.1 * std::abs(a));
  CHECK(nlohmann::json::parse(run(foot + " --lead-ramp 0.05").out).at("inputs").at("lead_ramp").get<double>() == 0.05);
  check_refused(foot, "--lead-ramp", {"-0.1", "1", "nan"}, "--lead-ramp");
}

TEST_CASE(
    "the underside weight option in 2D and 3D: validated, echoed, and exactly w times a pressed body's force (issue "
    "20)",
    "[cli][underside]") {
  // Pressed down, every leading face of a cylinder or sphere looks down: the force is w times
  // the plain one (to the JSON's digits).
  const std::string rod =
      "force --shape cylinder --diameter 0.0254 --depth 0.04 --velocity 0,0,-0.1 --model li2013 --json";
  const std::string ball =
      "force --body sphere --radius 0.0127 --pose 0,0,-0.04 --velocity 0,0,-0.1 --model li2013 --json";
  for (const std::string& base : {rod, ball}) {
    INFO(base);
    const auto j1 = nlohmann::json::parse(run(base).out),
               j9 = nlohmann::json::parse(run(base + " --underside-weight 0.9").out);
    CHECK(j9.at("Fz").get<double>() == Approx(0.9 * j1.at("Fz").get<double>()).epsilon(1e-12));
    CHECK(j9.at("inputs").at("underside_weight").get<double>() == 0.9);
    CHECK(j1.at("inputs").at("underside_weight").get<double>() == 1.0);
    check_refused(base, "--underside-weight", {"0", "-0.5", "1.5", "nan"}, "--underside-weight");
    CHECK(j1.at("inputs").at("underside_weight_from") == "law default");
    CHECK(j9.at("inputs").at("underside_weight_from") == "option");
  }
  // Without the option each law takes its own: 0.85 for a DEM generic table's whole plate
  // (docs/model_error.md), said in the text output and the JSON; its leading face the plain sum.
  const std::string gen = test::source_path("data/tables/generic_glass_ding2011.csv");
  for (const std::string& base : {rod, ball}) {
    const std::string g = base.substr(0, base.find(" --model")) + " --model generic:" + gen;
    INFO(g);
    const auto d = nlohmann::json::parse(run(g + " --json").out);
    const auto p = nlohmann::json::parse(run(g + " --json --underside-weight 1").out);
    const auto l = nlohmann::json::parse(
        run(base.substr(0, base.find(" --model")) + " --model generic-leading:" + gen + " --json").out);
    CHECK(d.at("inputs").at("underside_weight").get<double>() == 0.85);
    CHECK(d.at("inputs").at("underside_weight_from") == "law default");
    CHECK(d.at("Fz").get<double>() == Approx(0.85 * p.at("Fz").get<double>()).epsilon(1e-12));
    CHECK(l.at("inputs").at("underside_weight").get<double>() == 1.0);
    CHECK_THAT(run(g).out, Contains("underside weight 0.85") && Contains("the law's default"));
  }
}

TEST_CASE("meshes in other units: --unit, a size warning, and refusals (issue 16, defects 2 and 7)",
          "[cli][3d][errors]") {
  // A 40 mm cube written in millimetres: read as metres it is a 40 m body. grft says so on
  // stderr and in the JSON, and --unit mm (or --mesh-scale 1e-3) reads it right.
  const std::string mm = std::string(GRFT_TEST_TMP) + "/cube_mm.off";
  write_file_atomic(mm, [](std::ostream& o) {
    o << "OFF\n8 12 0\n-20 -20 -20\n20 -20 -20\n20 20 -20\n-20 20 -20\n-20 -20 20\n20 -20 20\n20 20 20\n-20 20 20\n"
         "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n";
  });
  const Run c = run("mesh check " + mm);
  CHECK(c.status == 0);
  CHECK_THAT(c.out, Contains("size 40 m") && Contains("warning") && Contains("--unit mm"));
  const Run u = run("mesh check " + mm + " --unit mm");
  CHECK(u.status == 0);
  CHECK_THAT(u.out, Contains("size 0.04 m") && Contains("area 0.0096 m^2"));
  CHECK(u.out.find("warning") == std::string::npos);
  const std::string f = "force --mesh " + mm + " --pose 0,0,-0.05 --model rft3d --json";
  const auto jm = nlohmann::json::parse(run(f + " --unit mm", false).out);
  const auto js = nlohmann::json::parse(run(f + " --mesh-scale 0.001", false).out);
  CHECK(jm.at("Fx").get<double>() == js.at("Fx").get<double>());
  CHECK(jm.at("warnings").empty());
  const auto jw = nlohmann::json::parse(run("force --mesh " + mm + " --pose 0,0,-50 --model rft3d --json", false).out);
  REQUIRE(jw.at("warnings").size() == 1);
  CHECK_THAT(jw.at("warnings")[0].get<std::string>(), Contains("40 m across"));
  // Refusals: an unknown unit, both spellings at once, a directory, a remesh size <= 0.
  Run r = run("mesh check " + mm + " --unit furlong");
  CHECK(r.status == 2);
  CHECK_THAT(r.out, Contains("expected m, cm, mm or in"));
  r = run("mesh check " + mm + " --unit mm --mesh-scale 0.001");
  CHECK(r.status == 2);
  CHECK_THAT(r.out, Contains("not both"));
  const std::string dir = std::string(GRFT_TEST_TMP) + "/a_directory.stl";
  std::system(("mkdir -p " + dir).c_str());
  r = run("mesh check " + dir);
  CHECK(r.status == 2);
  CHECK_THAT(r.out, Contains("a directory, not a mesh file"));
  check_refused("mesh check " + mm + " --unit mm", "--remesh", {"0", "-1"}, "--remesh must be a positive");
  check_refused("force --mesh " + mm + " --unit mm --pose 0,0,-0.05", "--remesh", {"0", "-1"},
                "--remesh must be a positive");
}

TEST_CASE("dem intruder: a mesh intruder turns about any axis (--omega-axis, issue 18)", "[cli][dem]") {
  // A bed of 225 grains at rest, written directly (no settling: the run lasts 20 ms), and a 1 cm
  // tetrahedron turning about the axis (0, 0, 2) at 5 rad/s: the segment's motion in the
  // JSON is the normalised axis times the rate.
  namespace dem = grft::dem;
  const std::string dir = std::string(GRFT_TEST_TMP), bed = dir + "/spin_bed.grftdem", tet = dir + "/spin_tet.off";
  std::ofstream(tet) << "OFF\n4 4 0\n0 0 0\n10 0 0\n0 10 0\n0 0 10\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const double lx = 14 * dem::kPD, ly = 14 * dem::kPD, r = 1.5e-3;
  dem::Grains g;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 9; ++k)
        g.add((i + 0.5) * lx / 5, (j + 0.5) * ly / 5, r + k * 2.05 * r, r, dem::GrainSpec{}.mass(2 * r));
  const dem::World w(dem::Box{lx, ly, false}, dem::GrainSpec{}, dem::ContactLaw{}, dem::Numerics{}, std::move(g));
  dem::write_checkpoint(bed, w, {(2 + 8 * 2.05) * r, 0.5, 1});  // the surface: the top layer's tops
  const std::string series = dir + "/spin_series.csv";
  const Run s = run("dem intruder --quiet --json --mesh " + tet + " --unit mm --bed " + bed +
                    " --lx 14 --ly 14 --depth 2 --omega 5 --omega-axis 0,0,2 --duration 0.02 --threads 1 --series " +
                    series);
  INFO(s.out);
  REQUIRE(s.status == 0);
  const auto j = nlohmann::json::parse(s.out);
  // --series: one row per sample, the last at the motion's end, the origin turning in place.
  std::ifstream in(series);
  std::string line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("time_s,", 0) == 0) {
      CHECK(line == "time_s,segment,x_m,y_m,z_m,depth_m,Fx,Fy,Fz,Mx,My,Mz");
      continue;
    }
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(std::stod(c));
    REQUIRE(v.size() == 12);
    rows.push_back(v);
  }
  REQUIRE(rows.size() == j.at("segments").at(0).at("samples").get<std::size_t>());
  REQUIRE(rows.size() >= 2);  // the last sample ends within one sample of the motion's end
  const double interval = rows[1][0] - rows[0][0];
  CHECK(rows.back()[0] <= 0.02 + 1e-12);
  CHECK(rows.back()[0] > 0.02 - interval - 1e-12);
  for (const auto& v : rows) {
    CHECK(v[2] == rows.front()[2]);  // x and y of the origin: it turns in place
    CHECK(v[3] == rows.front()[3]);
  }
  const auto& om = j.at("segments").at(0).at("omega_rad_s");
  CHECK(om.at(0).get<double>() == 0.0);
  CHECK(om.at(1).get<double>() == 0.0);
  CHECK(om.at(2).get<double>() == 5.0);
  CHECK(j.at("segments").at(0).at("velocity_m_s").at(0).get<double>() == 0.0);
}

TEST_CASE("the refusal matrix through the command (issue 37)", "[cli][errors][front]") {
  // Every case of tests/front/refusals.json, spelt as options of `grft force`: the front
  // layer's words, after the option as the command spells it. Shipped tables by name, run
  // from a folder that is not the source tree (the command must find them).
  int n = 0;
  for (const auto& c : grft_test::refusal_cases()) {
    if (!grft_test::door_takes(c, "command")) continue;
    const std::string name = c.at("name");
    std::string args = "force --depth 0.05 --model " + c.at("model").get<std::string>();
    if (c.contains("polygon")) {
      const std::string file = std::string(GRFT_TEST_TMP) + "/matrix_polygon.txt";
      std::ofstream f(file);
      for (const auto& p : c["polygon"]) f << p[0].get<double>() << ' ' << p[1].get<double>() << '\n';
      f.close();
      args += " --shape polygon --polygon " + file;
    } else {
      args += " --body sphere --radius 0.02";
    }
    for (const auto& [k, v] : c.at("options").items())
      args += " " + grft::option_name(k, grft::Spelling::command) + " " +
              (v.is_string() ? v.get<std::string>() : format_double(v.get<double>()));
    INFO(name << ": grft " << args);
    const Run r = run_in(GRFT_TEST_TMP, args);
    CHECK(r.status == 2);
    CHECK_THAT(r.out, Contains("grft: error: ") && Contains(grft_test::expected_refusal(c, grft::Spelling::command)));
    CHECK(lines(r.out) == 1);
    ++n;
  }
  CHECK(n == 18);
}

TEST_CASE("force: each engine refuses the other's options, naming them (issue 37)", "[cli][errors]") {
  // A 2D shape takes the 3D group's motion (--velocity, --omega) and nothing else of it; a 3D
  // body takes none of the 2D group. Before, --lead-ramp, --pose or --segments with a --shape,
  // and --resolution or --shape with a --body, were accepted and ignored.
  const std::string shape = "force --shape cylinder --diameter 0.0254 --depth 0.04 ";
  for (const char* opt : {"--lead-ramp 0.1", "--pose 0,0,-0.04", "--segments 32", "--radius 0.02", "--unit mm",
                          "--size 0.1,0.1,0.1"}) {
    const Run r = run(shape + opt);
    INFO(opt);
    CHECK(r.status == 2);
    CHECK_THAT(r.out, Contains(std::string(opt).substr(0, std::string(opt).find(' ')) + " is a 3D body option"));
  }
  CHECK(run(shape + "--velocity 0.1,0,0 --omega 0,0,0").status == 0);
  const std::string body = "force --body sphere --radius 0.02 --depth 0.04 ";
  for (const char* opt : {"--resolution 64", "--shape square", "--flip", "--scale 2", "--diameter 0.03"}) {
    const Run r = run(body + opt);
    INFO(opt);
    CHECK(r.status == 2);
    CHECK_THAT(r.out, Contains(std::string(opt).substr(0, std::string(opt).find(' ')) + " is a 2D shape option"));
  }
}
