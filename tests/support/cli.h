#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace semloc::test {

struct CliResult {
  int code = -1;       // exit code; -1 when the process did not exit normally
  std::string output;  // stdout and stderr
};

// Runs a shell command line and collects its stdout (add 2>&1 for stderr too) and exit code.
inline CliResult runCommand(const std::string& cmd) {
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Runs the built `semloc` executable with `args` (a shell command line) and collects its output.
inline CliResult runCli(const std::string& args) {
  return runCommand(std::string(SEMLOC_CLI) + " " + args + " 2>&1");
}

// The source tree: $SEMLOC_SOURCE_DIR, else the first folder above the built CLI (inside the
// build folder) or above this header's compiled path that holds scripts/check_report.
inline std::filesystem::path sourceRoot() {
  namespace fs = std::filesystem;
  const fs::path script = fs::path("scripts") / "check_report";
  if (const char* env = std::getenv("SEMLOC_SOURCE_DIR")) return env;
  for (fs::path p : {fs::absolute(SEMLOC_CLI), fs::absolute(__FILE__)})
    for (; p.has_relative_path(); p = p.parent_path())
      if (fs::exists(p / script)) return p;
  return fs::current_path();
}

// scripts/check_report: renders `html` in headless Chromium into `png` at `size` ("W,H"); exit 0
// when there was no console message, no external reference and the screenshot is not empty.
inline CliResult checkReport(const std::filesystem::path& html, const std::filesystem::path& png,
                             const std::string& size) {
  return runCommand((sourceRoot() / "scripts" / "check_report").string() + " '" + html.string() +
                    "' '" + png.string() + "' " + size + " 2>&1");
}

}  // namespace semloc::test
