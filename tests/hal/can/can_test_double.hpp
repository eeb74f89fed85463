// tests/hal/can — an in-memory CAN bus with MIT drivers behind it (test double).
//
// Test-only (std library allowed). The drivers are written from the protocol description
// (hal/can/mit_codec.hpp), using only the codec's driver-side functions: a driver replies
// to every 8-byte frame addressed to it (command or special frame) with its state, as the
// reference firmware does, unless a fault knob says otherwise.
#pragma once

#include <deque>
#include <map>
#include <vector>

#include "hal/can/can_iface.hpp"
#include "hal/can/mit_codec.hpp"

namespace wbc::hal::can::test {

struct FakeDriver {
  MitRanges ranges{};
  double p = 0, v = 0, t = 0;  ///< state reported [rad, rad/s, N m]
  bool motor_mode = false;
  bool silent = false;                       ///< never replies
  int drop_next = 0;                         ///< drop this many replies
  int bad_length_next = 0;                   ///< reply with 5 bytes this many times
  int wrong_id_next = 0;                     ///< reply with data[0] = 0x55 this many times
  std::vector<CanFrame> received;            ///< every frame the driver got
  std::vector<MotorCommand> commands;        ///< decoded commands (not special frames)
  std::vector<MitCodec::DriverFrame> kinds;  ///< kind of each received frame
};

class MemBus final : public CanIface {
 public:
  explicit MemBus(const char* name, std::uint32_t reply_id = 0)
      : name_(name), reply_id_(reply_id) {}
  FakeDriver& driver(std::uint8_t id) { return drivers_[id]; }
  void push(const CanFrame& f) { rx_.push_back(f); }
  void setBusOff(bool b) {
    if (b && !stats_.bus_off) ++stats_.bus_off_events;
    stats_.bus_off = b;
  }
  std::vector<CanFrame> sent;  ///< every frame sent, in order

  CanResult send(const CanFrame& f) override {
    if (stats_.bus_off) return CanResult::kBusOff;
    sent.push_back(f);
    ++stats_.tx_frames;
    auto it = drivers_.find(static_cast<std::uint8_t>(f.id));
    if (it == drivers_.end()) return CanResult::kOk;
    FakeDriver& d = it->second;
    const MitCodec codec(d.ranges, reply_id_);
    MotorCommand c;
    const auto kind = codec.decodeCommandDriver(f, c);
    d.received.push_back(f);
    d.kinds.push_back(kind);
    if (kind == MitCodec::DriverFrame::kInvalid) return CanResult::kOk;
    if (kind == MitCodec::DriverFrame::kCommand) d.commands.push_back(c);
    if (kind == MitCodec::DriverFrame::kEnter) d.motor_mode = true;
    if (kind == MitCodec::DriverFrame::kExit) d.motor_mode = false;
    if (d.silent) return CanResult::kOk;
    if (d.drop_next > 0) {
      --d.drop_next;
      return CanResult::kOk;
    }
    CanFrame r;
    codec.encodeReplyDriver(static_cast<std::uint8_t>(f.id), d.p, d.v, d.t, r);
    if (d.bad_length_next > 0) {
      --d.bad_length_next;
      r.len = 5;
    } else if (d.wrong_id_next > 0) {
      --d.wrong_id_next;
      r.data[0] = 0x55;
    }
    rx_.push_back(r);
    return CanResult::kOk;
  }
  CanResult receive(CanFrame& out) override {
    if (rx_.empty()) return CanResult::kWouldBlock;
    out = rx_.front();
    rx_.pop_front();
    if (out.error)
      ++stats_.error_frames;
    else
      ++stats_.rx_frames;
    return CanResult::kOk;
  }
  const BusStats& stats() const override { return stats_; }
  void countTimeout() override { ++stats_.timeouts; }
  const char* name() const override { return name_; }

 private:
  const char* name_;
  std::uint32_t reply_id_;
  std::map<std::uint8_t, FakeDriver> drivers_;
  std::deque<CanFrame> rx_;
  BusStats stats_{};
};

}  // namespace wbc::hal::can::test
