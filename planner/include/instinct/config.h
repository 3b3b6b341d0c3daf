// Compile-time switches of the core. Each has a default; a build overrides it
// with -D. The element ID width is a template parameter (uint8_t or uint16_t);
// INSTINCT_ID_BITS only picks the width of the convenience aliases.
#pragma once

#ifndef INSTINCT_ID_BITS
#define INSTINCT_ID_BITS 8
#endif

// Per-element executions/successes counters (SPEC §2, `D C`). 0 saves 4 bytes
// of RAM per element and the increments on the hot path.
#ifndef INSTINCT_COUNTERS
#define INSTINCT_COUNTERS 1
#endif

// Monitor events and flags (SPEC §10). 0 removes the event code and the
// per-element flag byte; `M` commands are then accepted and ignored.
#ifndef INSTINCT_MONITOR
#define INSTINCT_MONITOR 1
#endif

// The most patterns and competences on one path from a drive. The engine
// walks a drive's subtree without recursion and keeps that path in a local
// array of this many IDs, so a plan cycle's stack does not grow with the
// plan; a plan nested deeper is refused when it is checked (TooDeep).
// On AVR it follows the part's RAM: the path is on the stack, INSTINCT_MAX_DEPTH
// IDs of it, so a part with 2 KB (ATmega328P) keeps 8 and refuses a plan
// nested deeper instead of letting its stack run into the plan.
#ifndef INSTINCT_MAX_DEPTH
#if defined(__AVR__)
#include <avr/io.h>
#if RAMEND >= 0x1000
#define INSTINCT_MAX_DEPTH 16
#else
#define INSTINCT_MAX_DEPTH 8
#endif
#else
#define INSTINCT_MAX_DEPTH 1024
#endif
#endif

#if INSTINCT_ID_BITS != 8 && INSTINCT_ID_BITS != 16
#error "INSTINCT_ID_BITS must be 8 or 16"
#endif
