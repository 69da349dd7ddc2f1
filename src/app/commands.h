#pragma once
// The rpr subcommands. Each takes the arguments after the subcommand name (argv[0] is the
// subcommand name), parses its own flags (so each has its own --help) and returns the exit code.

namespace rpr {

int pairs_main(int argc, char** argv);  // rpr pairs [mine | stats | filter | csv]

}  // namespace rpr
