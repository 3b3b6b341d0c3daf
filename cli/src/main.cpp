// instinct: the command-line tool. Each subcommand lives in its own file;
// this one only wires them to CLI11.
#include <CLI/CLI.hpp>

#include "commands/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"instinct — the Instinct reactive planner: run, inspect and check plans"};
  app.require_subcommand(1);
  instinct::cli::addRun(app);
  instinct::cli::addInfo(app);
  instinct::cli::addBench(app);
  instinct::cli::addCheck(app);
  instinct::cli::addDia(app);
  instinct::cli::addLink(app);
  instinct::cli::addReplay(app);
  CLI11_PARSE(app, argc, argv);
  return instinct::cli::exitCode();
}
