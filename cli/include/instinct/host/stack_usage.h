// The worst-case stack of a call into the core, from what avr-gcc wrote
// while linking the firmware: the frame sizes of `-fstack-usage` (each
// <elf>.ltrans<N>.ltrans.su) and the calls in the link-time assembly (each
// <elf>.ltrans<N>.s, kept by `-save-temps`). Both describe the code that is
// in the ELF, after link-time optimisation, not the code before it.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace instinct::host {

struct StackFunction {
  std::string label;     // the assembler's name (mangled)
  std::string name;      // demangled
  uint32_t bytes = 0;    // its frame, return address included (what .su says)
  bool measured = false; // false: no .su line (naked or assembly), bytes = the return address
  bool bounded = true;   // false: the .su says "dynamic" (alloca, variable arrays)
  std::vector<std::string> calls;  // labels it calls or jumps to (tail calls)
  bool indirect = false;           // it calls through a pointer (icall/eicall)
};

struct StackGraph {
  std::string error;  // empty when read
  std::map<std::string, StackFunction> functions;  // by label
};

// Reads the .su and .s files beside the ELF at elfPath.
StackGraph readStackGraph(const std::string& elfPath);

struct StackBound {
  std::string error;  // empty when bounded
  uint32_t bytes = 0;  // the deepest chain of frames from the root, plus an indirect call's return address
  std::vector<std::string> chain;  // "name bytes" along it, root first ("(indirect call) N" last if so)
};

// The most stack a call of the function whose demangled name starts with
// rootPrefix can use outside the callbacks it calls through pointers: each
// pointer call counts only its return address (pcBytes: 3 on parts with
// more than 128 KB of flash, else 2), since what runs behind it is the
// caller's. Calls of functions whose name contains one of `skipped` are
// not followed (a plan cycle of a checked plan never makes them). A call of
// a label no file defines (a libgcc routine) is an error, as is recursion
// or a dynamic frame.
StackBound worstStack(const StackGraph& graph, const std::string& rootPrefix, uint32_t pcBytes,
                      const std::vector<std::string>& skipped = {});

}  // namespace instinct::host
