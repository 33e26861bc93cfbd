// SPDX-License-Identifier: MIT
#pragma once
/// `--data FILE`, the mix table, spelled the same on every command. The spellings of before issue
/// 15 stay as hidden aliases: `--csv` (calibrate, calibrate-properties) and a positional file
/// (savings, estimator fit, estimator discover).
#include <CLI/CLI.hpp>

#include <string>

namespace demcal::cli {

enum class DataAlias { None, CsvFlag, Positional };

inline void add_data_option(CLI::App* cmd, std::string& path, const std::string& what, DataAlias alias = DataAlias::None) {
  cmd->add_option("--data", path, what);
  if (alias == DataAlias::CsvFlag) cmd->add_option("--csv", path, "old spelling of --data")->group("");
  if (alias == DataAlias::Positional) cmd->add_option("data_file", path, "old spelling of --data")->group("");
}

}  // namespace demcal::cli
