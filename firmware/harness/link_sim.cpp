#include "link_sim.h"

#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_io.h>
#include <sim_irq.h>

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdlib>
#include <cstdio>
#include <thread>

#include "../avr/fw/protocol.h"
#include "sim_part.h"

namespace instinct::avrbench {

namespace {

constexpr uint32_t kFrequency = 16000000;

void onByte(avr_irq_t*, uint32_t value, void* param) {
  static_cast<SimRobot*>(param)->fromAvr(static_cast<uint8_t>(value & 0xFF));
}

void onMark(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
  avr->data[addr] = v;
  static_cast<SimRobot*>(param)->mark(v, avr->cycle);
}

// Sleeping costs nothing here: simavr jumps to the next timer event instead
// of waiting in real time (its raw mode calls usleep).
void noSleep(avr_t*, avr_cycle_count_t) {}

// simavr's own messages: errors to stderr, its chatter nowhere.
void quiet(avr_t*, const int level, const char* format, va_list ap) {
  if (level > LOG_ERROR) return;
  std::fputs("simavr: ", stderr);
  std::vfprintf(stderr, format, ap);
}

double wallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

std::string robotElf(const std::string& dir, const std::string& mcu, int ids) {
  return dir + "/robot-id" + std::to_string(ids) + "-" + mcu + ".elf";
}

std::unique_ptr<SimRobot> SimRobot::start(const std::string& mcu, const std::string& elf, std::string& error) {
  std::unique_ptr<SimRobot> r(new SimRobot());
  r->mcu_ = mcu;
  avr_global_logger_set(quiet);
  r->avr_ = makePart(mcu, elf, kFrequency, error);
  if (!r->avr_) return nullptr;
  Usart u;
  if (!quietUsart(r->avr_, u)) {
    error = "no USART0 on " + mcu;
    return nullptr;
  }
  r->in_ = u.in;
  r->avr_->sleep = noSleep;
  avr_irq_register_notify(u.out, onByte, r.get());
  avr_register_io_write(r->avr_, fwproto::kGpior1, onMark, r.get());
  return r;
}

SimRobot::~SimRobot() {
  if (!avr_) return;
  avr_terminate(avr_);
  std::free(avr_);  // avr_terminate frees what the part holds, not the part (simavr 1.6)
}

uint32_t SimRobot::cyclesPerByte() const {
  // UBRR0 and U2X0 as the firmware set them (the same addresses on both parts).
  const uint32_t ubrr = avr_->data[0xC4] | (avr_->data[0xC5] & 0x0F) << 8;
  const bool u2x = avr_->data[0xC0] & 0x02;
  return 10u * (u2x ? 8u : 16u) * (ubrr + 1u) + 1u;  // a hair slower than the UART drains
}

bool SimRobot::step() {
  if (!error_.empty()) return false;
  const int state = avr_run(avr_);
  if (state == cpu_Done || state == cpu_Crashed) {
    error_ = state == cpu_Crashed ? "the robot firmware crashed" : "the robot firmware stopped";
    return false;
  }
  // One byte a byte-time, as a real line delivers them, once the firmware
  // listens (RXEN0 in UCSR0B: before, simavr's UART drops what comes).
  if (!toAvr_.empty() && avr_->cycle >= nextFeed_ && (avr_->data[0xC1] & 0x10)) {
    avr_raise_irq(static_cast<avr_irq_t*>(in_), toAvr_.front());
    toAvr_.pop_front();
    nextFeed_ = avr_->cycle + cyclesPerByte();
  }
  return true;
}

bool SimRobot::write(const std::string& bytes) {
  toAvr_.insert(toAvr_.end(), bytes.begin(), bytes.end());
  return error_.empty();
}

bool SimRobot::read(std::vector<uint8_t>& in, double seconds) {
  // At least one instruction, so that a caller waiting out a fraction of a
  // cycle sees time pass.
  const uint64_t end = avr_->cycle + std::max<uint64_t>(1, static_cast<uint64_t>(seconds * kFrequency));
  while (avr_->cycle < end) {
    if (!step()) return false;
    if (realTime_) {
      const double ahead = static_cast<double>(avr_->cycle - cycleStart_) / kFrequency - (wallSeconds() - wallStart_);
      if (ahead > 0.01) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
    }
    // Back to the client at the end of each frame.
    if (!out_.empty() && out_.back() == 0) break;
  }
  in.insert(in.end(), out_.begin(), out_.end());
  out_.clear();
  return true;
}

double SimRobot::now() const { return static_cast<double>(avr_->cycle) / kFrequency; }

std::string SimRobot::describe() const { return "the simulated " + mcu_; }

void SimRobot::setRealTime(bool on) {
  realTime_ = on;
  wallStart_ = wallSeconds();
  cycleStart_ = avr_->cycle;
}

uint64_t SimRobot::cycles() const { return avr_->cycle; }

void SimRobot::mark(uint8_t m, uint64_t at) {
  switch (m) {
    case fwproto::kMarkPlan: planAt_ = at; break;
    case fwproto::kMarkPlanEnd:
      timing_.planSum += at - planAt_;
      timing_.planMax = std::max(timing_.planMax, at - planAt_);
      break;
    case fwproto::kMarkLoad: wholeAt_ = at; break;
    case fwproto::kMarkLoadEnd:
      ++timing_.cycles;
      timing_.wholeSum += at - wholeAt_;
      timing_.wholeMax = std::max(timing_.wholeMax, at - wholeAt_);
      break;
    default: break;
  }
}

}  // namespace instinct::avrbench
