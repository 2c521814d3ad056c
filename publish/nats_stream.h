// The session log's names and its connection to NATS (docs/nats.md). One JetStream
// stream per session, IMC_<SESSION>, holding two subjects:
//   imc.<SESSION>.cmd   every command frame the master sent, in order, one message
//                       each (payload: the encoded command, protocol/command.h)
//   imc.<SESSION>.key   keyframes: the master's snapshot blob (protocol/snapshot_blob.h)
//                       cut into chunks of at most kChunkBytes, published back to back,
//                       headers Imc-Seq (the keyframe's command seq) and Imc-Chunk
//                       ("I/N", 0-based)
//   imc.<SESSION>.capture the session's capture (docs/capture_format.md) as the master
//                       writes it, in pieces: their concatenation is the capture file
//                       imc-master --record writes (imc-replay reads it back)
// Every message carries a Nats-Msg-Id (c<N> for the N-th command, k<SEQ>.<I> for a
// chunk), so a publish retried after a timeout is stored once. Not on the replicated
// path: this is transport.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/error.h"

namespace imc::publish {

// NATS's default max_payload is 1 MiB; a chunk and its headers stay well below it.
inline constexpr std::size_t kChunkBytes = 512 * 1024;

struct StreamNames {
  std::string session;
  std::string stream;            // IMC_<SESSION>
  std::string command_subject;   // imc.<SESSION>.cmd
  std::string keyframe_subject;  // imc.<SESSION>.key
  std::string capture_subject;   // imc.<SESSION>.capture
};

// A session name is 1..64 of [A-Za-z0-9_-] (a NATS subject token and stream name).
[[nodiscard]] base::Result<StreamNames> stream_names(const std::string& session);

// nats://HOST:PORT[,nats://HOST:PORT...][/SESSION]: the servers (each as a nats:// URL)
// and the session (empty when the URL names none).
struct NatsTarget {
  std::vector<std::string> servers;
  std::string session;
};
[[nodiscard]] base::Result<NatsTarget> parse_nats_url(const std::string& url);

// One connection with its JetStream context; reconnects forever in the background.
class NatsLink {
 public:
  struct Impl;
  // retry_first: keep trying when no server answers now (the publisher: the master
  // starts with the server down); otherwise that is an error.
  static base::Result<std::unique_ptr<NatsLink>> connect(const std::vector<std::string>& servers,
                                                         bool retry_first, const std::string& name);
  ~NatsLink();
  NatsLink(const NatsLink&) = delete;
  NatsLink& operator=(const NatsLink&) = delete;
  [[nodiscard]] Impl& impl() { return *impl_; }
  [[nodiscard]] bool connected() const;

 private:
  explicit NatsLink(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Creates the session's stream when it is missing (`replicas`: 1, or 3 in a cluster);
// each JetStream request waits at most timeout_ms.
[[nodiscard]] base::Status ensure_stream(NatsLink& link, const StreamNames& names, int replicas,
                                         int timeout_ms);

}  // namespace imc::publish
