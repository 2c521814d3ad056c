#include "master/net/tracking_client.h"

#include <algorithm>
#include <cmath>

#include "protocol/net/shared_bytes.h"

namespace imc::master::net {

namespace {
protocol::net::ClientOptions client_options(const TrackingClientOptions& o) {
  protocol::net::ClientOptions c;
  c.backoff = o.backoff;
  c.write_queue_limit_bytes = 64u << 10;  // requests are a few bytes each
  c.read_chunk_bytes = 4096;
  return c;
}
}  // namespace

TrackingClient::TrackingClient(boost::asio::io_context& io, const protocol::net::Clock& clock,
                               TrackingClientOptions options, TrackingClientHandlers handlers)
    : clock_(clock),
      options_(options),
      handlers_(std::move(handlers)),
      timer_(io),
      reader_(options.limits.max_line_bytes),
      client_(io, client_options(options),
              protocol::net::ClientHandlers{
                  [this] {
                    ++stats_.connections;
                    reader_ = protocol::LineReader(options_.limits.max_line_bytes);
                    outstanding_id_.reset();  // a reply to a request of the old connection is stale
                    log("tracking: connected");
                    if (options_.lockstep && running_) send_lockstep(tick_index_);
                  },
                  [this](std::span<const std::uint8_t> bytes) { on_data(bytes); },
                  [this](const std::string& reason, std::int64_t retry_ms) {
                    outstanding_id_.reset();
                    if (options_.lockstep && running_ && stats_.connections > 0) {
                      log("tracking: " + reason + " (lockstep: the session's input ended)");
                      stop();
                      if (on_end_) on_end_();
                      return;
                    }
                    if (retry_ms >= 0)
                      log("tracking: " + reason + "; retry in " + std::to_string(retry_ms) + " ms");
                  }}) {
  const double rate = std::clamp(options_.rate_hz, 1.0, 1000.0);
  period_us_ = static_cast<std::uint64_t>(std::llround(1e6 / rate));
}

base::Status TrackingClient::start(const std::string& host, std::uint16_t port) {
  if (auto started = client_.start(host, port); !started) return started;
  running_ = true;
  start_ = clock_.now();
  tick_index_ = 0;
  if (!options_.lockstep) schedule();
  return base::Ok{};
}

void TrackingClient::stop() {
  running_ = false;
  timer_.cancel();
  client_.stop();
}

void TrackingClient::schedule() {
  // Ticks are at start + k * period on the steady clock; a late loop skips the ticks it
  // missed instead of bunching them, so tick times stay true to the wall time.
  const auto due = std::chrono::microseconds(tick_index_ * period_us_);
  const auto now = clock_.now() - start_;
  if (now > due + std::chrono::microseconds(period_us_)) {
    const auto behind =
        static_cast<std::uint64_t>((now - due) / std::chrono::microseconds(period_us_));
    tick_index_ += behind;
    stats_.skipped_ticks += behind;
  }
  const auto at = start_ + std::chrono::microseconds(tick_index_ * period_us_);
  timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::max(std::chrono::nanoseconds{0}, at - clock_.now())));
  timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec && running_) tick();
  });
}

void TrackingClient::tick() {
  ++stats_.ticks;
  const std::uint64_t tick_us = tick_index_ * period_us_;
  if (outstanding_id_ && tick_index_ - outstanding_tick_index_ <
                             std::max<std::uint32_t>(1, options_.timeout_periods)) {
    ++stats_.late_ticks;  // the reply may still come: one request at a time
    ++tick_index_;
    schedule();
    return;
  }
  if (outstanding_id_) {
    ++stats_.timeouts;
    if (handlers_.on_timeout) handlers_.on_timeout(outstanding_tick_us_);
    outstanding_id_.reset();
  }
  if (client_.is_connected()) {
    const auto id = static_cast<std::uint32_t>(tick_index_ & 0xFFFFFFFFu);
    if (client_.send(protocol::net::make_shared_bytes(protocol::write_request({id})))) {
      ++stats_.requests;
      outstanding_id_ = id;
      outstanding_tick_us_ = tick_us;
      outstanding_tick_index_ = tick_index_;
    }
  }
  ++tick_index_;
  schedule();
}

void TrackingClient::send_lockstep(std::uint64_t tick) {
  ++stats_.ticks;
  const auto id = static_cast<std::uint32_t>(tick & 0xFFFFFFFFu);
  if (client_.send(protocol::net::make_shared_bytes(protocol::write_request({id})))) {
    ++stats_.requests;
    outstanding_id_ = id;
    outstanding_tick_index_ = tick;
  }
}

void TrackingClient::on_data(std::span<const std::uint8_t> bytes) {
  reader_.feed(protocol::net::as_text(bytes));
  std::string line;
  for (;;) {
    const auto status = reader_.next(line);
    if (status == protocol::LineReader::Status::none) break;
    if (status == protocol::LineReader::Status::overlong) {
      ++stats_.malformed;
      log("tracking: reply dropped: " + line);
      continue;
    }
    auto parsed = protocol::parse_reply(line, options_.limits);
    if (!parsed.ok()) {
      ++stats_.malformed;
      log("tracking: malformed reply: " + parsed.error().message() + "; last good pose kept");
      continue;
    }
    if (!outstanding_id_) {
      ++stats_.stale;
      continue;  // late reply to a request that already timed out
    }
    if (options_.lockstep) {
      // The reply names its tick: the one asked for or a later one.
      if (!parsed->id || *parsed->id < *outstanding_id_) {
        ++stats_.stale;
        log("tracking: lockstep reply dropped: its id is not a tick at or after " +
            std::to_string(*outstanding_id_));
        continue;
      }
      const std::uint64_t tick = *parsed->id;
      outstanding_id_.reset();
      ++stats_.replies;
      tick_index_ = tick + 1;
      if (handlers_.on_reply) handlers_.on_reply(tick * period_us_, line, parsed.value());
      if (running_ && client_.is_connected()) send_lockstep(tick_index_);
      continue;
    }
    if (auto match = protocol::check_reply_id(parsed.value(), outstanding_id_); !match) {
      ++stats_.stale;
      log("tracking: reply dropped: " + match.error().message());
      continue;
    }
    outstanding_id_.reset();
    ++stats_.replies;
    if (handlers_.on_reply) handlers_.on_reply(outstanding_tick_us_, line, parsed.value());
  }
}

}  // namespace imc::master::net
