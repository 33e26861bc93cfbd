// SPDX-License-Identifier: MIT
/// demcal: a thin shell over the libraries (the app and its exit codes: cli/app.hpp).
#include "app.hpp"

int main(int argc, char** argv) { return demcal::cli::run_main(argc, argv); }
