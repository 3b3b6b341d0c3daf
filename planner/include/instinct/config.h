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

#if INSTINCT_ID_BITS != 8 && INSTINCT_ID_BITS != 16
#error "INSTINCT_ID_BITS must be 8 or 16"
#endif
