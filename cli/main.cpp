// SPDX-License-Identifier: MIT
/// demcal: a thin shell over the libraries. Exit codes: 0 ok, 1 internal error, 2 bad input,
/// 3 numerical failure of a run.
#include <iostream>

#include "commands.hpp"
#include "dem/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"demcal: calibration workbench for bonded-particle (DEM) models of concrete"};
  app.require_subcommand(1);
  demcal::cli::CommandContext ctx;
  // Command registrations (one per file in cli/commands/).
  demcal::cli::add_simulate_command(app, ctx);
  demcal::cli::add_estimator_command(app, ctx);
  demcal::cli::add_calibrate_command(app, ctx);
  demcal::cli::add_savings_command(app, ctx);
  demcal::cli::add_calibrate_properties_command(app, ctx);
  demcal::cli::add_sweep_command(app, ctx);
  demcal::cli::add_sensitivity_command(app, ctx);
  demcal::cli::add_convergence_command(app, ctx);
  demcal::cli::add_validate_command(app, ctx);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const dem::InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  } catch (const dem::RunError& e) {
    std::cerr << "run failed: " << e.what() << '\n';
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    return 1;
  }
  return ctx.exit_code;
}
