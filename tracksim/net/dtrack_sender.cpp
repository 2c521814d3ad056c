#include "tracksim/net/dtrack_sender.h"

#include <spdlog/spdlog.h>

#include "protocol/net/shared_bytes.h"

namespace imc::tracksim::net {

DtrackSender::DtrackSender(boost::asio::io_context& io, const protocol::net::Clock& clock,
                           protocol::SampleSource source, DtrackSenderOptions options)
    : clock_(clock),
      source_(std::move(source)),
      options_(std::move(options)),
      stream_(options_.stream),
      timer_(io),
      socket_(io) {}

base::Status DtrackSender::start() {
  if (auto opened = socket_.open({{options_.host, options_.port}}, options_.udp); !opened)
    return std::move(opened).error().within("dtrack");
  running_ = true;
  start_ = clock_.now();
  next_tick_ = 0;
  tick();
  return base::Ok{};
}

void DtrackSender::close() {
  running_ = false;
  timer_.cancel();
}

DtrackSenderStats DtrackSender::stats() const {
  return {stream_.stats(), late_ticks_, socket_.send_errors()};
}

void DtrackSender::tick() {
  if (!running_) return;
  // The latest due tick; those before it that were not sent are skipped.
  const double rate = stream_.options().frame_rate_hz;
  const double elapsed_s = protocol::net::seconds_between(start_, clock_.now());
  const auto due = static_cast<std::uint64_t>(elapsed_s * rate);
  if (due > next_tick_) {
    late_ticks_ += due - next_tick_;
    next_tick_ = due;
  }
  auto datagrams = stream_.tick(next_tick_, source_(stream_.time_of(next_tick_)));
  if (!datagrams.ok()) {
    spdlog::error("imc-tracksim: {}", datagrams.error().message());
  } else {
    for (const auto& d : datagrams.value()) socket_.send(protocol::net::make_shared_bytes(d));
  }
  ++next_tick_;
  schedule();
}

void DtrackSender::schedule() {
  const double rate = stream_.options().frame_rate_hz;
  const auto at =
      start_ + std::chrono::duration_cast<std::chrono::nanoseconds>(
                   std::chrono::duration<double>(static_cast<double>(next_tick_) / rate));
  timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::max(std::chrono::nanoseconds{0}, at - clock_.now())));
  timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) tick();
  });
}

}  // namespace imc::tracksim::net
