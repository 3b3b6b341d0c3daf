// Running the `instinct` tool from a test: quoting for /bin/sh and one
// shell command with its status, stdout and (optionally) stderr. Shared by
// cli_test, bench_check and profile_check.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>

namespace instinct::test {

// s as one word for /bin/sh.
inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct ShellResult {
  int status = -1;  // exit status, -1 when it did not run or was killed
  std::string out, err;
};

// Runs cmd; stdout is captured, stderr too unless passErr (then it goes to
// the test's own stderr).
inline ShellResult runShell(const std::string& cmd, bool passErr = false) {
  ShellResult r;
  char errName[] = "/tmp/instinct_shell_XXXXXX";
  const int fd = passErr ? -1 : mkstemp(errName);
  if (!passErr && fd < 0) return r;
  if (fd >= 0) close(fd);
  FILE* p = popen(passErr ? cmd.c_str() : (cmd + " 2> " + shellQuote(errName)).c_str(), "r");
  if (!p) return r;
  char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (!passErr) {
    if (FILE* e = std::fopen(errName, "r")) {
      while ((n = fread(buf, 1, sizeof buf, e)) > 0) r.err.append(buf, n);
      std::fclose(e);
    }
    std::remove(errName);
  }
  return r;
}

}  // namespace instinct::test
