#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace semloc::test {

struct CliResult {
  int code = -1;       // exit code; -1 when the process did not exit normally
  std::string output;  // stdout and stderr
};

// Runs the built `semloc` executable with `args` (a shell command line) and collects its output.
inline CliResult runCli(const std::string& args) {
  const std::string cmd = std::string(SEMLOC_CLI) + " " + args + " 2>&1";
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

}  // namespace semloc::test
