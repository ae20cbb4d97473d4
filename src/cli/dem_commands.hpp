#pragma once
// The `grft dem ...` subcommands (bed, plate-sweep, intruder, collide, wedge-fit).
#include <CLI/CLI.hpp>

namespace grft::cli {
/// Adds `dem` and its subcommands to the app.
void add_dem_commands(CLI::App& app);
/// If a dem subcommand was chosen, runs it and returns true with its exit status in `rc`.
/// Throws grft errors as the rest of the command does.
bool run_dem_commands(int& rc);
}  // namespace grft::cli
