// SPDX-License-Identifier: MIT
/// demcal: a thin shell over the libraries. Exit codes: 0 ok, 1 internal error, 2 bad input,
/// 3 numerical failure of a run (docs/bad_inputs.md). Out of memory, a full disk or a thread that
/// cannot start is exit 1 with what was exhausted.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <new>
#include <system_error>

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
  } catch (const dem::ResourceError& e) {
    std::cerr << "resource error: " << e.what() << std::endl;
    // A file that failed to write (disk full) stays half-open inside HDF5 1.10, whose exit handler
    // then crashes closing it: leave without exit handlers (the temporaries are already removed).
    std::fflush(stdout);
    std::_Exit(1);
  } catch (const std::bad_alloc&) {
    std::cerr << "resource error: out of memory (a smaller --target-particles/--resolution or fewer --threads "
                 "needs less; docs/bad_inputs.md)\n";
    return 1;
  } catch (const std::system_error& e) {
    std::cerr << "resource error: " << e.what() << " (" << e.code().message() << ")\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    return 1;
  }
  return ctx.exit_code;
}
