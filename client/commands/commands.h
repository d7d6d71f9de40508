#ifndef MIRAGE_CLIENT_COMMANDS_COMMANDS_H_
#define MIRAGE_CLIENT_COMMANDS_COMMANDS_H_

#include <CLI/CLI.hpp>

namespace mirage::client {

// Each Register* adds one subcommand to the `mirage` CLI. The subcommand's callback runs the
// command and stores its process exit code in '*exit_code' (0 success, 1 failure, 2 bad usage).
void RegisterCollect(CLI::App* app, int* exit_code);
void RegisterHallucinate(CLI::App* app, int* exit_code);
void RegisterRender(CLI::App* app, int* exit_code);
void RegisterInspect(CLI::App* app, int* exit_code);
void RegisterTrain(CLI::App* app, int* exit_code);
void RegisterEval(CLI::App* app, int* exit_code);
void RegisterPolicies(CLI::App* app, int* exit_code);
void RegisterHealth(CLI::App* app, int* exit_code);
void RegisterPlan(CLI::App* app, int* exit_code);
void RegisterBench(CLI::App* app, int* exit_code);
void RegisterReload(CLI::App* app, int* exit_code);
void RegisterPlot(CLI::App* app, int* exit_code);

}  // namespace mirage::client

#endif  // MIRAGE_CLIENT_COMMANDS_COMMANDS_H_
