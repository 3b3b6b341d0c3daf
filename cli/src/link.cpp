#include "instinct/host/link.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <map>
#include <set>
#include <sstream>

#include "fw/link.h"
#include "fw/protocol.h"
#include "instinct/commands.h"
#include "instinct/host/plan_file.h"
#include "instinct/host/trace.h"

namespace instinct::host {

// --- the serial port ------------------------------------------------------------------

namespace {

speed_t speedOf(uint32_t baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 2000000: return B2000000;
    default: return 0;
  }
}

class SerialTransport : public LinkTransport {
 public:
  SerialTransport(int fd, std::string device) : fd_(fd), device_(std::move(device)) {}
  ~SerialTransport() override { close(fd_); }
  bool write(const std::string& bytes) override {
    size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
      if (n < 0) return false;
      done += static_cast<size_t>(n);
    }
    return true;
  }
  bool read(std::vector<uint8_t>& in, double seconds) override {
    pollfd p{fd_, POLLIN, 0};
    const int r = poll(&p, 1, static_cast<int>(seconds * 1000));
    if (r < 0) return false;
    if (r == 0) return true;
    uint8_t buf[512];
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n <= 0) return false;
    in.insert(in.end(), buf, buf + n);
    return true;
  }
  double now() const override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  std::string describe() const override { return device_; }

 private:
  int fd_;
  std::string device_;
};

}  // namespace

std::unique_ptr<LinkTransport> openSerial(const std::string& device, uint32_t baud, std::string& error) {
  const speed_t speed = speedOf(baud);
  if (!speed) {
    error = "baud rate " + std::to_string(baud) + " is not one termios offers";
    return nullptr;
  }
  const int fd = open(device.c_str(), O_RDWR | O_NOCTTY);
  if (fd < 0) {
    error = "cannot open " + device + ": " + std::strerror(errno);
    return nullptr;
  }
  termios t{};
  if (tcgetattr(fd, &t) != 0) {
    error = device + " is not a serial line: " + std::strerror(errno);
    close(fd);
    return nullptr;
  }
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  cfsetispeed(&t, speed);
  cfsetospeed(&t, speed);
  if (tcsetattr(fd, TCSANOW, &t) != 0) {
    error = "cannot set " + device + " to " + std::to_string(baud) + " baud: " + std::strerror(errno);
    close(fd);
    return nullptr;
  }
  tcflush(fd, TCIOFLUSH);
  return std::make_unique<SerialTransport>(fd, device);
}

// --- frames -----------------------------------------------------------------------------

namespace {
uint16_t le16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | p[1] << 8); }
uint32_t le32(const uint8_t* p) { return le16(p) | static_cast<uint32_t>(le16(p + 2)) << 16; }
}  // namespace

void LinkClient::take(const std::vector<uint8_t>& bytes) {
  n_.bytes += bytes.size();
  for (uint8_t b : bytes) {
    if (b != 0) {
      raw_.push_back(b);
      continue;
    }
    frame_.resize(raw_.size());
    const int n = raw_.empty() ? -1 : fwlink::decodeFrame(raw_.data(), raw_.size(), frame_.data());
    if (n < 2)
      ++n_.badFrames;
    else
      frame(frame_.data(), static_cast<size_t>(n), raw_.size() + 1);
    raw_.clear();
  }
}

void LinkClient::frame(const uint8_t* p, size_t n, size_t lineBytes) {
  ++n_.frames;
  const uint8_t seq = p[1];
  if (haveSeq_ && seq != static_cast<uint8_t>(seq_ + 1)) n_.lostFrames += static_cast<uint8_t>(seq - seq_ - 1);
  haveSeq_ = true;
  seq_ = seq;
  switch (p[0]) {
    case fwlink::kSync:
      if (n < 20) break;
      cycle_ = le32(p + 2);
      time16_ = le32(p + 6) >> fwlink::kCycleTimeShift;
      n_.firmwareDropped = le32(p + 10);
      n_.firmwareLost = le32(p + 14);
      synced_ = true;
      break;
    case fwlink::kCycle:
    case fwlink::kCycleDropped: {
      if (n < fwlink::kCycleHeader) {
        ++n_.badFrames;
        break;
      }
      LinkCycle c;
      // Unwrapped from the last cycle seen: each frame is within 32,768
      // cycles and 2 s of the one before (the firmware sends a sync otherwise).
      const uint16_t c16 = le16(p + 2), t16 = le16(p + 4);
      c.cycle = cycle_ + static_cast<uint16_t>(c16 - static_cast<uint16_t>(cycle_));
      time16_ += static_cast<uint16_t>(t16 - static_cast<uint16_t>(time16_));
      cycle_ = c.cycle;
      c.time = static_cast<double>(time16_ << fwlink::kCycleTimeShift) * fwlink::kTickNs * 1e-9;
      c.result = p[6];
      c.lineBytes = lineBytes;
      const uint8_t* q = p + fwlink::kCycleHeader;
      const uint8_t* end = p + n;
      if (p[0] == fwlink::kCycleDropped) {
        uint32_t k = 0;
        c.dropped = true;
        if (fwlink::getVarint(q, end, k)) c.droppedEvents = k;
        n_.droppedEvents += k;
        ++n_.droppedCycles;
      }
      // The decoder's copy of the encoder's open elements (fw/link.h).
      uint32_t open[fwlink::kOpenMax];
      uint8_t openCount = 0;
      while (q < end) {
        uint32_t x = 0, v = 0;
        if (!fwlink::getVarint(q, end, x)) {
          ++n_.badFrames;
          return;
        }
        LinkEvent e;
        if ((x & 1) == 0) {
          e.event = Event::Executed;
          e.id = x >> 1;
          if (openCount < fwlink::kOpenMax) open[openCount++] = e.id;
        } else if ((x & 3) == 1) {
          e.event = Event::Sense;
          e.id = x >> 2;
          if (!fwlink::getVarint(q, end, v)) {
            ++n_.badFrames;
            return;
          }
          e.value = fwlink::unzigzag(v);
        } else if ((x & 7) == 7) {
          e.event = static_cast<Event>(((x >> 3) & 3) + 1);
          e.id = x >> 5;
        } else {
          // A run: the innermost open elements, each with the same result.
          e.event = static_cast<Event>(((x >> 3) & 3) + 1);
          const uint32_t n = (x >> 5) + 1;
          if (n > openCount) {
            ++n_.badFrames;
            return;
          }
          for (uint32_t i = 1; i < n; ++i) {
            e.id = open[--openCount];
            c.events.push_back(e);
          }
          e.id = open[--openCount];
        }
        c.events.push_back(e);
      }
      ++n_.cycles;
      n_.events += c.events.size();
      if (!synced_) break;  // numbers not known yet
      if (onCycle) onCycle(c);
      break;
    }
    case fwlink::kReply:
      if (n < 3) break;
      replies_.push_back({p[2] == fwlink::kReplyOk, false, std::string(p + 3, p + n)});
      break;
    case fwlink::kNotice: {
      const std::string text(p + 2, p + n);
      notices_.push_back(text);
      if (onNotice) onNotice(text);
      break;
    }
    default: ++n_.badFrames; break;
  }
}

bool LinkClient::pump(double seconds) {
  const double end = t_.now() + seconds;
  std::vector<uint8_t> in;
  do {
    in.clear();
    if (!t_.read(in, std::max(0.0, end - t_.now()))) return false;
    take(in);
  } while (t_.now() < end);
  return true;
}

LinkReply LinkClient::command(const std::string& line, double timeout) {
  replies_.clear();
  if (!t_.write(line + "\n")) return {false, true, "the link is gone"};
  const double end = t_.now() + timeout;
  std::vector<uint8_t> in;
  while (replies_.empty()) {
    const double left = end - t_.now();
    if (left <= 0) return {false, true, "no reply to '" + line + "' from " + t_.describe()};
    in.clear();
    if (!t_.read(in, std::min(left, 0.05))) return {false, true, "the link is gone"};
    take(in);
  }
  LinkReply r = replies_.front();
  replies_.erase(replies_.begin());
  return r;
}

bool LinkClient::waitNotice(const std::string& prefix, double timeout, std::string* text) {
  const double end = t_.now() + timeout;
  std::vector<uint8_t> in;
  for (;;) {
    for (size_t i = 0; i < notices_.size(); ++i)
      if (notices_[i].compare(0, prefix.size(), prefix) == 0) {
        if (text) *text = notices_[i];
        notices_.erase(notices_.begin(), notices_.begin() + static_cast<long>(i) + 1);
        return true;
      }
    notices_.clear();
    const double left = end - t_.now();
    if (left <= 0) return false;
    in.clear();
    if (!t_.read(in, std::min(left, 0.05))) return false;
    take(in);
  }
}

// --- messages -----------------------------------------------------------------------------

const char* refusalName(int r) {
  static const char* const kNames[] = {"none",         "unknown command", "missing field", "extra field",
                                       "not a number", "out of range",    "duplicate ID",  "no room",
                                       "not found",    "read only"};
  return r >= 0 && r < static_cast<int>(sizeof kNames / sizeof kNames[0]) ? kNames[r] : "refused";
}

std::string firmwareProblem(int code, int kind, uint32_t id, uint32_t field, uint32_t ref, int maxDepth) {
  static const char* const kKinds[] = {"Action", "ActionPattern", "Competence", "CompetenceElement",
                                       "ActionPatternElement", "Drive"};
  static const char* const kCodes[] = {"no drive", "missing child", "wrong child kind", "missing parent",
                                       "wrong parent kind", "empty competence", "empty pattern", "cycle",
                                       "bad image", "too deep"};
  std::ostringstream m;
  const bool known = code >= 0 && code < static_cast<int>(sizeof kCodes / sizeof kCodes[0]);
  m << (known ? kCodes[code] : "problem " + std::to_string(code));
  if (kind >= 0 && kind < 6 && id) m << ", " << kKinds[kind] << " " << id;
  if (field) m << " field " << field;
  if (code == static_cast<int>(ProblemCode::TooDeep))
    m << ": it nests " << ref << " competence/pattern levels, more than this build's " << maxDepth
      << " (INSTINCT_MAX_DEPTH, set by the part's RAM: the path is on the stack)";
  else if (ref)
    m << " (" << ref << ")";
  return m.str();
}

std::string explainRefusal(const std::string& text, const std::string& line) {
  std::istringstream in(text);
  std::string word;
  in >> word;
  std::ostringstream m;
  if (word == "refused") {
    int refusal = 0, field = 0, column = 0;
    in >> refusal >> field >> column;
    m << refusalName(refusal);
    if (field) m << " (field " << field << ", column " << column << ")";
    std::string slot;
    size_t bytes = 0;
    if (in >> slot >> bytes) m << ": a plan slot holds " << bytes << " bytes";
    if (!line.empty()) m << ": " << line;
    return m.str();
  }
  if (text.compare(0, 15, "not well formed") == 0) {
    m << "not well formed";
    std::string p;
    const char* sep = ": ";
    while (in >> p) {
      if (p != "p") continue;
      int code = 0, kind = 0;
      uint32_t id = 0, field = 0, ref = 0;
      in >> code >> kind >> id >> field >> ref;
      m << sep << firmwareProblem(code, kind, id, field, ref, 0);
      sep = "; ";
    }
    return m.str();
  }
  return text + (line.empty() ? "" : ": " + line);
}

// --- upload ----------------------------------------------------------------------------------

std::vector<std::string> planCommandLines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const size_t comment = line.find("//");
    if (comment != std::string::npos) line.erase(comment);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (w.empty()) continue;
    const std::string& first = w[0] == "PLAN" && w.size() > 1 ? w[1] : w[0];
    if (first == "PELEM" || first == "RACTION" || first == "RSENSE") continue;
    std::string joined;
    for (const std::string& x : w) joined += (joined.empty() ? "" : " ") + x;
    out.push_back(joined);
  }
  return out;
}

namespace {

template <class Id>
bool sameElement(const std::string& line, const ElementDesc& e, std::string& why) {
  ParsedCommand pc;
  const CommandResult r = parseCommand<Id>(line.c_str(), line.size(), pc);
  if (!r.ok() || pc.group != 'A') {
    why = "the robot's D N reply is no element: " + line;
    return false;
  }
  if (pc.kind != e.kind || pc.n != e.fields.size()) {
    why = "it reads back as another kind of element: " + line;
    return false;
  }
  for (size_t i = 0; i < e.fields.size(); ++i)
    if (pc.v[i] != static_cast<uint16_t>(e.fields[i])) {
      why = std::string("its ") + fieldName(e.kind, i) + " reads back as " + std::to_string(pc.v[i]) + ", not " +
            std::to_string(e.fields[i]) + ": " + line;
      return false;
    }
  return true;
}

template <class Id>
UploadResult uploadWith(LinkClient& c, const std::string& text, const std::string& file, bool lenient) {
  UploadResult u;
  Diagnostics diags;
  HostPlanner<Id> hp;
  if (!hp.loadText(text, file, lenient, diags)) {
    u.error = file + ": the plan does not load on the host";
    for (const Diagnostic& d : diags) u.error += "\n" + d.str();
    return u;
  }
  const std::vector<std::string> lines = planCommandLines(text);
  for (const std::string& l : lines)
    if (l.size() > fwproto::kLineMax) {
      u.error = "a plan line is longer than the robot takes (" + std::to_string(fwproto::kLineMax) + "): " + l;
      return u;
    }
  auto fail = [&](const std::string& why) {
    u.error = why;
    c.command("!abort");
    return u;
  };
  LinkReply r = c.command("!upload");
  if (!r.ok) return fail("the robot refused the upload: " + r.text);
  for (const std::string& l : lines) {
    r = c.command(l);
    if (!r.ok && lenient) {
      u.skipped.push_back(explainRefusal(r.text, l));
      continue;
    }
    if (!r.ok) return fail("plan line refused by the robot: " + explainRefusal(r.text, l));
    ++u.lines;
  }
  for (const ElementDesc& e : hp.desc().elements) {
    r = c.command("D N " + std::to_string(e.id()));
    std::string why;
    if (!r.ok) return fail(std::string(kindName(e.kind)) + " " + std::to_string(e.id()) +
                           " does not read back: " + explainRefusal(r.text, ""));
    if (!sameElement<Id>(r.text, e, why))
      return fail(std::string(kindName(e.kind)) + " " + std::to_string(e.id()) + " is not what was sent: " + why);
    ++u.elements;
  }
  r = c.command("!commit");
  if (!r.ok) return fail("the robot refused the plan: " + explainRefusal(r.text, ""));
  std::istringstream in(r.text);
  std::string w1, w2;
  in >> w1 >> w2 >> u.fromCycle;
  u.ok = true;
  return u;
}

}  // namespace

UploadResult upload(LinkClient& c, const std::string& text, const std::string& file, int ids, bool lenient) {
  return ids == 16 ? uploadWith<uint16_t>(c, text, file, lenient) : uploadWith<uint8_t>(c, text, file, lenient);
}

// --- scenarios ---------------------------------------------------------------------------------

bool sendWorld(LinkClient& c, const std::vector<const Scenario*>& scenarios, std::string& error) {
  std::set<uint32_t> senses, actions;
  for (const Scenario* s : scenarios)
    for (const Directive& d : s->directives) {
      if (d.type == Directive::Sense) senses.insert(d.a);
      if (d.type == Directive::Action) actions.insert(d.a);
    }
  auto send = [&](const std::string& line) {
    const LinkReply r = c.command(line);
    if (!r.ok) error = "'" + line + "': " + r.text;
    return r.ok;
  };
  if (!send("!world " + std::to_string(senses.size()) + " " + std::to_string(actions.size()))) return false;
  for (uint32_t id : senses)
    if (!send("!ws " + std::to_string(id))) return false;
  for (uint32_t id : actions)
    if (!send("!wa " + std::to_string(id))) return false;
  return true;
}

bool playScenario(LinkClient& c, const Scenario& s, std::string& error, double cycleTimeout) {
  auto send = [&](const std::string& line) {
    const LinkReply r = c.command(line);
    if (!r.ok) error = "'" + line + "': " + r.text;
    return r.ok;
  };
  for (const Directive& d : s.directives) {
    switch (d.type) {
      case Directive::Sense:
        if (!send("!s " + std::to_string(d.a) + " " + std::to_string(d.b))) return false;
        break;
      case Directive::Action:
        if (!send("!a " + std::to_string(d.a) + " " + std::to_string(d.b))) return false;
        break;
      case Directive::Timers:
        if (!send("!tick " + std::to_string(d.a))) return false;
        break;
      case Directive::Cycle:
        if (!d.a) break;
        if (!send("!step " + std::to_string(d.a))) return false;
        if (!c.waitNotice("stopped", cycleTimeout + d.a * 0.1)) {
          error = "the robot did not finish " + std::to_string(d.a) + " cycles";
          return false;
        }
        break;
    }
  }
  return true;
}

std::vector<std::string> traceLines(const LinkCycle& c, uint64_t first) {
  std::vector<std::string> out;
  out.push_back("cycle " + std::to_string(c.cycle - first + 1));
  for (const LinkEvent& e : c.events)
    out.push_back(e.event == Event::Sense
                      ? "event sense " + std::to_string(e.id) + " " + std::to_string(e.value)
                      : std::string("event ") + eventName(e.event) + " " + std::to_string(e.id));
  out.push_back(std::string("result ") + statusLetter(c.result));
  return out;
}

}  // namespace instinct::host
