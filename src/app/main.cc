// ellitrack: command line front end. See README.md for the commands.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "core/error.h"
#include "io/quiet_logs.h"

int main(int argc, char** argv) {
  ellitrack::io::QuietThirdPartyLogs();
  CLI::App app{"ellitrack: model-based multi-camera tracking of human movement"};
  app.require_subcommand(1);
  ellitrack::app::AddBenchCommand(app);
  ellitrack::app::AddModelCommand(app);
  ellitrack::app::AddTrackCommand(app);
  ellitrack::app::AddRefineCommand(app);
  ellitrack::app::AddRenderCommand(app);
  ellitrack::app::AddCompareCommand(app);
  ellitrack::app::AddSynthCommand(app);
  ellitrack::app::AddDemoCommand(app);
  ellitrack::app::AddExportCommand(app);
  // An unknown command is named (CLI11 would only say that one is required).
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) known = known || sub->check_name(argv[1]);
    if (!known) {
      std::fprintf(stderr, "ellitrack: error: unknown command '%s' (see --help)\n", argv[1]);
      return 1;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {  // a usage error: one line, exit 1, as every other error
    std::fprintf(stderr, "ellitrack: error: %s (see --help)\n", e.what());
    return 1;
  } catch (const ellitrack::app::ExitCode& e) {
    return e.code;
  } catch (const ellitrack::Error& e) {
    std::fprintf(stderr, "ellitrack: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ellitrack: internal error: %s\n", e.what());
    return 2;
  }
  return 0;
}
