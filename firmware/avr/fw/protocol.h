// What the bench firmware and the host harness (../harness) agree on: the
// marker values it writes to spare I/O registers, the registers themselves,
// and the line protocol on USART0. Plain constants, so that the host code
// includes this file too.
//
// Markers. GPIOR1 brackets each call into the core, GPIOR2 each callback the
// core makes (the harness subtracts the callback time from the call):
//   GPIOR1 = kMarkPlan ... runPlan() ... GPIOR1 = kMarkPlanEnd
//   GPIOR1 = kMarkTimers ... processTimers() ... GPIOR1 = kMarkTimersEnd
//   GPIOR1 = kMarkLoad ... runCommand() or check() or attach() ... GPIOR1 = kMarkLoadEnd
//   GPIOR2 = kMarkCallback ... readSense/executeAction/onEvent ... GPIOR2 = kMarkCallbackEnd
//
// Lines from the host (each ends in '\n'):
//   !w NS NA     the world has NS senses and NA actions (first line)
//   !s ID, !a ID one sense / action ID of the world, in ascending order
//   (core)  plan command lines (SPEC §11), each run by runCommand
//   !k           check the plan (SPEC §12)
//   (image) !g N the image in fwImageArea is N bytes: attach it
//   !q LINE      run a command line and send its output back (`S S`)
//   !v E         start the scenario, with every monitor event on if E is 1
//   s ID V, a ID S, t N, c K
//                the scenario's directives (S: 0 F, 1 S, 2 P, 3 E)
//   !e           the end: the firmware sleeps with interrupts off
// Lines from the firmware: the canonical trace (SPEC §13), and replies that
// start with '!', which no trace line does:
//   !fw ENGINE IDBITS MONITOR COUNTERS BASELINE  at boot (ENGINE: r or i)
//   !r N REFUSAL FIELD FREE ASKED   plan line N was refused (FREE bytes of
//                        RAM were free, the core asked for ASKED)
//   !k OK, !g OK RTBYTES FREE, !o TEXT, !x WHY
//   !v END               the scenario starts; the plan's memory ends at END
#pragma once

namespace fwproto {

constexpr unsigned char kMarkPlan = 1, kMarkPlanEnd = 2, kMarkTimers = 3, kMarkTimersEnd = 4, kMarkLoad = 5,
                        kMarkLoadEnd = 6;
constexpr unsigned char kMarkCallback = 1, kMarkCallbackEnd = 0;

// I/O addresses (for `out`) and data-space addresses (for the harness), the
// same on the ATmega328P and the ATmega2560.
constexpr unsigned kGpior1Io = 0x2A, kGpior2Io = 0x2B;
constexpr unsigned kGpior1 = kGpior1Io + 0x20, kGpior2 = kGpior2Io + 0x20, kSPL = 0x5D, kSPH = 0x5E;

// Free RAM is painted with this byte at boot.
constexpr unsigned char kPaint = 0xA5;

// Longest line the firmware takes (without its '\n').
constexpr unsigned kLineMax = 111;

// Name of the flash array the harness writes a plan image into.
#define FW_IMAGE_SYMBOL "fwImageArea"

}  // namespace fwproto
