#include "instinct/host/stack_usage.h"

#include <cxxabi.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

namespace instinct::host {

namespace {

std::string demangle(const std::string& label) {
  int status = 0;
  char* d = abi::__cxa_demangle(label.c_str(), nullptr, nullptr, &status);
  if (status != 0 || !d) return label;
  std::string s(d);
  std::free(d);
  return s;
}

// "releases.constprop" -> "releases"; clone suffixes start at the first dot.
std::string baseOf(const std::string& s) { return s.substr(0, s.find('.')); }

// Whether the .su line's name is the function with this label: .su names
// LTO clones by their bare identifier ("runPlanOnce", "operator()") or,
// for some, by their mangled label.
bool sameFunction(const std::string& suName, const StackFunction& f) {
  const std::string base = baseOf(suName);
  if (base.empty()) return false;
  if (base.compare(0, 2, "_Z") == 0) return baseOf(f.label) == base;
  if (f.name == base || baseOf(f.label) == base) return true;
  // The identifier, then its parameters or its template arguments.
  for (size_t at = f.name.find(base); at != std::string::npos; at = f.name.find(base, at + 1)) {
    const char before = at ? f.name[at - 1] : ' ';
    const size_t end = at + base.size();
    const char after = end < f.name.size() ? f.name[end] : ' ';
    if ((before == ':' || before == ' ') && (after == '(' || after == '<')) return true;
  }
  return false;
}

struct SuLine {
  std::string name;
  uint32_t bytes = 0;
  bool bounded = true;
};

bool readSu(const std::string& path, std::vector<SuLine>& out) {
  std::ifstream in(path);
  if (!in) return false;
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    std::string where, bytes, kind;
    if (!std::getline(fields, where, '\t') || !std::getline(fields, bytes, '\t')) continue;
    std::getline(fields, kind);
    // file:line:column:name
    size_t at = 0;
    for (int colons = 0; colons < 3 && at != std::string::npos; ++colons) at = where.find(':', at == 0 ? 0 : at + 1);
    if (at == std::string::npos) continue;
    SuLine s;
    s.name = where.substr(at + 1);
    s.bytes = static_cast<uint32_t>(std::strtoul(bytes.c_str(), nullptr, 10));
    s.bounded = kind.find("dynamic") == std::string::npos || kind.find("bounded") != std::string::npos;
    out.push_back(s);
  }
  return true;
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

// The functions of one .s file, in order, with their calls.
bool readAssembly(const std::string& path, std::vector<StackFunction>& out) {
  std::ifstream in(path);
  if (!in) return false;
  std::set<std::string> functionLabels;
  StackFunction* current = nullptr;
  for (std::string raw; std::getline(in, raw);) {
    const std::string line = trim(raw);
    if (line.compare(0, 6, ".type\t") == 0 || line.compare(0, 6, ".type ") == 0) {
      if (line.find("@function") != std::string::npos) {
        std::string label = trim(line.substr(6));
        label = trim(label.substr(0, label.find(',')));
        functionLabels.insert(label);
      }
      continue;
    }
    if (!line.empty() && line.back() == ':' && functionLabels.count(line.substr(0, line.size() - 1))) {
      out.emplace_back();
      current = &out.back();
      current->label = line.substr(0, line.size() - 1);
      current->name = demangle(current->label);
      continue;
    }
    if (!current) continue;
    if (line.compare(0, 6, ".size\t") == 0 || line.compare(0, 6, ".size ") == 0) {
      current = nullptr;
      continue;
    }
    std::istringstream words(line);
    std::string op, target;
    words >> op >> target;
    if (op == "icall" || op == "eicall" || op == "ijmp" || op == "eijmp") {
      current->indirect = true;
    } else if ((op == "call" || op == "rcall" || op == "jmp" || op == "rjmp") && !target.empty() &&
               target[0] != '.' && !std::isdigit(static_cast<unsigned char>(target[0]))) {
      current->calls.push_back(target);
    }
  }
  return true;
}

// libgcc's assembly routines, which have no .su: the most they use, in
// return addresses and pushed bytes (lib1funcs.S, as avr-objdump shows them
// in the firmware: __mulsi3 pushes two registers and calls __muluhisi3,
// which calls __umulhisi3; the others are leaves).
struct LibRoutine {
  const char* label;
  uint32_t returnAddresses, pushed;
};
constexpr LibRoutine kLibRoutines[] = {
    {"__umulhisi3", 1, 0}, {"__muluhisi3", 2, 0},  {"__mulsi3", 3, 2},
    {"__udivmodqi4", 1, 0}, {"__udivmodhi4", 1, 0}, {"__udivmodsi4", 1, 0},
};
const LibRoutine* libRoutine(const std::string& label) {
  for (const LibRoutine& r : kLibRoutines)
    if (label == r.label) return &r;
  return nullptr;
}

// "instinct::Engine<unsigned char, instinct::RamMem>::releases(unsigned
// char) [clone .constprop.5]" -> "Engine::releases": for a person.
std::string shortName(const std::string& name) {
  std::string out;
  int angle = 0;
  for (size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (c == '<') ++angle;
    if (angle == 0 && c == '(' && i > 0) break;  // the parameters
    if (angle == 0) out += c;
    if (c == '>') --angle;
  }
  for (const char* drop : {"(anonymous namespace)::", "instinct::"})
    for (size_t at; (at = out.find(drop)) != std::string::npos;) out.erase(at, std::string(drop).size());
  return out;
}

// The partitions the last link made, from the ELF's .ltrans.out (one
// `NAME.ltransK.o` a line), or -1 without it. A link with fewer partitions
// than an earlier one leaves the earlier's extra .s and .su beside the ELF:
// only this list tells them apart.
int linkedUnits(const std::string& elfPath) {
  std::ifstream in(elfPath + ".ltrans.out");
  if (!in) return -1;
  int units = 0;
  for (std::string line; std::getline(in, line);) {
    const size_t at = line.rfind(".ltrans");
    if (at == std::string::npos || line.size() < at + 10 || line.compare(line.size() - 2, 2, ".o") != 0) continue;
    const int k = std::atoi(line.c_str() + at + 7);
    if (k + 1 > units) units = k + 1;
  }
  return units;
}

}  // namespace

StackGraph readStackGraph(const std::string& elfPath) {
  StackGraph g;
  int units = 0;
  const int listed = linkedUnits(elfPath);
  for (int k = 0; listed < 0 || k < listed; ++k) {
    const std::string unit = elfPath + ".ltrans" + std::to_string(k);
    std::vector<StackFunction> fs;
    std::vector<SuLine> su;
    if (!readAssembly(unit + ".s", fs)) {
      if (listed >= 0) {
        g.error = "no " + unit + ".s, which " + elfPath + ".ltrans.out lists (link with -fstack-usage -save-temps)";
        return g;
      }
      break;
    }
    if (!readSu(unit + ".ltrans.su", su)) {
      g.error = "no " + unit + ".ltrans.su (link with -fstack-usage -save-temps)";
      return g;
    }
    ++units;
    // The .su lists the unit's functions in the order of the .s, leaving
    // out those with no frame of their own (naked, assembly).
    size_t next = 0;
    for (StackFunction& f : fs) {
      if (next < su.size() && sameFunction(su[next].name, f)) {
        f.bytes = su[next].bytes;
        f.bounded = su[next].bounded;
        f.measured = true;
        ++next;
      }
    }
    if (next != su.size()) {
      g.error = unit + ".ltrans.su: \"" + su[next].name + "\" matches no function of " + unit + ".s";
      return g;
    }
    for (StackFunction& f : fs) g.functions[f.label] = std::move(f);
  }
  if (!units) g.error = "no " + elfPath + ".ltrans0.s (link with -fstack-usage -save-temps)";
  return g;
}

StackBound worstStack(const StackGraph& graph, const std::string& rootPrefix, uint32_t pcBytes,
                      const std::vector<std::string>& skipped) {
  StackBound b;
  if (!graph.error.empty()) {
    b.error = graph.error;
    return b;
  }
  const StackFunction* root = nullptr;
  for (const auto& kv : graph.functions)
    if (kv.second.name.compare(0, rootPrefix.size(), rootPrefix) == 0 ||
        kv.second.name.find("::" + rootPrefix) != std::string::npos) {
      if (root) {
        b.error = "more than one function is called " + rootPrefix;
        return b;
      }
      root = &kv.second;
    }
  if (!root) {
    b.error = "no function " + rootPrefix + " in the firmware";
    return b;
  }
  // Depth first; a chain's bytes are the sum of its frames (a tail jump is
  // counted like a call: an over-estimate of at most one frame).
  struct Best {
    uint32_t bytes = 0;
    std::vector<std::string> chain;
  };
  std::map<std::string, Best> memo;
  std::set<std::string> onPath;
  std::function<bool(const StackFunction&, Best&)> walk = [&](const StackFunction& f, Best& out) -> bool {
    auto m = memo.find(f.label);
    if (m != memo.end()) {
      out = m->second;
      return true;
    }
    if (!f.bounded) {
      b.error = f.name + " has a dynamic frame";
      return false;
    }
    if (!onPath.insert(f.label).second) {
      b.error = f.name + " is recursive";
      return false;
    }
    Best deepest;
    if (f.indirect) {
      deepest.bytes = pcBytes;
      deepest.chain = {"(indirect call) " + std::to_string(pcBytes)};
    }
    for (const std::string& c : f.calls) {
      auto callee = graph.functions.find(c);
      if (callee == graph.functions.end() && libRoutine(c)) {
        const LibRoutine& r = *libRoutine(c);
        const uint32_t bytes = r.returnAddresses * pcBytes + r.pushed;
        if (bytes > deepest.bytes) {
          deepest.bytes = bytes;
          deepest.chain = {c + " " + std::to_string(bytes) + " (libgcc)"};
        }
        continue;
      }
      if (callee == graph.functions.end()) {
        b.error = f.name + " calls " + c + ", which no .s file defines";
        return false;
      }
      const std::string& name = callee->second.name;
      if (std::any_of(skipped.begin(), skipped.end(),
                      [&](const std::string& k) { return name.find(k) != std::string::npos; }))
        continue;
      Best sub;
      if (!walk(callee->second, sub)) return false;
      if (sub.bytes > deepest.bytes) deepest = sub;
    }
    onPath.erase(f.label);
    const uint32_t own = f.measured ? f.bytes : pcBytes;
    out.bytes = own + deepest.bytes;
    out.chain = {shortName(f.name) + " " + std::to_string(own) + (f.measured ? "" : " (no .su: its return address)")};
    out.chain.insert(out.chain.end(), deepest.chain.begin(), deepest.chain.end());
    memo[f.label] = out;
    return true;
  };
  Best best;
  if (!walk(*root, best)) return b;
  b.bytes = best.bytes;
  b.chain = best.chain;
  return b;
}

}  // namespace instinct::host
