#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <dirent.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>

#include "grft/error.hpp"
#include "grft/io.hpp"

using namespace grft;

namespace {
int files_starting_with(const std::string& dir, const std::string& prefix) {
  int n = 0;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d))
      if (std::string(e->d_name).rfind(prefix, 0) == 0) ++n;
    closedir(d);
  }
  return n;
}
}  // namespace

TEST_CASE("write_file_atomic: the file gets the permissions a plain open() would give", "[io]") {
  const std::string path = "/tmp/grft_perm_test_" + std::to_string(::getpid()) + ".txt";
  write_file_atomic(path, [](std::ostream& o) { o << "x\n"; });
  struct stat st {};
  REQUIRE(::stat(path.c_str(), &st) == 0);
  const mode_t mask = ::umask(022);  // single-threaded test: read and restore
  ::umask(mask);
  CHECK((st.st_mode & 0777) == (0666 & ~mask));
  std::remove(path.c_str());
}

TEST_CASE("write_file_atomic: a writer that fails midway leaves the old file and no temporary", "[io]") {
  const std::string dir = "/tmp";
  const std::string path = dir + "/grft_atomic_test_" + std::to_string(::getpid()) + ".csv";
  write_file_atomic(path, [](std::ostream& o) { o << "complete old content\n"; });
  REQUIRE(read_file(path) == "complete old content\n");
  CHECK_THROWS_AS(write_file_atomic(path,
                                    [](std::ostream& o) {
                                      o << "half of the new";
                                      throw std::runtime_error("simulated failure midway");
                                    }),
                  std::runtime_error);
  CHECK(read_file(path) == "complete old content\n");
  const std::string base = path.substr(dir.size() + 1);
  CHECK(files_starting_with(dir, base + ".tmp") == 0);
  std::remove(path.c_str());
  // A new file that fails is never created.
  CHECK_THROWS(write_file_atomic(path, [](std::ostream&) { throw std::runtime_error("x"); }));
  CHECK_FALSE(std::ifstream(path).good());
}

TEST_CASE("write_file_atomic: an unwritable place is a clear error", "[io]") {
  CHECK_THROWS_WITH(write_file_atomic("/nonexistent-dir/x.csv", [](std::ostream& o) { o << 1; }),
                    Catch::Contains("cannot create a temporary file beside '/nonexistent-dir/x.csv'"));
  CHECK_THROWS_AS(read_file("/nonexistent-dir/x.csv"), InputError);
}

TEST_CASE("parse_double accepts whole numbers only", "[io]") {
  double x = 0;
  CHECK(parse_double(" 1.5e-3 ", x));
  CHECK(x == 1.5e-3);
  CHECK_FALSE(parse_double("1.5abc", x));
  CHECK_FALSE(parse_double("", x));
  CHECK_FALSE(parse_double("1e999", x));
  CHECK(parse_double(format_double(0.1 + 0.2), x));
  CHECK(x == 0.1 + 0.2);  // shortest round-trip formatting
}
