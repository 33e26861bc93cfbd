// SPDX-License-Identifier: MIT
#pragma once
/// The demcal application: every command registered on one CLI::App, `--version`, and the
/// exit-code mapping (0 ok, 1 internal error, 2 bad input, 3 numerical failure of a run). main()
/// and the Python module (cli/python/) both build the app here, so they accept the same flags.
#include <string>
#include <vector>

#include "commands.hpp"

namespace demcal::cli {

/// "demcal 0.1.0 (git 79351d1)".
[[nodiscard]] std::string version_string();

/// Registers every command and `--version` on `app`.
void build_app(CLI::App& app, CommandContext& ctx);

/// For `demcal foo ...` where foo is no command: "unknown command 'foo'; valid commands: ...";
/// empty when the first word is a command (or there is none).
[[nodiscard]] std::string unknown_command_message(const CLI::App& app, const std::vector<std::string>& args);

/// The CLI: parses `argv`, runs the command, returns the exit code (errors on stderr).
[[nodiscard]] int run_main(int argc, char** argv);

}  // namespace demcal::cli
