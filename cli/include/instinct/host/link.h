// The host end of the robot link (firmware/avr/robot.cpp, wire format in
// firmware/avr/fw/link.h): a byte transport (a serial port here, simavr in
// firmware/harness/link_sim.h), the frame decoder, and a client that sends
// command lines, waits for their replies and hands on the plan cycles and
// monitor events that stream in meanwhile.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "instinct/host/plan_desc.h"
#include "instinct/host/scenario.h"
#include "instinct/types.h"

namespace instinct::host {

// Bytes to and from the robot. Time is the transport's: the wall clock for
// a serial port, the simulated AVR's clock under simavr.
class LinkTransport {
 public:
  virtual ~LinkTransport() = default;
  virtual bool write(const std::string& bytes) = 0;
  // Appends what arrives to `in`, for at most `seconds` of the transport's
  // time (returning early once something came); false when the link is gone.
  virtual bool read(std::vector<uint8_t>& in, double seconds) = 0;
  virtual double now() const = 0;  // seconds
  virtual std::string describe() const = 0;
};

// A serial device (termios, 8N1, raw); null with the reason when it cannot
// be opened or set to that baud rate.
std::unique_ptr<LinkTransport> openSerial(const std::string& device, uint32_t baud, std::string& error);

// One monitor event as it came over the link.
struct LinkEvent {
  Event event = Event::Executed;
  uint32_t id = 0;  // the element's ID, the senseID for a sense event
  int32_t value = 0;  // sense events only
};

// One plan cycle's frame, with its cycle number and time unwrapped.
struct LinkCycle {
  uint64_t cycle = 0;
  double time = 0;  // seconds since the robot's boot
  Status result = FAIL;
  bool dropped = false;          // its events were dropped ('D' frame)
  uint32_t droppedEvents = 0;    // how many
  std::vector<LinkEvent> events;  // empty when dropped
  size_t lineBytes = 0;          // what the frame took on the line
};

struct LinkCounters {
  uint64_t frames = 0, badFrames = 0, lostFrames = 0;  // lost: sequence gaps
  uint64_t cycles = 0, events = 0, droppedEvents = 0, droppedCycles = 0;
  uint64_t bytes = 0;  // received
  uint32_t firmwareDropped = 0, firmwareLost = 0;  // as the last sync frame said
};

struct LinkReply {
  bool ok = false;
  bool timedOut = false;
  std::string text;
};

class LinkClient {
 public:
  explicit LinkClient(LinkTransport& t) : t_(t) {}

  // Sends one line and waits for its reply (cycles and notices that come
  // first go to the handlers).
  LinkReply command(const std::string& line, double timeout = 5.0);
  // Reads for up to `seconds` (transport time), handing on what comes.
  bool pump(double seconds);
  // Pumps until a notice starting with `prefix` arrives; false on timeout.
  bool waitNotice(const std::string& prefix, double timeout, std::string* text = nullptr);

  std::function<void(const LinkCycle&)> onCycle;
  std::function<void(const std::string&)> onNotice;
  const LinkCounters& counters() const { return n_; }
  LinkTransport& transport() { return t_; }

 private:
  LinkTransport& t_;
  std::vector<uint8_t> raw_, frame_;
  LinkCounters n_;
  bool haveSeq_ = false, synced_ = false;
  uint8_t seq_ = 0;
  uint64_t cycle_ = 0, time16_ = 0;  // the last cycle and time (64 us units) seen
  std::vector<LinkReply> replies_;
  std::vector<std::string> notices_;
  void take(const std::vector<uint8_t>& bytes);
  void frame(const uint8_t* p, size_t n, size_t lineBytes);
};

// The messages of the robot and bench firmwares, in words: a SPEC §12
// problem (code, kind, id, field, ref, as `Problem` has them) and a command
// refusal (the Refusal's number).
std::string firmwareProblem(int code, int kind, uint32_t id, uint32_t field, uint32_t ref, int maxDepth);
const char* refusalName(int refusal);
// A robot's reply to a refused line or commit, in words.
std::string explainRefusal(const std::string& replyText, const std::string& line);

// The command lines of a plan file as a robot receives them: `//` comments
// cut, blank lines and names lines (PELEM, RACTION, RSENSE: ignored by the
// planner) dropped, runs of spaces and tabs made one space.
std::vector<std::string> planCommandLines(const std::string& text);

// Uploads a plan's text (.inst or, read with readPlanFile, .dia): !upload,
// every command line, each element read back with `D N` and compared field
// by field, then !commit. False, with the reason, at the first thing wrong;
// the robot's old plan is then still the one running. Lenient: lines the
// robot refuses are skipped (listed), as the 2016 robot did.
struct UploadResult {
  bool ok = false;
  std::string error;
  std::vector<std::string> skipped;
  size_t lines = 0, elements = 0;
  uint64_t fromCycle = 0;
};
UploadResult upload(LinkClient& c, const std::string& planText, const std::string& file, int ids,
                    bool lenient = false);

// Sets the scenario board's world up for these scenarios (every sense and
// action ID they name: !world, !ws, !wa), which the firmware takes only
// before its first upload. False with the reason.
bool sendWorld(LinkClient& c, const std::vector<const Scenario*>& scenarios, std::string& error);
// Plays a scenario over the link on the scenario board, whose world
// sendWorld set up: each directive (!s, !a, !tick, !step K, waiting for the
// K cycles); the cycles go to the client's onCycle. False with the reason.
bool playScenario(LinkClient& c, const Scenario& s, std::string& error, double cycleTimeout = 30.0);

// The lines of `instinct run --events` that the link carries: `cycle N`,
// `event ...` and `result X`, numbered from first (the first cycle run on
// the link is cycle 1 of the trace).
std::vector<std::string> traceLines(const LinkCycle& c, uint64_t first);

}  // namespace instinct::host
