#pragma once
// Plots are drawn by gnuplot (Debian gnuplot-nox): a writer puts the data (<stem>.dat) and the
// script (<stem>.gp) beside the figure, so a person can restyle and re-render it, and
// run_gnuplot renders the script.

#include <string>

namespace rpr {

// True when a gnuplot executable is on the PATH.
bool gnuplot_available();

// Runs "gnuplot <script>" in the script's directory. Throws InputError naming the script when
// gnuplot is missing (install gnuplot-nox) or fails (with its first lines of output).
void run_gnuplot(const std::string& script_path);

// `text` as a double-quoted gnuplot string (backslashes and quotes escaped).
std::string gnuplot_quote(const std::string& text);

}  // namespace rpr
