// SPDX-License-Identifier: MIT
// `demcal schema-docs --out DIR` (hidden): writes DIR/configuration.md and DIR/hdf5_schema.md from the
// field tables (dem/schema/docs.hpp). The ctest generated_docs_fresh compares them with docs/.
#include <filesystem>
#include <fstream>
#include <memory>

#include "calib/calibration_fields.hpp"
#include "calib/study/stats_fields.hpp"
#include "commands.hpp"
#include "dem/error.hpp"
#include "dem/schema/docs.hpp"

namespace demcal::cli {
namespace {

void write_page(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.flush();
  if (!out) throw dem::InputError(path.string() + ": cannot write");
}

}  // namespace

void add_schema_docs_command(CLI::App& app, CommandContext& ctx) {
  auto out = std::make_shared<std::filesystem::path>();
  CLI::App* sub = app.add_subcommand("schema-docs", "write configuration.md and hdf5_schema.md from the field tables");
  sub->group("");  // hidden: a developer's tool, not a user command
  sub->add_option("--out", *out, "folder for the two pages (docs/ to update the committed ones)")->required();
  sub->callback([out, &ctx] {
    std::error_code ec;
    if (!std::filesystem::is_directory(*out, ec)) throw dem::InputError("--out: '" + out->string() + "' is not a folder");
    write_page(*out / "configuration.md", dem::schema::configuration_page());
    write_page(*out / "hdf5_schema.md",
               dem::schema::hdf5_page() + calib::study::study_tables_doc() + calib::calibration_history_doc());
    ctx.exit_code = 0;
  });
}

}  // namespace demcal::cli
