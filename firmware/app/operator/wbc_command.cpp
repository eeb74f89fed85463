// wbc-command — sends operator command packets (command_packet.hpp, version 1) to
// the firmware's UDP command socket. For users and tests.
//
// Room: host tool (firmware/app/operator). May use the standard library freely.
//
//   wbc-command [--host 127.0.0.1] [--port 9870] [--vx M/S] [--vy M/S] [--wz RAD/S]
//               [--roll RAD] [--pitch RAD] [--yaw RAD] [--height M]
//               [--gait stand|crawl|trot] [--mode none|stand-up|stand-down|damp]
//               [--rate HZ] [--duration S | --count N] [--session N] [--seq-start N]
//
// One packet by default; --count N or --duration S send a stream at --rate (50 Hz
// default), as the firmware expects (its command timeout is a fraction of a second).
// The mode request goes in the first packet only (it is an event). Values outside
// the default limits are sent (the firmware rejects them) with a warning.
// Exit codes: 0 sent, 2 bad input, 3 socket error.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "operator/command_packet.hpp"

namespace {

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "wbc-command: %s\n"
               "usage: wbc-command [--host ADDR] [--port N] [--vx V] [--vy V] [--wz W] [--roll R]\n"
               "  [--pitch P] [--yaw Y] [--height H] [--gait stand|crawl|trot]\n"
               "  [--mode none|stand-up|stand-down|damp] [--rate HZ] [--duration S | --count N]\n"
               "  [--session N] [--seq-start N]\n",
               why);
  std::exit(2);
}

double number(const std::string& opt, const char* s) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (errno != 0 || end == s || *end != '\0' || !std::isfinite(v))
    usage((opt + ": not a finite number: '" + s + "'").c_str());
  return v;
}

unsigned long integer(const std::string& opt, const char* s, unsigned long max) {
  char* end = nullptr;
  errno = 0;
  const unsigned long v = std::strtoul(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || s[0] == '-' || v > max)
    usage((opt + ": not an integer in [0, " + std::to_string(max) + "]: '" + s + "'").c_str());
  return v;
}

void warnLimit(const char* what, double v, double lo, double hi) {
  if (v < lo || v > hi)
    std::fprintf(stderr,
                 "wbc-command: warning: %s %g is outside [%g, %g]; the firmware will reject it\n",
                 what, v, lo, hi);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace wbc::op;
  std::string host = "127.0.0.1";
  unsigned long port = 9870;
  CommandPacket p;
  double rate = 50, duration = -1;
  long count = -1;
  p.session = static_cast<std::uint32_t>(getpid()) ^ static_cast<std::uint32_t>(time(nullptr));
  p.sequence = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") usage("help");
    if (i + 1 >= argc) usage((a + ": missing value (or unknown option)").c_str());
    const char* v = argv[++i];
    if (a == "--host")
      host = v;
    else if (a == "--port")
      port = integer(a, v, 65535);
    else if (a == "--vx")
      p.vx = static_cast<float>(number(a, v));
    else if (a == "--vy")
      p.vy = static_cast<float>(number(a, v));
    else if (a == "--wz")
      p.wz = static_cast<float>(number(a, v));
    else if (a == "--roll")
      p.roll = static_cast<float>(number(a, v));
    else if (a == "--pitch")
      p.pitch = static_cast<float>(number(a, v));
    else if (a == "--yaw")
      p.yaw = static_cast<float>(number(a, v));
    else if (a == "--height")
      p.height = static_cast<float>(number(a, v));
    else if (a == "--rate")
      rate = number(a, v);
    else if (a == "--duration") {
      duration = number(a, v);
      if (duration < 0) usage("--duration: must be >= 0 s");
    } else if (a == "--count")
      count = static_cast<long>(integer(a, v, 100000000));
    else if (a == "--session")
      p.session = static_cast<std::uint32_t>(integer(a, v, 0xFFFFFFFFul));
    else if (a == "--seq-start")
      p.sequence = static_cast<std::uint32_t>(integer(a, v, 0xFFFFFFFFul));
    else if (a == "--gait") {
      const std::string g = v;
      if (g == "stand")
        p.gait = static_cast<std::uint8_t>(wbc::Gait::kStand);
      else if (g == "crawl")
        p.gait = static_cast<std::uint8_t>(wbc::Gait::kCrawl);
      else if (g == "trot")
        p.gait = static_cast<std::uint8_t>(wbc::Gait::kTrot);
      else
        usage(("--gait: unknown gait '" + g + "' (stand, crawl, trot)").c_str());
    } else if (a == "--mode") {
      const std::string m = v;
      if (m == "none")
        p.mode = static_cast<std::uint8_t>(wbc::ModeRequest::kNone);
      else if (m == "stand-up")
        p.mode = static_cast<std::uint8_t>(wbc::ModeRequest::kStandUp);
      else if (m == "stand-down")
        p.mode = static_cast<std::uint8_t>(wbc::ModeRequest::kStandDown);
      else if (m == "damp")
        p.mode = static_cast<std::uint8_t>(wbc::ModeRequest::kDamp);
      else
        usage(("--mode: unknown mode '" + m + "' (none, stand-up, stand-down, damp)").c_str());
    } else {
      usage(("unknown option '" + a + "'").c_str());
    }
  }
  if (port == 0) usage("--port: 0 is not a destination port");
  if (!(rate > 0 && rate <= 10000)) usage("--rate: must be in (0, 10000] Hz");
  if (duration >= 0 && count >= 0) usage("--duration and --count exclude each other");
  if (duration >= 0) count = std::max(1L, std::lround(duration * rate));
  if (count < 0) count = 1;
  const CommandLimits lim;
  warnLimit("vx", p.vx, -lim.vx_max, lim.vx_max);
  warnLimit("vy", p.vy, -lim.vy_max, lim.vy_max);
  warnLimit("wz", p.wz, -lim.wz_max, lim.wz_max);
  warnLimit("roll", p.roll, -lim.roll_max, lim.roll_max);
  warnLimit("pitch", p.pitch, -lim.pitch_max, lim.pitch_max);
  warnLimit("yaw", p.yaw, -lim.yaw_offset_max, lim.yaw_offset_max);
  if (p.height != 0) warnLimit("height", p.height, lim.height_min, lim.height_max);

  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, host.c_str(), &to.sin_addr) != 1)
    usage(("--host: not an IPv4 address: '" + host + "'").c_str());
  const int s = socket(AF_INET, SOCK_DGRAM, 0);
  if (s < 0) {
    std::fprintf(stderr, "wbc-command: socket: %s\n", std::strerror(errno));
    return 3;
  }
  const auto period = std::chrono::duration<double>(1.0 / rate);
  auto next = std::chrono::steady_clock::now();
  const std::uint8_t mode = p.mode;
  for (long i = 0; i < count; ++i) {
    p.mode = i == 0 ? mode : 0;
    std::array<std::uint8_t, kPacketSize> buf;
    encodePacket(p, buf);
    if (sendto(s, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to) !=
        static_cast<ssize_t>(buf.size())) {
      std::fprintf(stderr, "wbc-command: sendto %s:%lu: %s\n", host.c_str(), port,
                   std::strerror(errno));
      close(s);
      return 3;
    }
    ++p.sequence;
    if (i + 1 < count) {
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
  }
  close(s);
  std::printf("wbc-command: sent %ld packet(s) to %s:%lu (session %u, last sequence %u)\n", count,
              host.c_str(), port, p.session, p.sequence - 1);
  return 0;
}
