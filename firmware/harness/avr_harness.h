// The host side of the bench firmware (../avr/bench.cpp): runs one of its
// ELFs in simavr, sends it a plan and a scenario over USART0 as the R5
// robot's plan arrived, and measures every call into the core from the
// marks the firmware writes (../avr/fw/protocol.h):
//
//   - CPU cycles of each runPlan, with and without the time inside the
//     callbacks (GPIOR1 brackets the call, GPIOR2 each callback; cycles are
//     avr->cycle at each mark, so exact and repeatable);
//   - each processTimers, and the load (every runCommand and the check, or
//     the image's attach);
//   - the stack each plan cycle reaches below the stack pointer it was
//     called with. avr-gcc moves SP in two byte writes, and an SP read
//     between them can be up to 255 bytes off, so SP is taken only when both
//     halves have been written since it was last taken (a push, a call or a
//     frame set-up each write both);
//   - RAM never touched (the firmware paints free RAM at boot);
//   - with Session::profile, where those cycles and that stack go, function
//     by function (Profile, below).
//
// The trace lines the firmware prints come back as text, to be compared
// with the host's.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "instinct/host/scenario.h"

namespace instinct::avrbench {

// A piece of code in the ELF's symbol table: a function (STT_FUNC), an
// assembly routine of libgcc (sized STT_NOTYPE), or a startup label with no
// size (__init, _exit...), which then runs to the next symbol.
struct ElfFunction {
  std::string name;  // demangled
  uint32_t address = 0, bytes = 0;  // byte address in flash, as simavr's PC
};

// Sizes and symbols of a firmware ELF. text, data and bss as avr-size counts
// them (flash = text + data; static RAM = data + bss, .noinit included).
struct ElfInfo {
  std::string error;  // empty when read
  uint32_t text = 0, data = 0, bss = 0;
  uint32_t imageArea = 0, imageAreaBytes = 0;  // the image area (image builds), 0 if none
  std::vector<ElfFunction> functions;  // by address, one per address (aliases dropped)
  uint32_t flash() const { return text + data; }
  uint32_t staticRam() const { return data + bss; }
};
ElfInfo readElf(const std::string& path);

struct Session {
  std::string mcu;  // simavr part name: atmega2560, atmega328p
  std::string elf;
  uint32_t frequency = 16000000;
  // The world: every sense and action ID the scenario names.
  std::vector<uint16_t> senseIds, actionIds;
  // Core builds: the plan's command lines; image builds: the image.
  std::vector<std::string> planLines;
  bool longLines = false;  // send plan lines longer than fwproto::kLineMax too (to test the firmware's refusal)
  std::vector<uint8_t> image;
  bool imageBuild = false;
  int idBits = 8;  // the firmware must have been built for this width
  const host::Scenario* scenario = nullptr;
  bool events = false;
  // A refused plan line is skipped, as the 2016 robot skipped it, instead of
  // ending the run (a refusal for want of RAM still ends it).
  bool lenient = false;
  bool profile = false;  // fill Run's profiles (steps the CPU with a check after each instruction)
  uint64_t maxCycles = 8000000000ull;  // 500 s of a 16 MHz part
};

// Sets the session's scenario and its world: every sense and action ID the
// scenario names.
void setScenario(Session& s, const host::Scenario& scenario);

// One function's share of a phase (plan cycles, the load, processTimers),
// callbacks excluded as in the net figure: each instruction's cycles go to
// the function its address is in.
struct ProfileFunction {
  uint64_t self = 0;       // cycles of the instructions in it
  uint64_t inclusive = 0;  // ... and while it was on the shadow call stack (each cycle once per function)
  uint64_t calls = 0;      // CALL/RCALL/ICALL/EICALL into it, and jumps to its first address from elsewhere
  uint32_t stack = 0;      // deepest bytes below the phase's caller SP with the PC in it
};
struct Profile {
  uint64_t cycles = 0;   // all cycles charged: the phase's net total
  uint64_t entries = 0;  // calls of the phase (plan cycles, load calls, processTimers calls)
  // Indexed like ElfInfo::functions, with one more at the end for addresses
  // no symbol covers; empty when not profiled.
  std::vector<ProfileFunction> functions;
  // Cycles per flash byte address of the instruction that took them (to read
  // against avr-objdump -d); empty when not profiled.
  std::vector<uint64_t> byAddress;
};
// Adds `from` to `into` (the same ELF's profiles, e.g. of several scenarios).
void merge(Profile& into, const Profile& from);

struct Run {
  std::string error;  // empty when the run went through
  // From the firmware's first line: ID width, monitor and counters compiled in.
  int idBits = 0, monitor = 0, counters = 0;
  int maxDepth = 0;                   // the build's INSTINCT_MAX_DEPTH
  std::vector<std::string> problems;  // SPEC §12 problems the firmware reported, in words
  std::vector<std::string> skipped;   // lenient: the plan lines the firmware refused, in words
  uint32_t linesTooLong = 0;          // refused as too long (Session::longLines)
  std::string trace;  // trace lines, each with its '\n'
  // Per plan cycle: cycles of the call, of it outside the callbacks, and the
  // stack below the caller's SP outside callbacks and with them.
  std::vector<uint64_t> gross, net;
  std::vector<uint32_t> stack, stackWithCallbacks;
  uint64_t callbacks = 0;  // callbacks made during plan cycles
  std::vector<uint64_t> timers;  // per processTimers call
  // Each call of the load, in order: the command lines then the check, or
  // the image's attach; and their sum.
  std::vector<uint64_t> load;
  uint64_t loadCycles = 0;
  uint32_t planRamBytes = 0;  // `S S` (core) or the image's runtime state
  uint32_t ramBytes = 0, ramUntouched = 0, stackPeak = 0;  // stackPeak: deepest below RAMEND, whole run
  uint64_t totalCycles = 0;
  // Session::profile: the plan cycles, the load, the processTimers calls.
  Profile planProfile, loadProfile, timersProfile;
  std::vector<ElfFunction> functions;  // what the profiles' indices name
};
Run run(const Session& s);

// The plan store firmware (store-id8-<mcu>.elf) started on an EEPROM of the
// given bytes (the part's whole EEPROM) and fed `input` over USART0, until
// it stops: at `!e`, or at the power cut an `!u` asked for. Its lines, and
// the EEPROM as it left it.
struct StoreRun {
  std::string error;
  std::vector<std::string> lines;
  std::vector<uint8_t> eeprom;
  uint64_t cycles = 0;
};
StoreRun runStore(const std::string& mcu, const std::string& elf, const std::vector<uint8_t>& eeprom,
                  const std::string& input, uint64_t maxCycles = 2000000000ull);

}  // namespace instinct::avrbench
