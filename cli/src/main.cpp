// instinct: the command-line tool. Each subcommand lives in its own file;
// this one only wires them to CLI11.
#include <CLI/CLI.hpp>

#include "commands/commands.h"
#include "instinct/version.h"

int main(int argc, char** argv) {
  CLI::App app{"instinct — the Instinct reactive planner: run, inspect and check plans"};
  // `instinct --version` alone is a complete command line: CLI11 answers it
  // while parsing, before it asks for a subcommand.
  app.set_version_flag("--version", "instinct " INSTINCT_VERSION_STRING);
  app.require_subcommand(1);
  instinct::cli::addRun(app);
  instinct::cli::addInfo(app);
  instinct::cli::addBench(app);
  instinct::cli::addCheck(app);
  instinct::cli::addDia(app);
  instinct::cli::addImage(app);
  instinct::cli::addWorld(app);
  instinct::cli::addLink(app);
  instinct::cli::addReplay(app);
  CLI11_PARSE(app, argc, argv);
  return instinct::cli::exitCode();
}
