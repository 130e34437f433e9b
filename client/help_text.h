#pragma once
// Text of `affordance --help`: the exit code table (also in README.md and docs/CLI.md, which a
// test compares with it) and the examples shown under each subcommand's --help.
#include <string>

namespace affordance::client {

// One line per exit code, "  N  meaning", in ascending order.
std::string ExitCodeTable();
// "Examples:" and a few command lines for `subcommand` ("" for the program itself).
std::string ExamplesFor(const std::string& subcommand);

}  // namespace affordance::client
