// Running the project's tools (instinct, instinct_bench, the scenario
// generator) and reporting progress, one line a step on standard error.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace instinct::report {

struct ProcessResult {
  int status = -1;  // the exit status; -1 when it could not run or died of a signal
  std::string out, err;
  double seconds = 0;
};

// Runs argv[0] (looked up on PATH) with no shell. onOutLine, when set, sees
// each line of standard output as it comes (for long runs' progress).
ProcessResult runProcess(const std::vector<std::string>& argv,
                         const std::function<void(const std::string&)>& onOutLine = {});

// A command as a person would type it, for the report and error messages.
std::string commandLine(const std::vector<std::string>& argv);

// "[3/40] what" on standard error, flushed, with the time since start.
class Progress {
 public:
  explicit Progress(size_t total = 0) : total_(total) {}
  void setTotal(size_t total) { total_ = total; }
  void step(const std::string& what);
  void note(const std::string& what);  // a line that is not a step
  size_t done() const { return done_; }

 private:
  size_t total_, done_ = 0;
};

double secondsSinceStart();

}  // namespace instinct::report
