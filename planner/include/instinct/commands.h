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
// line holds nothing to do (blank, comment only, or a names line).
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

// The element kind an `A` command letter adds.
inline bool kindOfLetter(char letter, Kind& k) {
  switch (letter) {
    case 'D': k = Kind::Drive; return true;
    case 'C': k = Kind::Competence; return true;
    case 'A': k = Kind::Action; return true;
    case 'P': k = Kind::ActionPattern; return true;
    case 'E': k = Kind::CompetenceElement; return true;
    case 'L': k = Kind::ActionPatternElement; return true;
    default: return false;
  }
}
inline char letterOfKind(Kind k) {
  static const char kLetters[] INSTINCT_FLASH = "APCELD";
  return static_cast<char>(flashByte(kLetters + kindIndex(k)));
}

namespace detail {

// What ends the text of a line at p (< limit): NUL, CR, LF or a `//` comment.
__attribute__((always_inline)) inline bool endsText(const char* p, const char* limit) {
  const char c = *p;
  return c == '\0' || c == '\r' || c == '\n' || (c == '/' && p + 1 < limit && p[1] == '/');
}
// Whether nothing is left to read at p: the limit, or the end of the text.
__attribute__((always_inline)) inline bool atEnd(const char* p, const char* limit) {
  return p == limit || endsText(p, limit);
}
__attribute__((always_inline)) inline bool endsWord(const char* p, const char* limit) { return *p == ' ' || *p == '\t' || endsText(p, limit); }
__attribute__((always_inline)) inline const char* skipBlanks(const char* p, const char* limit) {
  while (p < limit && (*p == ' ' || *p == '\t')) ++p;
  return p;
}
__attribute__((always_inline)) inline const char* wordEnd(const char* p, const char* limit) {
  while (p < limit && !endsWord(p, limit)) ++p;
  return p;
}

}  // namespace detail

// Splits and range-checks one line for ID type Id. Comments (`//`), a CR LF
// ending, a `PLAN ` prefix and names lines (PELEM, RACTION, RSENSE) are
// handled here; a refusal names the field and its column. Written for speed,
// as a robot parses every line of its plan at boot: one pass, and a field's
// characters are looked at once, as digits, until one is not a digit. Out of
// line, so that its few live values stay in registers.
template <class Id>
__attribute__((noinline)) CommandResult parseCommand(const char* s, size_t len, ParsedCommand& pc) {
  using detail::skipBlanks;
  using detail::wordEnd;
  pc.group = 0;
  pc.letter = 0;
  pc.n = 0;
  const char* const limit = s + len;
  const char* p = skipBlanks(s, limit);
  if (detail::atEnd(p, limit)) return CommandResult();
  const char* end = wordEnd(p, limit);
  if (end - p == 4 && p[0] == 'P' && p[1] == 'L' && p[2] == 'A' && p[3] == 'N') {
    p = skipBlanks(end, limit);
    if (detail::atEnd(p, limit)) return CommandResult();
    end = wordEnd(p, limit);
  }
  pc.commandColumn = static_cast<uint16_t>(p - s + 1);
  const CommandResult unknown{Refusal::UnknownCommand, 0, pc.commandColumn};
  if (end - p != 1) {
    static const char kElem[] INSTINCT_FLASH = "PELEM";
    static const char kAction[] INSTINCT_FLASH = "RACTION";
    static const char kSense[] INSTINCT_FLASH = "RSENSE";
    const size_t n = static_cast<size_t>(end - p);
    if (detail::wordIs(p, n, kElem) || detail::wordIs(p, n, kAction) || detail::wordIs(p, n, kSense))
      return CommandResult();
    return unknown;
  }
  const char group = *p;
  p = skipBlanks(end, limit);
  if (detail::atEnd(p, limit) || wordEnd(p, limit) != p + 1) return unknown;
  const char letter = *p++;
  const char* spec;
  Kind kind = Kind::Action;
  if (group == 'A')
    spec = kindOfLetter(letter, kind) ? fieldSpec(kind) : nullptr;
  else
    spec = detail::commandSpec(group, letter);
  if (!spec) return unknown;
  for (uint8_t f = 0;; ++f) {
    const char type = static_cast<char>(flashByte(spec + f));
    p = skipBlanks(p, limit);
    const bool more = p < limit && !detail::endsText(p, limit);  // !atEnd(), as -Os keeps this loop tighter
    const uint16_t col = static_cast<uint16_t>(p - s + 1);
    const uint8_t field = static_cast<uint8_t>(f + 1);
    if (!type) {
      if (more) return CommandResult{Refusal::ExtraField, field, col};
      break;
    }
    if (!more) return CommandResult{Refusal::MissingField, field, col};
    const bool negative = *p == '-';
    p += negative;
    const char* const digits = p;
    uint16_t v = 0;
    bool big = false;  // beyond 65535
    for (; p < limit; ++p) {
      const uint8_t d = static_cast<uint8_t>(*p - '0');
      if (d > 9) {
        if (!detail::endsWord(p, limit)) return CommandResult{Refusal::NotANumber, field, col};
        break;
      }
      if (v >= 6553 && (v > 6553 || d > 5))
        big = true;
      else
        v = static_cast<uint16_t>(v * 10 + d);
    }
    if (p == digits) return CommandResult{Refusal::NotANumber, field, col};
    const uint16_t max = type == 'b'   ? 1
                         : type == 'c' ? 255
                         : type == 'u' ? 65535
                         : type == 's' ? (negative ? 32768 : 32767)
                                       : IdTraits<Id>::kMax;
    if (big || v > max || (negative && v && type != 's') || (type == 'i' && v == 0))
      return CommandResult{Refusal::OutOfRange, field, col};
    pc.v[f] = negative ? static_cast<uint16_t>(-v) : v;
    pc.col[f] = col;
    pc.n = field;
  }
  pc.group = group;
  pc.letter = letter;
  pc.kind = kind;
  return CommandResult();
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

// Carries out a parsed command on a target (Planner or ImagePlanner).
template <class Target>
CommandResult executeCommand(Target& t, const ParsedCommand& pc, const Output* out) {
  using Id = typename Target::IdType;
  switch (pc.group) {
    case 0: return CommandResult();
    case 'A': {
      if (t.readOnly()) return detail::refusal(pc, Refusal::ReadOnly, 0);
      const Refusal r = t.addFields(pc.kind, pc.v, pc.n);
      return r == Refusal::None ? CommandResult() : detail::refusal(pc, r, r == Refusal::DuplicateId ? 1 : 0);
    }
    case 'R':
      if (t.readOnly()) return detail::refusal(pc, Refusal::ReadOnly, 0);
      if (pc.letter == 'C') {
        t.clear();
        return CommandResult();
      } else {
        Counts<Id> cap;
        for (uint8_t i = 0; i < kKinds; ++i) cap.n[detail::listedKind(i)] = static_cast<Id>(pc.v[i]);
        const Refusal r = t.reserve(cap);
        return r == Refusal::None ? CommandResult() : detail::refusal(pc, r, 0);
      }
    case 'M': {
      Kind kind = Kind::Action;
      Id index = 0;
      uint8_t flags = 0;
      const uint8_t first = pc.letter == 'N' ? 1 : 0;
      for (uint8_t i = 0; i < kEvents; ++i)
        if (pc.v[first + i]) flags = static_cast<uint8_t>(flags | (1u << i));
      if (pc.letter == 'N' && !t.find(static_cast<Id>(pc.v[0]), kind, index))
        return detail::refusal(pc, Refusal::NotFound, 1);
#if INSTINCT_MONITOR
      if (pc.letter == 'N')
        t.setMonitorFlags(kind, index, flags);
      else
        t.setGlobalMonitorFlags(flags);
#endif
      return CommandResult();
    }
    default: return detail::replyCommand(t, pc, out);
  }
}

// Parses and carries out one command line.
template <class Target>
CommandResult runCommand(Target& t, const char* line, size_t len, const Output* out = nullptr) {
  ParsedCommand pc;
  const CommandResult r = parseCommand<typename Target::IdType>(line, len, pc);
  if (!r.ok()) return r;
  return executeCommand(t, pc, out);
}

}  // namespace instinct
