// Fuzz target: the grft command's option parsing and commands, as a user would type them. The
// input is split into arguments at newlines (at most 24, each at most 80 bytes). Inputs with a
// '/' are skipped, so every file the command reads or writes stays in a scratch directory.
// DEM simulation commands are skipped unless they ask for --help (see below).
// Every outcome must be a normal return (0, 1 or 2); a crash, abort or sanitizer report is a bug.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

int grft_cli_main(int argc, char** argv);

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool ready = [] {
    char dir[] = "/tmp/grft_fuzz_cli_XXXXXX";
    if (!mkdtemp(dir) || chdir(dir) != 0) std::abort();
    if (!std::freopen("/dev/null", "w", stdout)) std::abort();  // stderr stays: sanitizer reports go there
    return true;
  }();
  (void)ready;
  std::vector<std::string> args{"grft"};
  std::string cur;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '/' || c == '\0') return 0;
    if (c == '\n') {
      args.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
    if (cur.size() > 80 || args.size() > 24) return 0;
  }
  args.push_back(cur);
  // `grft dem bed|plate-sweep|intruder` run DEM simulations for minutes: out of a fuzzer's
  // time budget. Their option parsing is reached through --help and the fast dem commands.
  if (args.size() > 2 && args[1] == "dem") {
    bool help = false, slow = false;
    for (const auto& a : args) {
      help = help || a == "--help" || a == "-h";
      slow = slow || a == "bed" || a == "plate-sweep" || a == "intruder";
    }
    if (slow && !help) return 0;
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int rc = grft_cli_main(static_cast<int>(args.size()), argv.data());
  if (rc < 0 || rc > 2) std::abort();
  return 0;
}
