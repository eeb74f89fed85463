// firmware/app — the firmware's own CAN log: every frame sent and received on every bus,
// written in can-utils' `candump -L` format so it can be replayed (canplayer) and read with
// the standard tools; `wbc-canlog` decodes it back to joint commands and replies.
//
// Room: deployment binary. LoggingCanIface::send/receive are on the tick path: they only
// push a fixed-size record into a lock-free SPSC ring (no heap, no system call, no lock);
// the logger thread formats the lines. A full ring drops the record and counts it.
//
// Line format (candump -L): "(SECONDS.MICROS) IFNAME ID#DATA", ID 3 hex digits for a
// standard id, 8 for an extended one (with CAN_EFF_FLAG), 8 for an error frame (the
// kernel's can_id with CAN_ERR_FLAG); "ID#R" for RTR; FD frames "ID##F" + data (F the FD
// flags nibble). Time is CLOCK_REALTIME as candump prints it (the Hal's monotonic stamp
// moved by the realtime - monotonic offset sampled at start-up).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "app/spsc_ring.hpp"
#include "hal/can/can_iface.hpp"

namespace wbc::app {

struct CanLogRecord {
  double stamp = 0;      ///< CLOCK_MONOTONIC [s]
  std::uint8_t bus = 0;  ///< bus index
  std::uint8_t dir = 0;  ///< 0 received, 1 sent
  hal::can::CanFrame frame{};
};

using CanLogRing = SpscRing<CanLogRecord, 1u << 16>;

/// A CanIface that forwards to `inner` and logs every frame that went through.
class LoggingCanIface final : public hal::can::CanIface {
 public:
  using ClockFn = double (*)();
  LoggingCanIface(hal::can::CanIface& inner, CanLogRing& ring, int bus, ClockFn clock)
      : inner_(inner), ring_(ring), bus_(static_cast<std::uint8_t>(bus)), clock_(clock) {}
  hal::can::CanResult send(const hal::can::CanFrame& f) override;
  hal::can::CanResult receive(hal::can::CanFrame& out) override;
  const hal::can::BusStats& stats() const override { return inner_.stats(); }
  void countTimeout() override { inner_.countTimeout(); }
  const char* name() const override { return inner_.name(); }
  hal::can::CanResult recover() override { return inner_.recover(); }

 private:
  hal::can::CanIface& inner_;
  CanLogRing& ring_;
  std::uint8_t bus_;
  ClockFn clock_;
};

/// Formats one record as a candump -L line (with '\n') into `buf`; returns its length.
int formatCandumpLine(const CanLogRecord& r, double realtime_offset, const char* ifname, char* buf,
                      int size);

/// One parsed candump -L line.
struct CandumpLine {
  double time = 0;     ///< [s]
  std::string ifname;  ///< interface
  hal::can::CanFrame frame{};
};

/// Parses one candump -L line (without the newline). false + `error` on malformed input.
bool parseCandumpLine(const std::string& line, CandumpLine& out, std::string& error);

}  // namespace wbc::app
