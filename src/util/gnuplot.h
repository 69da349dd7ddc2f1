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

// Runs the script written at `script_path` (whose text is `script`) so that its figure
// `png_name` (in the script's directory, named by a "set output 'png_name'" or
// "set output \"png_name\"" line) appears only complete: gnuplot runs a temporary copy that
// draws into a temporary file (util/files.h naming), which is renamed onto png_name when
// gnuplot succeeds; both temporaries are removed on failure. Without such a line it is
// run_gnuplot(script_path). Throws as run_gnuplot.
void run_gnuplot_atomic(const std::string& script_path, const std::string& script,
                        const std::string& png_name);

// `text` as a double-quoted gnuplot string (backslashes and quotes escaped).
std::string gnuplot_quote(const std::string& text);

}  // namespace rpr
