// `mirage`: the Mirage command line. Offline pipeline commands run the core in-process.
#include <CLI/CLI.hpp>

#include "client/commands/commands.h"

int main(int argc, char** argv) {
  CLI::App app{
      "mirage - learned local planners from hallucinated obstacles.\n"
      "Pipeline: collect (random motion in empty space) -> hallucinate (obstacles in which\n"
      "that motion is optimal, as training samples) -> train (a planner network); render\n"
      "draws samples, inspect checks any Mirage file."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "mirage 0.1.0");
  int exit_code = 0;
  mirage::client::RegisterCollect(&app, &exit_code);
  mirage::client::RegisterHallucinate(&app, &exit_code);
  mirage::client::RegisterRender(&app, &exit_code);
  mirage::client::RegisterTrain(&app, &exit_code);
  mirage::client::RegisterInspect(&app, &exit_code);
  mirage::client::RegisterEval(&app, &exit_code);
  mirage::client::RegisterPolicies(&app, &exit_code);
  mirage::client::RegisterHealth(&app, &exit_code);
  mirage::client::RegisterPlan(&app, &exit_code);
  mirage::client::RegisterBench(&app, &exit_code);
  mirage::client::RegisterReload(&app, &exit_code);
  mirage::client::RegisterPlot(&app, &exit_code);
  CLI11_PARSE(app, argc, argv);
  return exit_code;
}
