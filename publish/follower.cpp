#include "publish/follower.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <memory>
#include <thread>

#include "protocol/bytes.h"
#include "publish/nats_impl.h"

namespace imc::publish {

namespace {

using Clock = std::chrono::steady_clock;

struct MsgGuard {
  natsMsg* m = nullptr;
  ~MsgGuard() {
    if (m != nullptr) natsMsg_Destroy(m);
  }
};

std::string header(natsMsg* m, const char* key) {
  const char* value = nullptr;
  if (natsMsgHeader_Get(m, key, &value) != NATS_OK || value == nullptr) return {};
  return value;
}

// Imc-Seq and Imc-Chunk ("I/N") of a keyframe chunk; false when malformed.
bool chunk_headers(natsMsg* m, std::uint64_t& seq, std::uint32_t& index, std::uint32_t& count) {
  const std::string s = header(m, "Imc-Seq"), c = header(m, "Imc-Chunk");
  const std::size_t slash = c.find('/');
  if (s.empty() || slash == std::string::npos) return false;
  try {
    seq = std::stoull(s);
    index = static_cast<std::uint32_t>(std::stoul(c.substr(0, slash)));
    count = static_cast<std::uint32_t>(std::stoul(c.substr(slash + 1)));
  } catch (const std::exception&) {
    return false;
  }
  return count > 0 && index < count;
}

base::Error bad_keyframe(const StreamNames& n, std::uint64_t stream_seq, const std::string& why) {
  return base::Error(base::ErrorKind::bad_structure,
                     n.stream + " message " + std::to_string(stream_seq), {}, why);
}

void add(replica::ReplicaCounters& into, const replica::ReplicaCounters& c) {
  into.applied += c.applied;
  into.rejected += c.rejected;
  into.resyncs += c.resyncs;
  into.snapshot_failures += c.snapshot_failures;
  into.discarded += c.discarded;
  into.overflowed += c.overflowed;
  into.stream_errors += c.stream_errors;
}

}  // namespace

base::Result<std::optional<Keyframe>> newest_keyframe(NatsLink& link, const StreamNames& names) {
  auto* js = link.impl().js;
  MsgGuard last;
  jsErrCode code = static_cast<jsErrCode>(0);
  natsStatus s = js_GetLastMsg(&last.m, js, names.stream.c_str(), names.keyframe_subject.c_str(),
                               nullptr, &code);
  if (s == NATS_NOT_FOUND) return std::optional<Keyframe>{};
  if (s != NATS_OK) return nats_error("reading the newest keyframe of " + names.stream, s, code);
  Keyframe k;
  std::uint32_t index = 0, count = 0;
  k.last_stream_seq = natsMsg_GetSequence(last.m);
  if (!chunk_headers(last.m, k.seq, index, count))
    return bad_keyframe(names, k.last_stream_seq, "no Imc-Seq / Imc-Chunk headers");
  if (index + 1 != count) {
    // Its last chunk is not stored yet (the publisher is writing it): not complete.
    return bad_keyframe(names, k.last_stream_seq,
                        "keyframe chunk " + std::to_string(index) + " of " + std::to_string(count) +
                            " is the newest (incomplete)");
  }
  if (k.last_stream_seq < count)
    return bad_keyframe(names, k.last_stream_seq, "fewer messages than chunks");
  const std::uint64_t first = k.last_stream_seq - (count - 1);
  for (std::uint32_t i = 0; i < count; ++i) {
    MsgGuard chunk;
    natsMsg* m = last.m;
    if (i + 1 < count) {
      code = static_cast<jsErrCode>(0);
      s = js_GetMsg(&chunk.m, js, names.stream.c_str(), first + i, nullptr, &code);
      if (s != NATS_OK) return nats_error("reading keyframe chunk of " + names.stream, s, code);
      m = chunk.m;
    }
    std::uint64_t seq = 0;
    std::uint32_t ci = 0, cn = 0;
    if (!chunk_headers(m, seq, ci, cn) || seq != k.seq || ci != i || cn != count) {
      return bad_keyframe(names, first + i,
                          "expected chunk " + std::to_string(i) + "/" + std::to_string(count) +
                              " of the keyframe at seq " + std::to_string(k.seq));
    }
    const auto* data = reinterpret_cast<const std::uint8_t*>(natsMsg_GetData(m));
    k.blob.insert(k.blob.end(), data, data + natsMsg_GetDataLength(m));
  }
  return std::optional<Keyframe>(std::move(k));
}

namespace {

class Follow {
 public:
  Follow(const FollowOptions& o, NatsLink& link) : o_(o), link_(link) {}
  ~Follow() { unsubscribe(); }

  base::Result<FollowResult> run() {
    const auto end = o_.exit_after_s > 0.0
                         ? Clock::now() + std::chrono::milliseconds(
                                              static_cast<std::int64_t>(o_.exit_after_s * 1000))
                         : Clock::time_point::max();
    if (auto waited = wait_for_stream(); !waited) return std::move(waited).error();
    if (auto started = begin_retrying(true); !started) return std::move(started).error();
    // With a window the wait for the next message is short, so its frames keep coming.
    const int wait_ms = o_.on_frame ? 2 : 200;
    auto next_frame = Clock::now();
    while (Clock::now() < end) {
      if (o_.on_frame && Clock::now() >= next_frame) {
        if (!o_.on_frame(core_->scene(), false)) {
          spdlog::info("follow: stopping (window closed)");
          break;
        }
        next_frame = Clock::now() + std::chrono::milliseconds(o_.frame_interval_ms);
      }
      MsgGuard m;
      const natsStatus s = natsSubscription_NextMsg(&m.m, sub_, wait_ms);
      if (s == NATS_TIMEOUT) continue;
      if (s != NATS_OK) {
        // The consumer is gone (a server of the cluster died, the connection broke): the
        // state is replaced from the newest keyframe, the commands after it follow.
        spdlog::warn("follow: {}; starting again from the newest keyframe",
                     nats_error("following " + o_.names.command_subject, s).message());
        if (auto again = begin_retrying(true); !again) return std::move(again).error();
        continue;
      }
      if (auto handled = handle(m.m); !handled) return std::move(handled).error();
      if (core_->phase() == replica::ReplicaPhase::shut_down) {
        r_.shut_down = true;
        break;
      }
    }
    if (o_.on_frame) (void)o_.on_frame(core_->scene(), true);
    add(r_.counters, core_->counters());
    r_.seq = core_->scene().last_seq();
    r_.hash = core_->scene().content_hash();
    return r_;
  }

 private:
  base::Status wait_for_stream() {
    const auto until = Clock::now() + std::chrono::milliseconds(o_.stream_wait_ms);
    for (;;) {
      jsStreamInfo* info = nullptr;
      jsErrCode code = static_cast<jsErrCode>(0);
      const natsStatus s =
          js_GetStreamInfo(&info, link_.impl().js, o_.names.stream.c_str(), nullptr, &code);
      if (s == NATS_OK) {
        jsStreamInfo_Destroy(info);
        return base::Ok{};
      }
      if (Clock::now() > until) return nats_error("waiting for stream " + o_.names.stream, s, code);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }

  void unsubscribe() {
    if (sub_ != nullptr) {
      natsSubscription_Unsubscribe(sub_);
      natsSubscription_Destroy(sub_);
      sub_ = nullptr;
    }
  }

  // begin() until it works, for at most kRetryMs: a JetStream cluster electing a new
  // leader answers requests with timeouts or "no responders" for seconds.
  base::Status begin_retrying(bool from_keyframe) {
    constexpr int kRetryMs = 30000;
    const auto until = Clock::now() + std::chrono::milliseconds(kRetryMs);
    for (;;) {
      base::Status started = begin(from_keyframe);
      if (started || Clock::now() > until) return started;
      spdlog::warn("follow: {}; retrying", started.error().message());
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
  }

  // A new ReplicaCore from the newest keyframe (or from the first command), and a
  // consumer from the stream message after it.
  base::Status begin(bool from_keyframe) {
    if (core_) {
      add(r_.counters, core_->counters());
      core_.reset();
    }
    std::uint64_t start = 1;
    std::optional<Keyframe> key;
    if (from_keyframe) {
      auto newest = newest_keyframe(link_, o_.names);
      for (int tries = 0; !newest && tries < 20; ++tries) {  // a keyframe still being written
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        newest = newest_keyframe(link_, o_.names);
      }
      if (!newest) return std::move(newest).error();
      key = std::move(newest).value();
    }
    if (key) {
      if (o_.corrupt_first_keyframe && !corrupted_ && key->blob.size() > 64) {
        key->blob[key->blob.size() / 2] ^= 0x5a;  // inside the segments: the hash check fails
        corrupted_ = true;
      }
      core_ = std::make_unique<replica::ReplicaCore>(replica::ReplicaOptions{true, o_.limits});
      core_->receive(protocol::Snapshot{std::move(key->blob)});
      core_->drain();
      log_core();
      if (core_->phase() == replica::ReplicaPhase::running) {
        ++r_.keyframe_starts;
        start = key->last_stream_seq + 1;
        spdlog::info("follow: keyframe at seq {} restored (stream message {})", key->seq,
                     key->last_stream_seq);
      } else {
        ++r_.keyframes_refused;
        add(r_.counters, core_->counters());
        spdlog::warn(
            "follow: keyframe at seq {} refused; following from the stream's first command",
            key->seq);
        key.reset();
      }
    }
    if (!key) {
      core_ = std::make_unique<replica::ReplicaCore>(replica::ReplicaOptions{false, o_.limits});
      ++r_.stream_starts;
      start = 1;
      spdlog::info("follow: {} from its first command", o_.names.stream);
    }
    return subscribe(start);
  }

  base::Status subscribe(std::uint64_t start) {
    unsubscribe();
    jsSubOptions so;
    jsSubOptions_Init(&so);
    so.Stream = o_.names.stream.c_str();
    so.Ordered = true;
    so.Config.DeliverPolicy = start <= 1 ? js_DeliverAll : js_DeliverByStartSequence;
    so.Config.OptStartSeq = start <= 1 ? 0 : start;
    jsErrCode code = static_cast<jsErrCode>(0);
    const natsStatus s = js_SubscribeSync(&sub_, link_.impl().js, o_.names.command_subject.c_str(),
                                          nullptr, &so, &code);
    if (s != NATS_OK) return nats_error("subscribing to " + o_.names.command_subject, s, code);
    return base::Ok{};
  }

  void log_core() {
    for (const auto& line : core_->take_log()) spdlog::warn("follow: {}", line);
  }

  base::Status handle(natsMsg* m) {
    const auto* data = reinterpret_cast<const std::uint8_t*>(natsMsg_GetData(m));
    auto command = protocol::decode(
        std::span<const std::uint8_t>(data, static_cast<std::size_t>(natsMsg_GetDataLength(m))),
        o_.limits);
    if (!command) {
      spdlog::warn("follow: stream message: {}", command.error().message());
      ++r_.counters.stream_errors;
      return base::Ok{};
    }
    core_->receive(std::move(command).value());
    core_->drain();
    log_core();
    (void)core_->take_outbox();  // nobody to send to: the stream is the master here
    if (core_->phase() == replica::ReplicaPhase::awaiting_snapshot) {
      ++r_.divergences;
      spdlog::warn("follow: divergence at seq {}; resyncing from the stream's newest keyframe",
                   core_->scene().last_seq());
      return begin_retrying(true);
    }
    if (o_.on_applied) o_.on_applied(core_->scene());
    return base::Ok{};
  }

  const FollowOptions& o_;
  NatsLink& link_;
  std::unique_ptr<replica::ReplicaCore> core_;
  natsSubscription* sub_ = nullptr;
  FollowResult r_;
  bool corrupted_ = false;
};

}  // namespace

base::Result<FollowResult> run_follow(const FollowOptions& options) {
  auto link = NatsLink::connect(options.servers, false, "imc-replica --follow");
  if (!link) return std::move(link).error().within("follow");
  Follow follow(options, *link.value());
  return follow.run();
}

std::string final_line(const FollowResult& r) {
  return "final seq=" + std::to_string(r.seq) + " hash=" + protocol::hex64(r.hash);
}

std::string json_report(const FollowResult& r) {
  const auto n = [](std::uint64_t v) { return std::to_string(v); };
  const auto& c = r.counters;
  return "{\"seq\":" + n(r.seq) + ",\"hash\":\"" + protocol::hex64(r.hash) +
         "\",\"applied\":" + n(c.applied) + ",\"rejected\":" + n(c.rejected) +
         ",\"snapshot_failures\":" + n(c.snapshot_failures) + ",\"discarded\":" + n(c.discarded) +
         ",\"keyframe_starts\":" + n(r.keyframe_starts) +
         ",\"stream_starts\":" + n(r.stream_starts) +
         ",\"keyframes_refused\":" + n(r.keyframes_refused) +
         ",\"divergences\":" + n(r.divergences) +
         ",\"shut_down\":" + (r.shut_down ? "true" : "false") + "}";
}

}  // namespace imc::publish
