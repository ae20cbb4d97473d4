// Mesh ingestion (issue 16, item 6): reading and checking a binary STL with grft::mesh, at 33k
// and 5M triangles (UV spheres), the full check and the light one (no self-intersection or
// overlap test), each in a child process so that its peak resident memory is its own. Baselines
// measured in the same run: reading the file's bytes (the I/O floor), and for the small mesh one
// evaluation of the loaded body (the "the time of 1500 evaluations").
// CSV on stdout: triangles,check,median_s,min_s,peak_rss_MB,read_bytes_s,load_over_read,
// evaluation_ns,load_over_evaluation,huge_pages,runs,machine. huge_pages: whether glibc was told
// to use transparent huge pages (GLIBC_TUNABLES=glibc.malloc.hugetlb=1, as the grft command sets
// for itself); run it both ways:
//   grft_bench_mesh_ingest [work_dir]   (writes two STL files there, 0.8 and 120 MB)
//   GLIBC_TUNABLES=glibc.malloc.hugetlb=1 grft_bench_mesh_ingest [work_dir]
#include <malloc.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "grft/body/evaluator.hpp"
#include "grft/media/medium3d.hpp"
#include "grft/mesh/mesh_io.hpp"
#include "grft/body/surface.hpp"
#include "grft/body/trimesh.hpp"
#include "timing.hpp"

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Result {
  double median_s = 0, min_s = 0, rss_mb = 0, read_s = 0, eval_ns = 0;
};

// In the child: `runs` loads (and byte reads), then the peak memory.
Result measure(const std::string& path, bool light, int runs, bool evaluate) {
  grft::mesh::MeshLoadOptions o;
  o.unit_stated = true;
  o.check_intersections = !light;
  std::vector<double> t, r;
  grft::TriMesh body;
  for (int i = 0; i < runs; ++i) {
    {
      const double t0 = now();
      std::ifstream in(path, std::ios::binary | std::ios::ate);
      std::string bytes(static_cast<std::size_t>(in.tellg()), '\0');
      in.seekg(0);
      in.read(&bytes[0], static_cast<std::streamsize>(bytes.size()));
      r.push_back(now() - t0);
    }
    body = grft::TriMesh();  // only one mesh alive at a time: the peak is one load's
    const double t1 = now();
    body = grft::mesh::load_mesh(path, o);
    t.push_back(now() - t1);
  }
  Result res;
  res.median_s = median(t);
  res.min_s = *std::min_element(t.begin(), t.end());
  res.read_s = median(r);
  if (evaluate) {
    const grft::Evaluator ev(std::make_shared<const grft::Surface>(body), grft::Rft3D());
    auto ws = ev.make_workspace();
    grft::Pose X;
    X.p_WB.z() = -0.01;
    grft::Twist V;
    V.v_WB.x() = 0.1;
    res.eval_ns = grft::bench::median_ns([&] { (void)ev.evaluate(X, V, {}, ws); }, 1000);
  }
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  res.rss_mb = static_cast<double>(u.ru_maxrss) / 1024.0;
  return res;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "/tmp";
  struct Case {
    int segments;
    int runs;
  };
  const Case cases[] = {{182, grft::bench::kRuns}, {2240, 3}};
  const std::string mach = grft::bench::machine();
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const bool huge = tunables != nullptr && std::string(tunables).find("glibc.malloc.hugetlb=1") != std::string::npos;
  std::printf(
      "triangles,check,median_s,min_s,peak_rss_MB,read_bytes_s,load_over_read,evaluation_ns,load_over_evaluation,"
      "huge_pages,runs,machine\n");
  for (const Case& c : cases) {
    const std::string path = dir + "/grft_ingest_" + std::to_string(c.segments) + ".stl";
    std::size_t triangles = 0;
    {
      const grft::TriMesh m = grft::primitives::sphere(0.02, c.segments, c.segments / 2 + 1);
      triangles = m.faces.size();
      grft::write_stl(m, path);
    }
    malloc_trim(0);  // the children's peak memory is their own, not the generated mesh's
    for (bool light : {false, true}) {
      int fd[2];
      if (pipe(fd) != 0) return 1;
      const pid_t pid = fork();
      if (pid == 0) {
        close(fd[0]);
        Result r;
        try {
          r = measure(path, light, c.runs, c.segments < 1000);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "mesh_ingest: %s\n", e.what());
          _exit(1);
        }
        if (write(fd[1], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) _exit(1);
        _exit(0);
      }
      close(fd[1]);
      Result r;
      const bool got = read(fd[0], &r, sizeof r) == static_cast<ssize_t>(sizeof r);
      close(fd[0]);
      int status = 0;
      waitpid(pid, &status, 0);
      if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::fprintf(stderr, "mesh_ingest: the child for %zu triangles failed\n", triangles);
        return 1;
      }
      std::printf("%zu,%s,%.4g,%.4g,%.0f,%.3g,%.3g,%.4g,%.4g,%s,%d,%s\n", triangles, light ? "light" : "full",
                  r.median_s, r.min_s, r.rss_mb, r.read_s, r.median_s / r.read_s, r.eval_ns,
                  r.eval_ns > 0 ? r.median_s * 1e9 / r.eval_ns : 0.0, huge ? "yes" : "no", c.runs, mach.c_str());
      std::fflush(stdout);
    }
    std::remove(path.c_str());
  }
  return 0;
}
