#include "mavmpc/mavlink/transport.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "mavmpc/core/config_error.hpp"

namespace mavmpc::mavlink {
namespace {

const char* kAllowedUrls =
    "allowed: udpin://HOST:PORT, udpout://HOST:PORT, serial://DEVICE:BAUD "
    "(e.g. udpin://0.0.0.0:14540, udpout://127.0.0.1:14540, serial:///dev/ttyUSB0:921600)";

[[noreturn]] void bad_url(const std::string& url, const std::string& why) {
  throw ConfigError("--mavlink '" + url + "': " + why + "; " + kAllowedUrls);
}

long parse_whole_number(const std::string& url, const std::string& text, long lo, long hi,
                        const char* what) {
  if (text.empty() || text.size() > 9 ||
      text.find_first_not_of("0123456789") != std::string::npos) {
    bad_url(url, std::string(what) + " '" + text + "' is not a whole number");
  }
  const long v = std::stol(text);
  if (v < lo || v > hi) {
    bad_url(url, std::string(what) + " " + text + " is out of range [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  }
  return v;
}

speed_t baud_constant(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 1500000:
      return B1500000;
    case 2000000:
      return B2000000;
    case 3000000:
      return B3000000;
    default:
      return 0;
  }
}

std::string system_error(const std::string& what) { return what + ": " + std::strerror(errno); }

/// Waits for input on fd for up to timeout_us; true when readable.
enum class Readiness { kReadable, kTimeout, kHungUp };

/// Waits up to timeout_us for input. A hang-up or error condition counts as readable when
/// `hangup_is_input` (a socket's pending error is read, and judged, by recvfrom), and as
/// kHungUp otherwise (a serial device that was unplugged: every later wait would return at once).
Readiness wait_readable(int fd, std::int64_t timeout_us, bool hangup_is_input) {
  pollfd p{fd, POLLIN, 0};
  timespec ts{};
  if (timeout_us > 0) {
    ts.tv_sec = static_cast<time_t>(timeout_us / 1000000);
    ts.tv_nsec = static_cast<long>((timeout_us % 1000000) * 1000);
  }
  const int r = ppoll(&p, 1, &ts, nullptr);
  if (r <= 0) return Readiness::kTimeout;
  if (p.revents & POLLIN) return Readiness::kReadable;
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) {
    return hangup_is_input ? Readiness::kReadable : Readiness::kHungUp;
  }
  return Readiness::kTimeout;
}

/// Sleeps for timeout_us, so a caller that polls a dead device in a loop does not spin.
void sleep_for_us(std::int64_t timeout_us) {
  if (timeout_us <= 0) return;
  timespec ts{static_cast<time_t>(timeout_us / 1000000),
              static_cast<long>((timeout_us % 1000000) * 1000)};
  while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
  }
}

class UdpTransport : public Transport {
 public:
  UdpTransport(const ConnectionUrl& url, const std::string& text) : text_(text) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw ConfigError("--mavlink '" + text + "': " + system_error("socket"));
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(url.port);
    const std::string host = url.host == "localhost" ? "127.0.0.1" : url.host;
    if (inet_pton(AF_INET, host.c_str(), &addr.sin_addr) != 1) {
      ::close(fd_);
      bad_url(text, "host '" + url.host + "' is not an IPv4 address or localhost");
    }
    if (url.kind == ConnectionUrl::Kind::kUdpIn) {
      if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
        const std::string why = system_error("bind");
        ::close(fd_);
        throw ConfigError("--mavlink '" + text + "': " + why);
      }
    } else {
      peer_ = addr;
      has_peer_ = true;
      fixed_peer_ = true;
    }
  }
  ~UdpTransport() override { ::close(fd_); }

  bool send(const std::uint8_t* data, std::size_t length) override {
    if (!has_peer_) return false;
    const ssize_t n = ::sendto(fd_, data, length, MSG_DONTWAIT,
                               reinterpret_cast<const sockaddr*>(&peer_), sizeof(peer_));
    return n == static_cast<ssize_t>(length);
  }

  long receive(std::uint8_t* buffer, std::size_t capacity, std::int64_t timeout_us) override {
    if (wait_readable(fd_, timeout_us, true) != Readiness::kReadable) return 0;
    sockaddr_in from{};
    socklen_t from_len = sizeof(from);
    const ssize_t n = ::recvfrom(fd_, buffer, capacity, MSG_DONTWAIT,
                                 reinterpret_cast<sockaddr*>(&from), &from_len);
    if (n < 0) {
      // A refused datagram (no listener yet on udpout) or an interrupted call is not fatal.
      return (errno == EAGAIN || errno == EINTR || errno == ECONNREFUSED) ? 0 : -1;
    }
    if (!fixed_peer_) {
      peer_ = from;
      has_peer_ = true;
    }
    return static_cast<long>(n);
  }

  std::string describe() const override {
    if (!has_peer_) return text_ + " (no peer yet)";
    char ip[INET_ADDRSTRLEN] = {0};
    inet_ntop(AF_INET, &peer_.sin_addr, ip, sizeof(ip));
    return text_ + " (peer " + ip + ":" + std::to_string(ntohs(peer_.sin_port)) + ")";
  }

 private:
  std::string text_;
  int fd_ = -1;
  sockaddr_in peer_{};
  bool has_peer_ = false;
  bool fixed_peer_ = false;
};

class SerialTransport : public Transport {
 public:
  SerialTransport(const ConnectionUrl& url, const std::string& text) : text_(text) {
    const speed_t speed = baud_constant(url.baud);
    if (speed == 0) bad_url(text, "baud rate " + std::to_string(url.baud) + " is not supported");
    fd_ = ::open(url.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) throw ConfigError("--mavlink '" + text + "': " + system_error(url.device));
    termios tio{};
    if (tcgetattr(fd_, &tio) != 0) {
      const std::string why = system_error(url.device + " is not a serial port (tcgetattr)");
      ::close(fd_);
      throw ConfigError("--mavlink '" + text + "': " + why);
    }
    cfmakeraw(&tio);  // raw bytes: no echo, no line editing, no character translation
    tio.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS | CSIZE);
    tio.c_cflag |= CS8 | CLOCAL | CREAD;  // 8N1, no modem control, no flow control
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    cfsetispeed(&tio, speed);
    cfsetospeed(&tio, speed);
    if (tcsetattr(fd_, TCSANOW, &tio) != 0) {
      const std::string why = system_error("tcsetattr");
      ::close(fd_);
      throw ConfigError("--mavlink '" + text + "': " + why);
    }
    tcflush(fd_, TCIOFLUSH);
  }
  ~SerialTransport() override { ::close(fd_); }

  bool send(const std::uint8_t* data, std::size_t length) override {
    std::size_t done = 0;
    while (done < length) {
      const ssize_t n = ::write(fd_, data + done, length - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;  // the UART buffer is full: drop rather than block the loop
      done += static_cast<std::size_t>(n);
    }
    return true;
  }

  long receive(std::uint8_t* buffer, std::size_t capacity, std::int64_t timeout_us) override {
    const Readiness r = wait_readable(fd_, timeout_us, false);
    if (r == Readiness::kTimeout) return 0;
    const ssize_t n = r == Readiness::kReadable ? ::read(fd_, buffer, capacity) : -1;
    if (n > 0) return static_cast<long>(n);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
    // Hung up (device unplugged, pty closed: EIO or end of file). Report it, and take the
    // timeout's time so that the caller's loop keeps its pace instead of spinning.
    sleep_for_us(timeout_us);
    return -1;
  }

  std::string describe() const override { return text_; }

 private:
  std::string text_;
  int fd_ = -1;
};

std::string url_text(const ConnectionUrl& url) {
  switch (url.kind) {
    case ConnectionUrl::Kind::kUdpIn:
      return "udpin://" + url.host + ":" + std::to_string(url.port);
    case ConnectionUrl::Kind::kUdpOut:
      return "udpout://" + url.host + ":" + std::to_string(url.port);
    case ConnectionUrl::Kind::kSerial:
      return "serial://" + url.device + ":" + std::to_string(url.baud);
  }
  return "";
}

}  // namespace

ConnectionUrl parse_connection_url(const std::string& url) {
  ConnectionUrl c;
  const std::size_t sep = url.find("://");
  if (sep == std::string::npos) bad_url(url, "no scheme");
  const std::string scheme = url.substr(0, sep);
  const std::string rest = url.substr(sep + 3);
  const std::size_t colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0) {
    bad_url(url, scheme == "serial" ? "no DEVICE:BAUD" : "no HOST:PORT");
  }
  const std::string head = rest.substr(0, colon);
  const std::string tail = rest.substr(colon + 1);
  if (scheme == "udpin" || scheme == "udpout") {
    c.kind = scheme == "udpin" ? ConnectionUrl::Kind::kUdpIn : ConnectionUrl::Kind::kUdpOut;
    c.host = head;
    c.port = static_cast<std::uint16_t>(parse_whole_number(url, tail, 1, 65535, "port"));
  } else if (scheme == "serial") {
    c.kind = ConnectionUrl::Kind::kSerial;
    c.device = head;
    c.baud = static_cast<int>(parse_whole_number(url, tail, 1, 100000000, "baud rate"));
    if (baud_constant(c.baud) == 0) {
      bad_url(url, "baud rate " + tail +
                       " is not one of 9600, 19200, 38400, 57600, 115200, 230400, 460800, "
                       "500000, 921600, 1000000, 1500000, 2000000, 3000000");
    }
  } else {
    bad_url(url, "unknown scheme '" + scheme + "'");
  }
  return c;
}

std::unique_ptr<Transport> open_transport(const ConnectionUrl& url) {
  const std::string text = url_text(url);
  if (url.kind == ConnectionUrl::Kind::kSerial) {
    return std::make_unique<SerialTransport>(url, text);
  }
  return std::make_unique<UdpTransport>(url, text);
}

}  // namespace mavmpc::mavlink
