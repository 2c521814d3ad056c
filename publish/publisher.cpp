#include "publish/publisher.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "publish/nats_impl.h"

namespace imc::publish {

namespace {

struct MsgGuard {
  natsMsg* m = nullptr;
  ~MsgGuard() {
    if (m != nullptr) natsMsg_Destroy(m);
  }
};

}  // namespace

base::Result<std::unique_ptr<Publisher>> Publisher::start(PublisherOptions options) {
  auto link = NatsLink::connect(options.servers, true, "imc-master " + options.names.session);
  if (!link) return std::move(link).error().within("publish");
  auto p = std::unique_ptr<Publisher>(new Publisher(std::move(options), std::move(link).value()));
  p->thread_ = std::thread([raw = p.get()] { raw->run(); });
  return p;
}

Publisher::Publisher(PublisherOptions options, std::unique_ptr<NatsLink> link)
    : o_(std::move(options)), link_(std::move(link)) {}

Publisher::~Publisher() {
  if (thread_.joinable()) (void)finish();
}

void Publisher::push(Item item) {
  item.id = 'm';
  item.id += std::to_string(next_id_++);
  backlog_bytes_ += item.payload.size();
  stats_.max_backlog_bytes = std::max(stats_.max_backlog_bytes, backlog_bytes_);
  queue_.push_back(std::move(item));
}

void Publisher::command(const protocol::Command& c) {
  Item item;
  item.payload = protocol::encode(c);
  {
    std::lock_guard lock(mu_);
    if (!dropping_ && backlog_bytes_ + item.payload.size() > o_.backlog_limit_bytes) {
      dropping_ = true;
      spdlog::warn(
          "publish: backlog full ({} bytes waiting, limit {}): dropping commands until "
          "a keyframe can follow them",
          backlog_bytes_, o_.backlog_limit_bytes);
    }
    if (dropping_) {
      ++stats_.dropped_commands;
      return;
    }
    push(std::move(item));
  }
  cv_.notify_one();
}

void Publisher::keyframe(const protocol::Bytes& blob, std::uint64_t seq) {
  {
    std::lock_guard lock(mu_);
    if (backlog_bytes_ + blob.size() > o_.backlog_limit_bytes) {
      ++stats_.dropped_keyframes;
      return;
    }
    const auto chunks = static_cast<std::uint32_t>((blob.size() + kChunkBytes - 1) / kChunkBytes);
    for (std::uint32_t i = 0; i < std::max<std::uint32_t>(chunks, 1); ++i) {
      Item item;
      item.keyframe = true;
      item.seq = seq;
      item.chunk = i;
      item.chunks = std::max<std::uint32_t>(chunks, 1);
      const std::size_t from = static_cast<std::size_t>(i) * kChunkBytes;
      const std::size_t to = std::min(blob.size(), from + kChunkBytes);
      item.payload.assign(blob.begin() + static_cast<std::ptrdiff_t>(from),
                          blob.begin() + static_cast<std::ptrdiff_t>(to));
      push(std::move(item));
    }
    if (dropping_) {
      dropping_ = false;
      spdlog::warn(
          "publish: keyframe at seq {} queued after {} dropped command(s); followers "
          "resync from it",
          seq, stats_.dropped_commands);
    }
  }
  cv_.notify_one();
}

void Publisher::capture_bytes(protocol::Bytes bytes) {
  if (bytes.empty()) return;
  {
    std::lock_guard lock(mu_);
    for (std::size_t from = 0; from < bytes.size(); from += kChunkBytes) {
      Item item;
      item.capture = true;
      const std::size_t to = std::min(bytes.size(), from + kChunkBytes);
      item.payload.assign(bytes.begin() + static_cast<std::ptrdiff_t>(from),
                          bytes.begin() + static_cast<std::ptrdiff_t>(to));
      push(std::move(item));
    }
  }
  cv_.notify_one();
}

bool Publisher::keyframe_wanted() {
  std::lock_guard lock(mu_);
  return dropping_ && backlog_bytes_ < o_.backlog_limit_bytes / 2;
}

base::Status Publisher::publish(const Item& item) {
  auto& impl = link_->impl();
  MsgGuard msg;
  const std::string& subject = item.keyframe  ? o_.names.keyframe_subject
                               : item.capture ? o_.names.capture_subject
                                              : o_.names.command_subject;
  natsStatus s = natsMsg_Create(&msg.m, subject.c_str(), nullptr,
                                reinterpret_cast<const char*>(item.payload.data()),
                                static_cast<int>(item.payload.size()));
  if (s == NATS_OK && item.keyframe) {
    s = natsMsgHeader_Set(msg.m, "Imc-Seq", std::to_string(item.seq).c_str());
    if (s == NATS_OK) {
      const std::string chunk = std::to_string(item.chunk) + "/" + std::to_string(item.chunks);
      s = natsMsgHeader_Set(msg.m, "Imc-Chunk", chunk.c_str());
    }
  }
  if (s != NATS_OK) return nats_error("message", s);
  jsPubOptions po;
  jsPubOptions_Init(&po);
  po.MsgId = item.id.c_str();
  po.MaxWait = o_.publish_timeout_ms;
  jsPubAck* ack = nullptr;
  jsErrCode code = static_cast<jsErrCode>(0);
  s = js_PublishMsg(&ack, impl.js, msg.m, &po, &code);
  if (ack != nullptr) jsPubAck_Destroy(ack);
  if (s != NATS_OK) return nats_error("publishing to " + subject, s, code);
  return base::Ok{};
}

void Publisher::went_down(const base::Error& e) {
  ++stats_.retries;
  if (!down_) {
    std::lock_guard lock(mu_);
    spdlog::warn("publish: {}; holding {} message(s) ({} bytes, limit {}) and retrying",
                 e.message(), queue_.size(), backlog_bytes_, o_.backlog_limit_bytes);
  }
  down_ = true;
}

void Publisher::run() {
  using Clock = std::chrono::steady_clock;
  Clock::time_point deadline = Clock::time_point::max();
  for (;;) {
    std::unique_lock lock(mu_);
    cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (stopping_ && deadline == Clock::time_point::max())
      deadline = Clock::now() + std::chrono::milliseconds(o_.drain_timeout_ms);
    if (queue_.empty() || (stopping_ && Clock::now() > deadline)) {
      stats_.left_unpublished = queue_.size();
      return;
    }
    const Item* item = &queue_.front();  // only this thread pops: stays valid unlocked
    lock.unlock();
    base::Status done = base::Ok{};
    if (!link_->connected()) {
      // Fail fast: a publish now would only wait for its timeout in the client's buffer.
      done = base::Error(base::ErrorKind::io, "NATS", {}, "not connected to " + o_.servers.front());
    } else if (!stream_ready_) {
      done = ensure_stream(*link_, o_.names, o_.replicas, o_.publish_timeout_ms);
      if (done) stream_ready_ = true;
    }
    if (done) done = publish(*item);
    if (!done) {
      went_down(done.error());
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    lock.lock();
    if (down_) {
      spdlog::info("publish: the server takes messages again ({} waiting)", queue_.size());
      down_ = false;
    }
    if (item->keyframe) {
      ++stats_.chunks;
      if (item->chunk + 1 == item->chunks) {
        ++stats_.keyframes;
        spdlog::info("publish: keyframe at seq {} stored ({} chunk(s))", item->seq, item->chunks);
      }
    } else if (item->capture) {
      ++stats_.capture_pieces;
    } else {
      ++stats_.commands;
    }
    stats_.bytes += item->payload.size();
    backlog_bytes_ -= item->payload.size();
    queue_.pop_front();
  }
}

PublisherStats Publisher::finish() {
  {
    std::lock_guard lock(mu_);
    stopping_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mu_);
  return stats_;
}

std::string Publisher::describe(const PublisherStats& s) const {
  std::string out = "publish: stream ";
  const auto n = [&out](std::uint64_t v, const char* what) {
    out += std::to_string(v);
    out += what;
  };
  out += o_.names.stream;
  out += ": ";
  n(s.commands, " command(s), ");
  n(s.keyframes, " keyframe(s) in ");
  n(s.chunks, " chunk(s), ");
  n(s.capture_pieces, " capture piece(s), ");
  n(s.bytes, " bytes; dropped ");
  n(s.dropped_commands, " command(s), ");
  n(s.dropped_keyframes, " keyframe(s); ");
  n(s.retries, " retried publish(es); ");
  n(s.left_unpublished, " left unpublished; backlog peak ");
  n(s.max_backlog_bytes, " bytes");
  return out;
}

}  // namespace imc::publish
