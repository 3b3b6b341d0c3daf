// The text command set (SPEC §11), inside the core so a robot can take a plan
// over a serial line. No scanf/printf: one pass over the line, numbers parsed
// by hand, field ranges from fields.h. A refused command changes nothing.
#pragma once
#include "fields.h"
#include "planner.h"

namespace instinct {

// Where replies of D, S and I commands go: one call per line, no newline.
struct Output {
  void* context = nullptr;
  void (*line)(void* context, const char* text, uint8_t length) = nullptr;
};

// A command split into its letters and numeric fields. group == 0 means the
// line holds nothing to do (blank, comment only, or a names line). As
// parseCommand fills it, every field is in v and col; runCommand on a
// Planner parses an `A` command's fields into the plan's record instead
// (runCommand), and they are not here.
struct ParsedCommand {
  char group = 0;
  char letter = 0;
  Kind kind = Kind::Action;  // what an `A` command adds
  uint8_t n = 0;
  // Only the first n are set: not cleared, as a robot parses every line of
  // its plan at boot (clearing cost 260 cycles a line on AVR).
  uint16_t v[kMaxFields];    // signed fields as their 16-bit pattern
  uint16_t col[kMaxFields];  // 1-based column of each field
  uint16_t commandColumn = 0;
};

// Outcome of a command: `field` is the 1-based field at fault (0: the
// command itself), `column` its 1-based column in the line.
struct CommandResult {
  Refusal refusal = Refusal::None;
  uint8_t field = 0;
  uint16_t column = 0;
  bool ok() const { return refusal == Refusal::None; }
};

namespace detail {

// Whether the n characters at s spell the flash string word.
inline bool wordIs(const char* s, size_t n, const char* word) {
  size_t i = 0;
  for (; i < n; ++i)
    if (static_cast<char>(flashByte(word + i)) != s[i]) return false;
  return flashByte(word + i) == 0;
}

// Field spec of a command, in flash; null when the letters name no command.
inline const char* commandSpec(char group, char letter) {
  static const char kNone[] INSTINCT_FLASH = "";
  static const char kRI[] INSTINCT_FLASH = "nnnnnn";
  static const char kMN[] INSTINCT_FLASH = "rbbbbbb";
  static const char kMG[] INSTINCT_FLASH = "bbbbbb";
  static const char kId[] INSTINCT_FLASH = "r";
  static const char kU16[] INSTINCT_FLASH = "u";
  switch (group) {
    case 'R': return letter == 'C' ? kNone : letter == 'I' ? kRI : nullptr;
    case 'M': return letter == 'N' ? kMN : letter == 'G' ? kMG : nullptr;
    case 'D': return letter == 'N' || letter == 'C' ? kId : letter == 'H' ? kNone : nullptr;
    case 'S': return letter == 'C' || letter == 'S' ? kNone : nullptr;
    case 'I': return letter == 'S' ? kU16 : letter == 'R' ? kNone : nullptr;
    default: return nullptr;
  }
}

}  // namespace detail

namespace detail {
// The `A` command letter of each kind, in kind order.
constexpr char kKindLetters[] INSTINCT_FLASH = "APCELD";
// Kind + 1 of each letter from 'A' to 'P', 0 for none: one table read, where
// a switch took 17 cycles on AVR.
constexpr uint8_t kKindOfLetter[16] INSTINCT_FLASH = {1, 0, 3, 6, 4, 0, 0, 0, 0, 0, 0, 5, 0, 0, 0, 2};
__attribute__((always_inline)) inline uint8_t kindOfLetterPlus1(char letter) {
  const uint8_t i = static_cast<uint8_t>(letter - 'A');
  return i < 16 ? flashByte(kKindOfLetter + i) : 0;
}
}  // namespace detail

// The element kind an `A` command letter adds.
inline bool kindOfLetter(char letter, Kind& k) {
  const uint8_t v = detail::kindOfLetterPlus1(letter);
  if (!v) return false;
  k = static_cast<Kind>(v - 1);
  return true;
}
inline char letterOfKind(Kind k) { return static_cast<char>(flashByte(detail::kKindLetters + kindIndex(k))); }

namespace detail {

// The character at p, or NUL at the limit: the limit ends the text as a NUL
// does, so the scanner tests one character where it tested a pointer and a
// character.
__attribute__((always_inline)) inline char at(const char* p, const char* limit) { return p < limit ? *p : '\0'; }
// Whether c, the character at p, ends the text: NUL, CR, LF or a `//` comment.
__attribute__((always_inline)) inline bool endsText(char c, const char* p, const char* limit) {
  return c == '\0' || c == '\r' || c == '\n' || (c == '/' && at(p + 1, limit) == '/');
}
__attribute__((always_inline)) inline bool isBlank(char c) { return c == ' ' || c == '\t'; }
__attribute__((always_inline)) inline bool endsWord(char c, const char* p, const char* limit) {
  return isBlank(c) || endsText(c, p, limit);
}
// endsWord at p, out of line: the command words' tests, where flash counts
// more than a call. After blanks were skipped it also tells whether the
// text ends there, and what ends a text is at most '/', so a letter or
// digit is told apart before the call.
__attribute__((noinline)) inline bool wordEndsAt(const char* p, const char* limit) { return endsWord(at(p, limit), p, limit); }
__attribute__((always_inline)) inline const char* skipBlanks(const char* p, const char* limit) {
  while (isBlank(at(p, limit))) ++p;
  return p;
}

// skipBlanks out of line, for the command words: flash counts more there
// than a call.
__attribute__((noinline)) inline const char* blanksFrom(const char* p, const char* limit) { return skipBlanks(p, limit); }

// The largest value of each field type, by the type letter's low five bits
// (b 2, c 3, i 9, n 14, p 16, r 18, s 19, u 21): one table read where a
// chain of compares stood. A byte holds it: every largest value but the
// flag's (1) ends in 0xFF, so the table holds its high byte, 0 for 255 and
// 1 for the flag, and a value is above it when its high byte is. A high
// byte of 2 or more also means a field two bytes wide in its record
// (fieldWidth).
template <class Id>
struct FieldMax {
  static uint8_t high(char type) {
    constexpr uint8_t kId = IdTraits<Id>::kMax >> 8;
    static const uint8_t kHigh[22] INSTINCT_FLASH = {0, 0, 1, 0, 0, 0, 0, 0, 0, kId, 0, 0, 0, 0, kId, 0, kId, 0, kId, 0x7F, 0, 0xFF};
    return flashByte(kHigh + (static_cast<uint8_t>(type) & 31));
  }
};

// Refusals of field `field`, made out of line and off the hot path. At p:
// the field starts at p. In p: p is in or just after the field's text, which
// starts after the blank before it (fields are blank-separated), so the
// scanner need not keep each field's start.
__attribute__((noinline)) inline CommandResult refusalAt(Refusal r, uint8_t field, const char* s, const char* p) {
  return CommandResult{r, field, static_cast<uint16_t>(p - s + 1)};
}
__attribute__((noinline)) inline CommandResult refusalIn(Refusal r, uint8_t field, const char* s, const char* p) {
  while (p > s && !isBlank(p[-1])) --p;
  return refusalAt(r, field, s, p);
}

// The fields of a command, spec giving their types, from p; s is the line,
// for columns. Each goes to out as a uint16_t (pc.v), and its column to col
// (pc.col). A success has no field or column to name, so it returns in them
// the number of fields read. Out of line and with few live values, so that
// they stay in registers on AVR, and all in registers: no frame.
template <class Id>
__attribute__((noinline)) CommandResult scanFields(const char* p, const char* const limit, const char* spec, uint16_t* out,
                                                   const char* const s, uint16_t* col) {
  for (uint8_t field = 1;; ++field) {
    const char type = static_cast<char>(flashByte(spec++));
    char c;
    while (isBlank(c = at(p, limit))) ++p;
    uint8_t d = static_cast<uint8_t>(c - '0');
    bool negative = false;
    if (d > 9) {  // not a digit: the end of the text, a sign, or no number
      if (endsText(c, p, limit)) {
        if (type) return refusalAt(Refusal::MissingField, field, s, p);
        return CommandResult{Refusal::None, static_cast<uint8_t>(field - 1), 0};
      }
      if (!type) return refusalAt(Refusal::ExtraField, field, s, p);
      if (c != '-') return refusalAt(Refusal::NotANumber, field, s, p);
      negative = true;
      d = static_cast<uint8_t>(at(++p, limit) - '0');
      if (d > 9) return refusalIn(Refusal::NotANumber, field, s, p);
    } else if (!type) {
      return refusalAt(Refusal::ExtraField, field, s, p);
    }
    col[field - 1] = static_cast<uint16_t>(p - negative - s + 1);
    uint16_t v = d;
    bool big = false;  // beyond 65535
    for (;;) {
      if (++p == limit) {
        c = '\0';
        break;
      }
      c = *p;
      d = static_cast<uint8_t>(c - '0');
      if (d > 9) break;
      // Only a value of 6400 or more can overflow: one test of its high byte.
      if (static_cast<uint8_t>(v >> 8) >= 25 && (v > 6553 || (v == 6553 && d > 5)))
        big = true;
      else
        v = static_cast<uint16_t>(v * 10 + d);
    }
    if (c == ' ')
      ++p;  // the usual one blank after a field, passed here rather than read again
    else if (!endsWord(c, p, limit))
      return refusalIn(Refusal::NotANumber, field, s, p);
    const uint8_t high = FieldMax<Id>::high(type);
    if (negative) {  // rare: only signed fields take a sign (to -32768), and -0 anywhere
      if (type == 's' ? v > 32768 : v != 0) big = true;
      v = static_cast<uint16_t>(-v);
    } else if (high == 1 ? v > 1 : static_cast<uint8_t>(v >> 8) > high) {
      big = true;
    }
    // p - 1 is in the field: its last digit, or the blank just passed.
    if (big || (type == 'i' && v == 0)) return refusalIn(Refusal::OutOfRange, field, s, p - 1);
    *out++ = v;
  }
}

// The scanner behind parseCommand: the command's words, then its fields
// (scanFields).
template <class Id>
__attribute__((noinline)) CommandResult scanCommand(const char* s, size_t len, ParsedCommand& pc) {
  pc.group = 0;
  pc.letter = 0;
  pc.n = 0;
  const char* const limit = s + len;
  const char* p = blanksFrom(s, limit);
  char c = at(p, limit);
  if (c <= '/' && wordEndsAt(p, limit)) return CommandResult();
  // The command words are tested out of line (wordEndsAt, blanksFrom): a
  // line has few of them, and the flash is better spent on the fields.
  if (c == 'P' && limit - p >= 4 && p[1] == 'L' && p[2] == 'A' && p[3] == 'N' &&
      wordEndsAt(p + 4, limit)) {
    p = blanksFrom(p + 4, limit);
    c = at(p, limit);
    if (c <= '/' && wordEndsAt(p, limit)) return CommandResult();
  }
  pc.commandColumn = static_cast<uint16_t>(p - s + 1);
  const CommandResult unknown{Refusal::UnknownCommand, 0, pc.commandColumn};
  const char group = c;
  ++p;
  if (!wordEndsAt(p, limit)) {
    // A longer word: a names line, or no command.
    const char* const word = p - 1;
    while (!wordEndsAt(p, limit)) ++p;
    static const char kElem[] INSTINCT_FLASH = "PELEM";
    static const char kAction[] INSTINCT_FLASH = "RACTION";
    static const char kSense[] INSTINCT_FLASH = "RSENSE";
    const size_t n = static_cast<size_t>(p - word);
    if (wordIs(word, n, kElem) || wordIs(word, n, kAction) || wordIs(word, n, kSense)) return CommandResult();
    return unknown;
  }
  p = blanksFrom(p, limit);
  const char letter = at(p, limit);
  if (letter <= '/' && wordEndsAt(p, limit)) return unknown;
  ++p;
  if (!wordEndsAt(p, limit)) return unknown;
  const char* spec;
  Kind kind = Kind::Action;
  if (group == 'A')
    spec = kindOfLetter(letter, kind) ? fieldSpec(kind) : nullptr;
  else
    spec = commandSpec(group, letter);
  if (!spec) return unknown;
  p = blanksFrom(p, limit);
  pc.col[0] = static_cast<uint16_t>(p - s + 1);
  const CommandResult r = scanFields<Id>(p, limit, spec, pc.v, s, pc.col);
  if (!r.ok()) return r;
  pc.n = r.field;
  pc.group = group;
  pc.letter = letter;
  pc.kind = kind;
  return CommandResult();
}

}  // namespace detail

// Splits and range-checks one line for ID type Id. Comments (`//`), a CR LF
// ending, a `PLAN ` prefix and names lines (PELEM, RACTION, RSENSE) are
// handled here; a refusal names the field and its column.
template <class Id>
CommandResult parseCommand(const char* s, size_t len, ParsedCommand& pc) {
  return detail::scanCommand<Id>(s, len, pc);
}

namespace detail {

// A reply line being built, small enough for an AVR stack.
struct LineBuffer {
  char text[96];
  uint8_t n = 0;
  void put(char c) {
    if (n < sizeof(text)) text[n++] = c;
  }
  // Every number a reply holds fits a size_t: 16-bit division on AVR, where
  // 32-bit division would pull in another 200 bytes of libgcc.
  using Magnitude = size_t;
  void number(Magnitude v, bool negative = false) {
    if (n && text[n - 1] != ' ') put(' ');
    if (negative) put('-');
    char digits[20];
    uint8_t k = 0;
    do {
      digits[k++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v);
    while (k) put(digits[--k]);
  }
  void signedNumber(int16_t v) {
    const bool negative = v < 0;
    number(negative ? static_cast<uint16_t>(-static_cast<uint16_t>(v)) : static_cast<uint16_t>(v), negative);
  }
  void send(const Output* out) {
    if (out && out->line) out->line(out->context, text, n);
  }
};

// The kinds in the order R I and S C list their counts: AP APE C CE D A.
inline uint8_t listedKind(uint8_t i) {
  static const uint8_t kOrder[kKinds] INSTINCT_FLASH = {1, 4, 2, 3, 5, 0};
  return flashByte(kOrder + i);
}

inline CommandResult refusal(const ParsedCommand& pc, Refusal r, uint8_t field) {
  return CommandResult{r, field, field ? pc.col[field - 1] : pc.commandColumn};
}

// D, S and I: the commands that reply. Out of line, so that the reply buffer
// is not in the frame of the commands a plan upload is made of.
template <class Target>
__attribute__((noinline)) CommandResult replyCommand(Target& t, const ParsedCommand& pc, const Output* out) {
  using Id = typename Target::IdType;
  LineBuffer line;
  Kind kind = Kind::Action;
  Id index = 0;
  switch (pc.group) {
    case 'D':
      if (pc.letter == 'H') {
        line.number(t.highestId());
      } else {
        if (!t.find(static_cast<Id>(pc.v[0]), kind, index)) return refusal(pc, Refusal::NotFound, 1);
        if (pc.letter == 'N') {
          ElementFields e;
          t.describe(kind, index, e);
          line.put('A');
          line.put(' ');
          line.put(letterOfKind(kind));
          const char* spec = fieldSpec(kind);
          for (uint8_t i = 0; i < e.n; ++i)
            if (flashByte(spec + i) == 's')
              line.signedNumber(static_cast<int16_t>(e.f[i]));
            else
              line.number(e.f[i]);
        } else {
          line.number(pc.v[0]);
#if INSTINCT_COUNTERS
          const ElementCounters c = t.counters(kind, index);
          line.number(c.executions);
          line.number(c.successes);
#endif
        }
      }
      break;
    case 'S':
      if (pc.letter == 'C') {
        for (uint8_t i = 0; i < kKinds; ++i) line.number(t.counts().n[listedKind(i)]);
      } else {
        line.number(t.bytesUsed());
      }
      break;
    default:  // 'I'
      if (pc.letter == 'S') {
        t.setPlanId(pc.v[0]);
        return CommandResult();
      }
      line.number(t.planId());
      break;
  }
  line.send(out);
  return CommandResult();
}

}  // namespace detail

namespace detail {

// Every command but `A`.
template <class Target>
CommandResult executeOther(Target& t, const ParsedCommand& pc, const Output* out) {
  using Id = typename Target::IdType;
  switch (pc.group) {
    case 0: return CommandResult();
    case 'R':
      if (t.readOnly()) return refusal(pc, Refusal::ReadOnly, 0);
      if (pc.letter == 'C') {
        t.clear();
        return CommandResult();
      } else {
        Counts<Id> cap;
        for (uint8_t i = 0; i < kKinds; ++i) cap.n[listedKind(i)] = static_cast<Id>(pc.v[i]);
        const Refusal r = t.reserve(cap);
        return r == Refusal::None ? CommandResult() : refusal(pc, r, 0);
      }
    case 'M': {
      Kind kind = Kind::Action;
      Id index = 0;
      uint8_t flags = 0;
      const uint8_t first = pc.letter == 'N' ? 1 : 0;
      for (uint8_t i = 0; i < kEvents; ++i)
        if (pc.v[first + i]) flags = static_cast<uint8_t>(flags | (1u << i));
      if (pc.letter == 'N' && !t.find(static_cast<Id>(pc.v[0]), kind, index)) return refusal(pc, Refusal::NotFound, 1);
#if INSTINCT_MONITOR
      if (pc.letter == 'N')
        t.setMonitorFlags(kind, index, flags);
      else
        t.setGlobalMonitorFlags(flags);
#endif
      return CommandResult();
    }
    default: return replyCommand(t, pc, out);
  }
}

inline CommandResult added(const ParsedCommand& pc, Refusal r) {
  return r == Refusal::None ? CommandResult() : refusal(pc, r, r == Refusal::DuplicateId ? 1 : 0);
}

}  // namespace detail

// Carries out a parsed command on a target (Planner or ImagePlanner).
template <class Target>
CommandResult executeCommand(Target& t, const ParsedCommand& pc, const Output* out) {
  if (pc.group == 'A') {
    if (t.readOnly()) return detail::refusal(pc, Refusal::ReadOnly, 0);
    return detail::added(pc, t.addFields(pc.kind, pc.v, pc.n));
  }
  return detail::executeOther(t, pc, out);
}

// Parses and carries out one command line.
template <class Target>
CommandResult runCommand(Target& t, const char* line, size_t len, const Output* out = nullptr) {
  ParsedCommand pc;
  const CommandResult r = parseCommand<typename Target::IdType>(line, len, pc);
  if (!r.ok()) return r;
  return executeCommand(t, pc, out);
}

namespace detail {

// runCommand on a Planner for every line loadLine leaves: as on any target
// (parseCommand, executeCommand), where an `A` command is added from the
// parsed command (Planner::addFields), which changes nothing when it is
// refused. The few lines that come here need not be fast, and the core's
// flash is budgeted.
template <class Id>
__attribute__((noinline)) CommandResult runLine(Planner<Id>& t, const char* line, size_t len, const Output* out) {
  ParsedCommand pc;
  const CommandResult r = parseCommand<Id>(line, len, pc);
  if (!r.ok()) return r;
  return executeCommand(t, pc, out);
}

// A plan line as a plan file writes it, `PLAN A x ` or `A x ` with one space
// each and x a kind letter, then numbers in range, blank-separated by
// spaces, to the end of the text, with room for it and a new ID: added here
// at once (true); any other line, or one with anything else in it, loadLine
// leaves to runLine, which reads it again from its start. Such a line is what runLine
// would make of it, found with fewer tests: no tab, comment or line end to
// look for, a sign only in a signed field, and no column to keep, as a line
// that is refused is read again (AVR, R5 Plan6: a line 846 -> 730 cycles at
// the median).
template <class Id>
__attribute__((always_inline)) inline bool plainLineAdded(Planner<Id>& t, const char* line, size_t len) {
  const char* const limit = line + len;
  const char* p = line;
  uint8_t k = 0;
  if (len >= 4) {
    if (p[0] == 'P' && len >= 9 && p[1] == 'L' && p[2] == 'A' && p[3] == 'N' && p[4] == ' ') p += 5;
    if (p[0] == 'A' && p[1] == ' ' && p[3] == ' ') k = kindOfLetterPlus1(p[2]);
  }
  if (k) {
    const Kind kind = static_cast<Kind>(k - 1);
    uint8_t* const slot = t.nextRecord(kind);
    p += 4;
    if (slot) {
      uint8_t* w = slot;
      const char* spec = fieldSpec(kind);
      uint16_t parent = 0;
      for (;;) {
        char type = static_cast<char>(flashByte(spec++));
        char c;
        while ((c = at(p, limit)) == ' ') ++p;
        uint8_t d = static_cast<uint8_t>(c - '0');
        if (!type) {
          if (c) goto other;  // more than the fields, or the limit is not reached (a NUL)
          break;
        }
        if (d > 9) {
          // A sign, of a signed field (a robot's plans have negative action
          // values): the type becomes the sign, not a flag of its own, which
          // took a register too many on AVR.
          if (c != '-' || type != 's') goto other;
          type = '-';
          d = static_cast<uint8_t>(at(++p, limit) - '0');
          if (d > 9) goto other;
        }
        uint16_t v = d;
        for (;;) {
          if (++p == limit) break;
          d = static_cast<uint8_t>(*p - '0');
          if (d > 9) {
            if (*p != ' ') goto other;
            ++p;
            break;
          }
          if (static_cast<uint8_t>(v >> 8) >= 25) goto other;  // 64000 or more: may overflow
          v = static_cast<uint16_t>(v * 10 + d);
        }
        if (type == '-') {
          if (v > 32768) goto other;
          v = static_cast<uint16_t>(-v);
          *w++ = static_cast<uint8_t>(v);
          *w++ = static_cast<uint8_t>(v >> 8);
          continue;
        }
        // Most values are below 256, which every type takes but a flag
        // (0 or 1) and an ID (not 0): the largest value is looked up only
        // for the others.
        const uint8_t top = static_cast<uint8_t>(v >> 8);
        if (top == 0) {
          if (type == 'b' ? v > 1 : type == 'i' && v == 0) goto other;
        } else {
          const uint8_t high = FieldMax<Id>::high(type);
          if (top > high || high == 1) goto other;  // high 1: a flag
        }
        if (type == 'p') {
          parent = v;
        } else {
          *w++ = static_cast<uint8_t>(v);
          if (fieldWidth<Id>(type) == 2) *w++ = top;
        }
      }
      return t.addAt(kind, slot, parent) == Refusal::None;
    }
  }
other:
  return false;
}

#if defined(__AVR__) && INSTINCT_AVR_ASM && !INSTINCT_ID_DIRECTORY
// loadLine with 8-bit IDs in hand-written AVR (R5 Plan6: a line 696 -> 437
// cycles at the median), the C++ above being the reference: the same plain
// lines, each added as addAt adds it, and every other line, or one this
// takes less than the C++ does (a line of 256 characters or more, a NUL, a
// linked plan), left to runLine. Its fields are read by class bytes made at
// compile time from the field specs (kFields*), where the C++ tests type
// letters. RobotLink.PlanLinesLoadOnTheRobotAsOnTheHost holds it to the C++.
struct PlainLineAsm {
  // A field's class: what its value may be and how it is written (8-bit IDs).
  static constexpr uint8_t kField = 0x80;   // any field (0 ends the kind's list)
  static constexpr uint8_t kByte = 0x40;    // a byte, 0..255 (c, n, r): the most, tested first
  static constexpr uint8_t kWide = 0x01;    // two bytes (u, s)
  static constexpr uint8_t kSigned = 0x02;  // takes a sign; at most 32767 without (s)
  static constexpr uint8_t kParent = 0x04;  // kept for the parent slot, not written (p)
  static constexpr uint8_t kOwnId = 0x08;   // not 0, and the ID checked for duplicates (i)
  static constexpr uint8_t kFlag = 0x10;    // 0 or 1 (b)
  static constexpr uint8_t classOf(char t) {
    return t == 'i'   ? kField | kOwnId
           : t == 'p' ? kField | kParent
           : t == 'b' ? kField | kFlag
           : t == 'u' ? kField | kWide
           : t == 's' ? kField | kWide | kSigned
                      : kField | kByte;  // c, n, r
  }
  // The table: 16 bytes by kind letter - 'A', the offset of the kind's entry
  // (0: no kind); 8 bytes 1 << i; then each kind's entry: its index, its
  // record size and its field classes, 0 at the end.
  static constexpr uint8_t kBits = 16, kEntries = 24;
  struct Table {
    uint8_t b[kEntries + 3 * kKinds + sizeof kFieldsA + sizeof kFieldsP + sizeof kFieldsC + sizeof kFieldsE +
              sizeof kFieldsL + sizeof kFieldsD - kKinds];
  };
  static constexpr Table table() {
    Table t{};
    const char* const specs[kKinds] = {kFieldsA, kFieldsP, kFieldsC, kFieldsE, kFieldsL, kFieldsD};
    for (uint8_t i = 0; i < 8; ++i) t.b[kBits + i] = static_cast<uint8_t>(1u << i);
    uint8_t at = kEntries;
    for (uint8_t k = 0; k < kKinds; ++k) {
      t.b[kKindLetters[k] - 'A'] = at;
      t.b[at++] = k;
      t.b[at++] = RecordSize<uint8_t>::of(static_cast<Kind>(k));
      for (const char* f = specs[k]; *f; ++f) t.b[at++] = classOf(*f);
      t.b[at++] = 0;
    }
    return t;
  }
  static_assert(kindIndex(Kind::CompetenceElement) == 3 && kindIndex(Kind::ActionPatternElement) == 4,
                "the parent slots below");

  // Whether the line was added; false leaves the plan as it was (bytes in
  // the kind's free record aside, which nothing reads).
  __attribute__((always_inline)) static bool add(Planner<uint8_t>& t, const char* line, size_t len) {
    static constexpr Table kTable INSTINCT_FLASH = table();
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Winvalid-offsetof"
    using P = Planner<uint8_t>;
    // The displacements below (ldd, std, sbiw) reach 63 bytes.
    static_assert(__builtin_offsetof(P, cap_) - __builtin_offsetof(P, engine_.plan_.count) <= 64 &&
                      __builtin_offsetof(P, engine_.plan_.count) - __builtin_offsetof(P, engine_.plan_.base) < 63 &&
                      __builtin_offsetof(P, ids_.bits) + 32 - __builtin_offsetof(P, cap_) <= 64 &&
                      __builtin_offsetof(P, scratch_) + 2 - __builtin_offsetof(P, cap_) <= 64 &&
                      __builtin_offsetof(P, linked_) - __builtin_offsetof(P, cap_) < 64 &&
                      __builtin_offsetof(P, changed_) - __builtin_offsetof(P, cap_) < 64,
                  "the planner's fields the assembly reads and writes, as it reaches them");
    // Registers: X the text, Y the record, Z the table, r18 the characters
    // left, r19 the field's class, r20 the character, r22:r21 the value,
    // r23 10, r24 the kind, r25 the parent, r9 the ID. 9x: not added, out
    // by a jump to notPlain (asm goto: no result to test after it).
    __asm__ goto(
        "clt\n\t"  // T: the value has a sign
        "rjmp 2f\n"
        "90:\n"
        "91:\n\t"  // the branches' way out
        "rjmp %l[notPlain]\n"
        "4:\n\t"  // no `PLAN `: the `A` already read
        "subi r20, 'A'\n\t"
        "rjmp 1f\n"
        "2:\n\t"
        "tst %B[len]\n\t"
        "brne 91b\n\t"
        "mov r18, %A[len]\n\t"
        "cpi r18, 4\n\t"
        "brlo 91b\n\t"
        "movw r26, %[line]\n\t"
        // `PLAN ` and `A x `, compared as one number (subi, then sbci: Z
        // stays set only while every byte matched), one branch at the end.
        "ld r20, X+\n\t"
        "cpi r20, 'P'\n\t"
        "brne 4b\n\t"
        "cpi r18, 9\n\t"
        "brlo 91b\n\t"
        "subi r18, 5\n\t"
        "ld r20, X+\n\t"
        "subi r20, 'L'\n\t"
        "ld r20, X+\n\t"
        "sbci r20, 'A'\n\t"
        "ld r20, X+\n\t"
        "sbci r20, 'N'\n\t"
        "ld r20, X+\n\t"
        "sbci r20, ' '\n\t"
        "ld r20, X+\n\t"
        "sbci r20, 'A'\n"
        "1:\n\t"
        "ld r20, X+\n\t"
        "sbci r20, ' '\n\t"
        "ld r24, X+\n\t"
        "ld r20, X+\n\t"
        "sbci r20, ' '\n\t"
        "brne 91b\n\t"
        "subi r18, 4\n\t"
        "subi r24, 'A'\n\t"
        "cpi r24, 16\n\t"
        "brsh 91b\n\t"
        "ldi r30, lo8(%[tab])\n\t"
        "ldi r31, hi8(%[tab])\n\t"
        "add r30, r24\n\t"
        "adc r31, r1\n\t"
        "lpm r0, Z\n\t"
        "tst r0\n\t"
        "breq 91b\n\t"
        "ldi r30, lo8(%[tab])\n\t"
        "ldi r31, hi8(%[tab])\n\t"
        "add r30, r0\n\t"
        "adc r31, r1\n\t"
        "lpm r24, Z+\n\t"
        "lpm r23, Z+\n\t"
        // Room (count < capacity, 63 bytes on), and Y = base + count * size.
        "movw r28, %[t]\n\t"
        "subi r28, lo8(-(%[oCount]))\n\t"
        "sbci r29, hi8(-(%[oCount]))\n\t"
        "add r28, r24\n\t"
        "adc r29, r1\n\t"
        "ld r22, Y+\n\t"  // Y+: a capacity 64 bytes on is in reach
        "ldd r0, Y + %[oCap] - %[oCount] - 1\n\t"
        "cp r22, r0\n\t"
        "brsh 91b\n\t"
        "sbiw r28, %[oCount] - %[oBase] + 1\n\t"
        "add r28, r24\n\t"
        "adc r29, r1\n\t"
        "ld r0, Y+\n\t"
        "ld r29, Y\n\t"
        "mov r28, r0\n\t"
        "mul r22, r23\n\t"
        "add r28, r0\n\t"
        "adc r29, r1\n\t"
        "clr r1\n\t"
        "ldi r23, 10\n"
        // The next field: blanks, then a number.
        "10:\n\t"
        "lpm r19, Z+\n"
        "11:\n\t"
        "subi r18, 1\n\t"
        "brcs 94f\n\t"
        "ld r20, X+\n\t"
        "cpi r20, ' '\n\t"
        "breq 11b\n\t"
        "subi r20, '0'\n\t"
        "cpi r20, 10\n\t"
        "brsh 95f\n\t"
        "mov r21, r20\n\t"
        // The second digit: below 10, v * 10 + d fits a byte untested.
        "subi r18, 1\n\t"
        "brcs 14f\n\t"
        "ld r20, X+\n\t"
        "subi r20, '0'\n\t"
        "cpi r20, 10\n\t"
        "brsh 13f\n\t"
        "mul r21, r23\n\t"
        "mov r21, r0\n\t"
        "add r21, r20\n"
        // Digits while the value is below 250: v * 10 + d in a byte.
        "12:\n\t"
        "subi r18, 1\n\t"
        "brcs 14f\n\t"
        "ld r20, X+\n\t"
        "subi r20, '0'\n\t"
        "cpi r20, 10\n\t"
        "brsh 13f\n\t"
        "cpi r21, 25\n\t"
        "brsh 15f\n\t"
        "mul r21, r23\n\t"  // below 250: r1 stays 0
        "mov r21, r0\n\t"
        "add r21, r20\n\t"
        "rjmp 12b\n"
        "13:\n\t"
        "cpi r20, 0xF0\n\t"  // ' ' - '0': the one blank after a field
        "brne 92f\n"
        // A value below 256 in r21 (the blank falls through: a cycle a field).
        "16:\n\t"
        "brts 17f\n\t"
        "sbrs r19, 6\n\t"  // kByte
        "rjmp 40f\n\t"
        "st Y+, r21\n\t"
        "rjmp 10b\n"
        "14:\n\t"
        "ldi r18, 0\n\t"
        "rjmp 16b\n"
        "92:\n\t"
        "rjmp 90b\n"
        "94:\n\t"
        "rjmp 30f\n"
        "95:\n\t"
        "rjmp 20f\n"
        "17:\n\t"  // -v: a signed field's two bytes
        "clt\n\t"
        "neg r21\n\t"
        "sbc r22, r22\n\t"
        "st Y+, r21\n\t"
        "st Y+, r22\n\t"
        "rjmp 10b\n"
        "40:\n\t"
        "sbrc r19, 0\n\t"  // kWide
        "rjmp 43f\n\t"
        "sbrc r19, 2\n\t"  // kParent
        "rjmp 41f\n\t"
        "sbrc r19, 4\n\t"  // kFlag
        "rjmp 42f\n\t"
        "sbrs r19, 3\n\t"  // kOwnId, or 0: more numbers than fields
        "rjmp 93f\n\t"
        "tst r21\n\t"  // not 0
        "breq 93f\n\t"
        "mov r9, r21\n\t"
        "st Y+, r21\n\t"
        "rjmp 10b\n"
        "41:\n\t"
        "mov r25, r21\n\t"
        "rjmp 10b\n"
        "42:\n\t"
        "cpi r21, 2\n\t"
        "brsh 93f\n\t"
        "st Y+, r21\n\t"
        "rjmp 10b\n"
        "43:\n\t"
        "st Y+, r21\n\t"
        "st Y+, r1\n\t"
        "rjmp 10b\n"
        "93:\n\t"
        "rjmp 90b\n"
        // Digits from 250 on: v * 10 + d in r22:r21, while v < 6400 (no
        // overflow, as the C++ stops).
        "15:\n\t"
        "clr r22\n"
        "18:\n\t"
        "mul r22, r23\n\t"  // v < 6400: the high byte's product fits a byte
        "mov r22, r0\n\t"
        "mul r21, r23\n\t"
        "mov r21, r0\n\t"
        "add r22, r1\n\t"
        "clr r1\n\t"
        "add r21, r20\n\t"
        "adc r22, r1\n\t"
        "subi r18, 1\n\t"
        "brcs 19f\n\t"
        "ld r20, X+\n\t"
        "subi r20, '0'\n\t"
        "cpi r20, 10\n\t"
        "brsh 21f\n\t"
        "cpi r22, 25\n\t"
        "brlo 18b\n\t"
        "rjmp 90b\n"
        "21:\n\t"
        "cpi r20, 0xF0\n\t"
        "breq 22f\n\t"
        "rjmp 90b\n"
        "19:\n\t"
        "ldi r18, 0\n"
        "22:\n\t"
        "tst r22\n\t"
        "breq 16b\n\t"
        "brts 23f\n\t"
        "sbrs r19, 0\n\t"  // a byte: too large
        "rjmp 90b\n\t"
        "sbrs r19, 1\n\t"
        "rjmp 24f\n\t"
        "cpi r22, 0x80\n\t"  // signed: at most 32767
        "brsh 96f\n"
        "24:\n\t"
        "st Y+, r21\n\t"
        "st Y+, r22\n\t"
        "rjmp 10b\n"
        "23:\n\t"  // -v, v at most 32768
        "clt\n\t"
        "ldi r20, 0x80\n\t"
        "cp r1, r21\n\t"
        "cpc r20, r22\n\t"
        "brlo 96f\n\t"
        "com r22\n\t"
        "neg r21\n\t"
        "sbci r22, 0xFF\n\t"
        "rjmp 24b\n"
        "96:\n\t"
        "rjmp 90b\n"
        // Not a digit: a sign, in a signed field only, then a digit.
        "20:\n\t"
        "cpi r20, 0xFD\n\t"  // '-' - '0'
        "brne 96b\n\t"
        "sbrs r19, 1\n\t"
        "rjmp 90b\n\t"
        "set\n\t"
        "subi r18, 1\n\t"
        "brcs 96b\n\t"
        "ld r20, X+\n\t"
        "subi r20, '0'\n\t"
        "cpi r20, 10\n\t"
        "brsh 96b\n\t"
        "mov r21, r20\n\t"
        "rjmp 12b\n"
        // The end of the text: every field read? Then add it as addAt does.
        "97:\n\t"  // the way out of the end's tests
        "rjmp %l[notPlain]\n"
        "30:\n\t"
        "tst r19\n\t"
        "brne 97b\n\t"
        "movw r30, %[t]\n\t"  // Z: the fields from cap_ to changed_, 47 bytes
        "subi r30, lo8(-(%[oCap]))\n\t"
        "sbci r31, hi8(-(%[oCap]))\n\t"
        "ldd r0, Z + %[oLinked] - %[oCap]\n\t"
        "tst r0\n\t"
        "brne 97b\n\t"  // linked: addAt unlinks first
        // The ID in use? Bit id & 7 (1, times 4, 2, 16 by its bits) of byte
        // id >> 3 of the bitmap.
        "ldi r21, 1\n\t"
        "sbrc r9, 1\n\t"
        "ldi r21, 4\n\t"
        "sbrc r9, 0\n\t"
        "lsl r21\n\t"
        "sbrc r9, 2\n\t"
        "swap r21\n\t"
        "mov r20, r9\n\t"
        "lsr r20\n\t"
        "lsr r20\n\t"
        "lsr r20\n\t"
        "movw r28, r30\n\t"
        "add r28, r20\n\t"
        "adc r29, r1\n\t"
        "ldd r20, Y + %[oBits] - %[oCap]\n\t"
        "mov r0, r20\n\t"
        "and r0, r21\n\t"
        "brne 97b\n\t"  // the ID is taken
        "or r20, r21\n\t"
        "std Y + %[oBits] - %[oCap], r20\n\t"
        "movw r28, r30\n\t"
        "subi r28, lo8(%[oCap] - %[oCount])\n\t"
        "sbci r29, hi8(%[oCap] - %[oCount])\n\t"
        "add r28, r24\n\t"
        "adc r29, r1\n\t"
        "ld r22, Y\n\t"
        "mov r20, r22\n\t"
        "inc r20\n\t"
        "st Y, r20\n\t"
        // A CE's or APE's parent ID to its slot: scratch + index, a CE's
        // after the APEs' (parentSlot).
        "clr r0\n\t"
        "cpi r24, 4\n\t"
        "breq 35f\n\t"
        "cpi r24, 3\n\t"
        "brne 36f\n\t"
        "ldd r0, Z + 4\n"  // cap_[APE]
        "35:\n\t"
        "ldd r28, Z + %[oScratch] - %[oCap]\n\t"
        "ldd r29, Z + %[oScratch] - %[oCap] + 1\n\t"
        "add r28, r22\n\t"
        "adc r29, r1\n\t"
        "add r28, r0\n\t"
        "adc r29, r1\n\t"
        "st Y, r25\n"
        "36:\n\t"
        "ldi r20, 1\n\t"
        "std Z + %[oChanged] - %[oCap], r20\n\t"
        :
        : [t] "r"(&t), [line] "r"(line), [len] "r"(len), [tab] "i"(&kTable), [kBits] "i"(kBits),
          [oLinked] "i"(__builtin_offsetof(P, linked_)), [oChanged] "i"(__builtin_offsetof(P, changed_)),
          [oCount] "i"(__builtin_offsetof(P, engine_.plan_.count)), [oCap] "i"(__builtin_offsetof(P, cap_)),
          [oBase] "i"(__builtin_offsetof(P, engine_.plan_.base)), [oBits] "i"(__builtin_offsetof(P, ids_.bits)),
          [oScratch] "i"(__builtin_offsetof(P, scratch_))
        : "r0", "r9", "r18", "r19", "r20", "r21", "r22", "r23", "r24", "r25", "r26", "r27", "r28", "r29",
          "r30", "r31", "memory"
        : notPlain);
#pragma GCC diagnostic pop
    return true;
  notPlain:
    return false;
  }
};

__attribute__((always_inline)) inline bool plainLineAdded(Planner<uint8_t>& t, const char* line, size_t len) {
  return PlainLineAsm::add(t, line, len);
}
#endif

template <class Id>
__attribute__((noinline)) CommandResult loadLine(Planner<Id>& t, const char* line, size_t len, const Output* out) {
  if (plainLineAdded(t, line, len)) return CommandResult();
  return runLine(t, line, len, out);
}

}  // namespace detail

// The same on a Planner, as a robot loads its plan (loadLine, runLine).
template <class Id>
CommandResult runCommand(Planner<Id>& t, const char* line, size_t len, const Output* out = nullptr) {
  return detail::loadLine(t, line, len, out);
}

}  // namespace instinct
