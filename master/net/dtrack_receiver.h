// DtrackReceiver: the master's link to an ART DTrack system (docs/dtrack.md): a UDP
// socket, unicast or joined to a multicast group (protocol/net/udp.h), whose datagrams
// go through DtrackInput (master/dtrack_input.h) and, accepted, to on_frame with the
// frame's time, its thesis-protocol reply line and the parsed frame, the same handler
// the TrackingClient feeds (LiveMaster records and applies both alike). The socket opens
// at open() (so its port is known early); datagrams before start() are dropped and
// counted. Malformed lines, refused, late and duplicated datagrams are logged (the first
// `log_first` one by one, then one summary line per 1000) and counted.
// Threading: one io_context thread. Not on the replicated path.
#pragma once

#include <boost/asio/io_context.hpp>

#include <cstdint>
#include <functional>
#include <string>

#include "base/error.h"
#include "master/dtrack_input.h"
#include "protocol/net/udp.h"
#include "protocol/tracking.h"

namespace imc::master::net {

struct DtrackReceiverOptions {
  std::string address = "0.0.0.0";  // the local address to bind; a multicast group: bound too
  std::uint16_t port = 5000;        // 0: a free port (tests)
  std::string multicast;            // a group to join; "": unicast
  std::string multicast_interface;  // IPv4 address of the joining interface; "": the OS's
  DtrackInputOptions input;
  std::uint64_t log_first = 20;
};

struct DtrackReceiverStats {
  DtrackInputStats input;
  std::uint64_t before_start = 0;  // datagrams that arrived before start(): dropped
  bool operator==(const DtrackReceiverStats&) const = default;
};

struct DtrackReceiverHandlers {
  // One accepted frame: its time (microseconds since the first), the reply line (with
  // '\n') the capture records, and the frame.
  std::function<void(std::uint64_t time_us, const std::string& line,
                     const protocol::TrackingFrame&)>
      on_frame;
  std::function<void(const std::string&)> on_log;
  // The Flystick's undo / redo presses of a frame, after its on_frame
  // (DtrackInputFrame::tools).
  std::function<void(room::ToolId)> on_tool;
};

class DtrackReceiver {
 public:
  DtrackReceiver(boost::asio::io_context& io, DtrackReceiverOptions options,
                 DtrackReceiverHandlers handlers);
  DtrackReceiver(const DtrackReceiver&) = delete;
  DtrackReceiver& operator=(const DtrackReceiver&) = delete;

  // Binds (and joins the group); an error names the address.
  base::Status open();
  // From now on datagrams become input frames.
  void start() { started_ = true; }
  void stop();

  [[nodiscard]] std::uint16_t port() const { return socket_.port(); }
  [[nodiscard]] const DtrackReceiverStats& stats() const { return stats_; }
  // "0.0.0.0:5000" or "239.0.0.1:5000 (multicast)", for logs and the capture's source.
  [[nodiscard]] std::string describe() const;

 private:
  void on_datagram(std::span<const std::uint8_t> bytes, const std::string& sender);
  void log(const std::string& line) const {
    if (handlers_.on_log) handlers_.on_log(line);
  }
  void report(const std::string& what);

  DtrackReceiverOptions options_;
  DtrackReceiverHandlers handlers_;
  DtrackInput input_;
  DtrackReceiverStats stats_;
  std::uint64_t reports_ = 0;
  bool started_ = false;
  protocol::net::UdpReceiver socket_;  // last: its handler uses the members above
};

}  // namespace imc::master::net
