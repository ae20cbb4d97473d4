// The grft command's main: the huge-page preference, then the command (src/cli/main.cpp).
#include <unistd.h>

#include <cstdlib>

int grft_cli_main(int argc, char** argv);

namespace {
// glibc's malloc backs large arrays with transparent huge pages only when asked, and this
// kernel's THP mode is "madvise": first touches of fresh pages then dominate a large mesh's
// ingestion (13.6 s against 4.5 s for 5 million triangles, docs/performance.md) and cost the
// DEM as well. The command re-executes itself once with glibc.malloc.hugetlb=1 unless
// GLIBC_TUNABLES is set already (GLIBC_TUNABLES= keeps glibc's default). Not in the fuzz
// harness, which calls grft_cli_main itself.
void prefer_huge_pages(char** argv) {
  if (std::getenv("GLIBC_TUNABLES") != nullptr) return;
  if (setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1) != 0) return;
  execv("/proc/self/exe", argv);
  unsetenv("GLIBC_TUNABLES");  // exec failed: carry on as we are
}
}  // namespace

int main(int argc, char** argv) {
  prefer_huge_pages(argv);
  return grft_cli_main(argc, argv);
}
