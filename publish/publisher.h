// Publisher: the master's side of the session log (docs/nats.md). The master thread
// hands it each command it sent and, now and then, a keyframe (its snapshot blob);
// a thread of its own publishes them, in order, to the session's JetStream stream
// (nats_stream.h), so a slow or absent server never holds the command path up. What
// waits is bounded (backlog_limit_bytes): when it is full the publisher drops commands
// and says so, asks for a keyframe (keyframe_wanted) once there is room again, and the
// followers resync from that keyframe. A server that is down is retried; what waited is
// published when it is back. Not on the replicated path.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "base/error.h"
#include "protocol/command.h"
#include "publish/nats_stream.h"

namespace imc::publish {

struct PublisherOptions {
  std::vector<std::string> servers;
  StreamNames names;
  int replicas = 1;                             // the stream's (3 in an R3 cluster)
  std::size_t backlog_limit_bytes = 64u << 20;  // commands + keyframes waiting
  int publish_timeout_ms = 2000;                // one publish's wait for the ack
  int drain_timeout_ms = 5000;                  // finish(): how long the backlog may take
};

struct PublisherStats {
  std::uint64_t commands = 0;        // published (acknowledged by JetStream)
  std::uint64_t keyframes = 0;       // published, every chunk acknowledged
  std::uint64_t capture_pieces = 0;  // pieces of the capture published
  std::uint64_t chunks = 0;
  std::uint64_t bytes = 0;  // payload bytes published
  std::uint64_t dropped_commands = 0;
  std::uint64_t dropped_keyframes = 0;
  std::uint64_t retries = 0;           // publishes tried again (timeout, no server)
  std::uint64_t left_unpublished = 0;  // messages still waiting when finish() gave up
  std::size_t max_backlog_bytes = 0;
};

class Publisher {
 public:
  // Connects (in the background when no server answers yet) and starts the thread.
  static base::Result<std::unique_ptr<Publisher>> start(PublisherOptions options);
  ~Publisher();
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  // The master thread: queue one command / one keyframe (snapshot blob at `seq`).
  void command(const protocol::Command& c);
  void keyframe(const protocol::Bytes& blob, std::uint64_t seq);
  // The next bytes of the session's capture (record::CaptureWriter::take_bytes), in
  // order. Never dropped: a capture with a hole is no capture (they are small: the
  // tracking lines); they count in the backlog.
  void capture_bytes(protocol::Bytes bytes);
  // True after commands were dropped, once a keyframe fits in the backlog again.
  [[nodiscard]] bool keyframe_wanted();
  // Publishes what waits (at most drain_timeout_ms), stops the thread.
  PublisherStats finish();
  [[nodiscard]] std::string describe(const PublisherStats& s) const;

 private:
  struct Item {
    bool keyframe = false;
    bool capture = false;
    std::uint64_t seq = 0;  // keyframes: the command seq
    std::uint32_t chunk = 0, chunks = 0;
    std::string id;  // Nats-Msg-Id
    protocol::Bytes payload;
  };
  Publisher(PublisherOptions options, std::unique_ptr<NatsLink> link);
  void run();
  base::Status publish(const Item& item);
  void push(Item item);  // with mu_ held
  void went_down(const base::Error& e);

  PublisherOptions o_;
  std::unique_ptr<NatsLink> link_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Item> queue_;
  std::size_t backlog_bytes_ = 0;
  bool dropping_ = false;
  bool stopping_ = false;
  std::uint64_t next_id_ = 0;
  PublisherStats stats_;
  bool down_ = false;  // the thread's: the last publish failed
  bool stream_ready_ = false;
  std::thread thread_;
};

}  // namespace imc::publish
