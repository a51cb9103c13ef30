#include <csignal>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "legtune/core/error.hpp"

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f, a quota) must make a write fail with EFBIG, which every writer
  // reports naming the file and keeping the old one, not kill the program (or the service) with
  // SIGXFSZ mid-write.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"legtune: clinical tuning for powered knee-ankle prostheses"};
  app.require_subcommand(1);
  legtune::cli::register_data_commands(app);
  legtune::cli::register_demo_command(app);
  legtune::cli::register_ikc_command(app);
  legtune::cli::register_profile_commands(app);
  legtune::cli::register_assess_command(app);
  legtune::cli::register_fit_commands(app);
  legtune::cli::register_controller_commands(app);
  legtune::cli::register_serve_command(app);
  legtune::cli::register_simulate_command(app);
  legtune::cli::check_numeric_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "legtune: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
