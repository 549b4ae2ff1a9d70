#pragma once
/// \file Byte transports for MAVLink, named by the connection strings MAVSDK users know:
///   udpin://HOST:PORT    listen on HOST:PORT; replies go to the last peer heard from
///   udpout://HOST:PORT   send to HOST:PORT (from an ephemeral local port) and hear replies
///   serial://DEVICE:BAUD a UART to the flight controller, raw 8N1, e.g.
///   serial:///dev/ttyUSB0:921600
/// Sending and receiving never throw and never allocate; opening throws ConfigError.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace mavmpc::mavlink {

struct ConnectionUrl {
  enum class Kind { kUdpIn, kUdpOut, kSerial };
  Kind kind = Kind::kUdpIn;
  std::string host;        ///< IPv4 address or "localhost" (UDP)
  std::uint16_t port = 0;  ///< UDP port
  std::string device;      ///< serial device path
  int baud = 0;            ///< serial baud rate
};
/// Parses a connection string; throws ConfigError naming the string and what is allowed.
ConnectionUrl parse_connection_url(const std::string& url);

class Transport {
 public:
  virtual ~Transport() = default;
  /// Sends bytes (one datagram on UDP). False when it could not (no peer yet, or an error); the
  /// caller counts it and goes on.
  virtual bool send(const std::uint8_t* data, std::size_t length) = 0;
  /// Waits up to timeout_us for input and returns the number of bytes read into buffer (0 on a
  /// timeout or an interrupted wait, -1 on an error that will not go away).
  virtual long receive(std::uint8_t* buffer, std::size_t capacity, std::int64_t timeout_us) = 0;
  /// For messages: the URL and, for udpin, the peer heard from.
  virtual std::string describe() const = 0;
};

/// Opens the transport a URL names. Throws ConfigError with the URL and the system's reason.
std::unique_ptr<Transport> open_transport(const ConnectionUrl& url);

}  // namespace mavmpc::mavlink
