// clearflow: the command-line client. One verb per capability; --json prints machine-readable
// results on stdout. Errors go to stderr as "clearflow: CODE: message" (with --json one JSON
// object with the field violations) and a non-zero exit.
//   clearflow --server 127.0.0.1:50071 --json datasets
//   clearflow --server 127.0.0.1:50071 describe cylinder/cylinder.pvd
//   clearflow --server 127.0.0.1:50071 stats box/box.vtk --attribute q
#include <CLI/CLI.hpp>

#include "client/cpp/cli/cli_context.h"

int main(int argc, char** argv) {
  using namespace clearflow::cli;
  CLI::App app{"ClearFlow client: query a clearflow-server. `clearflow VERB --help` for a verb's "
               "options."};
  app.require_subcommand(1);
  CliContext context;
  app.add_option("--server", context.server, "server address HOST:PORT")->capture_default_str();
  app.add_flag("--json", context.json_output, "print results as JSON on stdout");
  AddGlobalOperationFlags(app, context);
  std::vector<Verb> verbs;
  AddDatasetVerbs(app, context, verbs);
  AddIntegralVerbs(app, context, verbs);
  AddFamilyVerbs(app, context, verbs);
  AddSessionVerbs(app, context, verbs);
  AddInteractiveVerbs(app, context, verbs);
  AddOperationVerbs(app, context, verbs);
  AddVisibilityVerbs(app, context, verbs);
  AddGlyphVerbs(app, context, verbs);
  AddReformVerbs(app, context, verbs);
  AddSplitVerbs(app, context, verbs);
  AddSeedingVerbs(app, context, verbs);
  CLI11_PARSE(app, argc, argv);
  SetJsonErrors(context.json_output);
  for (const Verb& verb : verbs)
    if (verb.command->parsed()) return verb.run();
  return 2;
}
