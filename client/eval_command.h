#pragma once
// `affordance eval`: local evaluation of the core pipeline (no server). Owned by the lead.
#include <CLI/CLI.hpp>

namespace affordance::client {

// Adds the `eval` subcommand to `app`. When it has run, its process exit code is in *exit_code
// (0 ok, 2 usage, 3 bad input, 5 a manifest/file not found, 1 other).
void RegisterEvalCommand(CLI::App& app, int* exit_code);

}  // namespace affordance::client
