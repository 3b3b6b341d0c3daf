// The robot firmware (../avr/robot.cpp) in simavr, in-process, its USART0
// bridged to the host's link client (instinct/host/link.h): no hardware, no
// pty. The bytes go both ways at the baud rate the firmware set (simavr's
// UART keeps baud timing), and time is the simulated AVR's, which runs as
// fast as the host can unless it is told to keep to the wall clock.
#pragma once
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "instinct/host/link.h"

struct avr_t;

namespace instinct::avrbench {

class SimRobot : public host::LinkTransport {
 public:
  // The part `mcu` running `elf` at 16 MHz; null with the reason on failure.
  static std::unique_ptr<SimRobot> start(const std::string& mcu, const std::string& elf, std::string& error);
  ~SimRobot() override;

  bool write(const std::string& bytes) override;
  bool read(std::vector<uint8_t>& in, double seconds) override;
  double now() const override;
  std::string describe() const override;

  // Keep the simulation to the wall clock (for a person watching).
  void setRealTime(bool on);
  uint64_t cycles() const;
  std::string error() const { return error_; }  // why the AVR stopped, if it did

  // Called by simavr: a byte the firmware sent.
  void fromAvr(uint8_t b) { out_.push_back(b); }

  // CPU cycles the firmware spent per plan cycle, from its GPIOR1 marks:
  // in runPlan, and in the whole cycle (events packed, frame queued).
  struct Timing {
    uint64_t cycles = 0, planSum = 0, planMax = 0, wholeSum = 0, wholeMax = 0;
  };
  const Timing& timing() const { return timing_; }
  void mark(uint8_t m, uint64_t at);

 private:
  SimRobot() = default;
  avr_t* avr_ = nullptr;
  void* in_ = nullptr;  // avr_irq_t* of USART0's input
  std::string mcu_, error_;
  std::deque<uint8_t> toAvr_;
  std::vector<uint8_t> out_;
  uint64_t nextFeed_ = 0;
  bool realTime_ = false;
  double wallStart_ = 0;
  uint64_t cycleStart_ = 0;
  Timing timing_;
  uint64_t planAt_ = 0, wholeAt_ = 0;
  uint32_t cyclesPerByte() const;
  bool step();
};

// The robot firmware ELF for a part and ID width in a firmware build folder.
std::string robotElf(const std::string& dir, const std::string& mcu, int ids);

}  // namespace instinct::avrbench
