// The `ridges` command-line tool. Every failure prints "ridges: error: ..." and exits non-zero.
#include <CLI/CLI.hpp>
#include <iostream>
#include <new>

#include "convert_command.hpp"
#include "extract_command.hpp"
#include "probe_command.hpp"
#include "ridges/error.hpp"
#include "ridges/ridges.h"

int main(int argc, char** argv) {
  CLI::App app{"Ridges: principal-curvature ridges of smooth implicit surfaces"};
  app.set_version_flag("--version", std::string(ridges_version_string()));
  app.require_subcommand(1);
  ridges::cli::add_probe_command(app);
  ridges::cli::add_extract_command(app);
  ridges::cli::add_convert_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::bad_alloc&) {
    std::cerr << "ridges: error: " << ridges::kOutOfMemoryMessage << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "ridges: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
