#pragma once
#include <string>
#include <vector>

namespace instinct::host {

// One message about an input file, as `file:line:column: text`.
struct Diagnostic {
  Diagnostic() = default;
  Diagnostic(std::string f, int l, int c, std::string m, bool w = false, std::string r = "")
      : file(std::move(f)), line(l), column(c), message(std::move(m)), warning(w), rule(std::move(r)) {}
  std::string file;
  int line = 0;    // 0: about the file as a whole
  int column = 0;  // 0: about the whole line
  std::string message;
  bool warning = false;
  std::string rule;  // the `instinct check` rule code of an error ("E112"), or ""
  std::string str() const;
};

using Diagnostics = std::vector<Diagnostic>;
bool hasErrors(const Diagnostics& d);

// Reads a whole file; false (and a diagnostic) when it cannot be read.
bool readFile(const std::string& path, std::string& text, Diagnostics& diags);

}  // namespace instinct::host
