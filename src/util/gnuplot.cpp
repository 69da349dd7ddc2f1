#include "util/gnuplot.h"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "util/error.h"
#include "util/files.h"

namespace rpr {

namespace {

std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

}  // namespace

bool gnuplot_available() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

void run_gnuplot(const std::string& script_path) {
  if (!gnuplot_available()) {
    throw InputError(str_cat(script_path,
                             ": gnuplot not found on the PATH; install gnuplot-nox "
                             "and run 'gnuplot ",
                             script_path, "' (data and script are written)"));
  }
  const std::filesystem::path script = std::filesystem::absolute(script_path);
  const std::string command =
      str_cat("cd ", shell_quote(script.parent_path().string()), " && gnuplot ",
              shell_quote(script.filename().string()), " 2>&1");
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) throw InputError(str_cat(script_path, ": could not start gnuplot"));
  std::string output;
  char buffer[512];
  while (std::fgets(buffer, sizeof(buffer), pipe)) {
    if (output.size() < 2000) output += buffer;
  }
  const int status = ::pclose(pipe);
  if (status != 0) {
    throw InputError(str_cat(script_path, ": gnuplot failed (exit status ",
                             WIFEXITED(status) ? WEXITSTATUS(status) : status, "): ", output));
  }
}

void run_gnuplot_atomic(const std::string& script_path, const std::string& script,
                        const std::string& png_name) {
  const std::string dir = std::filesystem::path(script_path).parent_path().string();
  const std::string png = dir.empty() ? png_name : join_path(dir, png_name);
  std::string line = "set output '" + png_name + "'";
  size_t at = script.find(line);
  if (at == std::string::npos) {
    line = "set output " + gnuplot_quote(png_name);
    at = script.find(line);
  }
  if (at == std::string::npos) {
    run_gnuplot(script_path);
    return;
  }
  const std::string run_script_path = temp_path_beside(script_path);
  const std::string tmp_png = temp_path_beside(png);
  std::string run_script = script;
  run_script.replace(
      at, line.size(),
      "set output " + gnuplot_quote(std::filesystem::path(tmp_png).filename().string()));
  try {
    write_text_atomic(run_script_path, run_script);
    run_gnuplot(run_script_path);
  } catch (...) {
    std::remove(run_script_path.c_str());
    std::remove(tmp_png.c_str());
    throw;
  }
  std::remove(run_script_path.c_str());
  commit_file(tmp_png, png);
}

std::string gnuplot_quote(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace rpr
