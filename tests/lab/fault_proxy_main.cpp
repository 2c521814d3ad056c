// imc-faultproxy: a seeded, scripted fault proxy for one link of the lab or of a
// loopback test (issue 16). TCP: accepts on LISTEN, connects each client to UPSTREAM and
// relays both ways through the schedule (tests/lab/fault_schedule.h): delay with jitter,
// stalls, partitions (held), bandwidth, resets (RST to both ends). UDP: datagrams to
// LISTEN go on to UPSTREAM (one way, as the sync buffer), with delay and jitter, loss,
// duplication, stalls, partitions (dropped) and bandwidth. The schedule's clock starts
// when the proxy listens.
//   imc-faultproxy --tcp|--udp LISTEN_HOST:PORT=UPSTREAM_HOST:PORT
//                  [--schedule FILE] [--fault "FROM UNTIL KIND ARGS"]... [--seed N]
//                  [--exit-after S]
// stdout: `imc-faultproxy: listening on HOST:PORT (tcp|udp)`, and at the end one line of
// counts (`imc-faultproxy: tcp connections=N resets=N chunks=N bytes=N` or
// `imc-faultproxy: udp datagrams=N lost=N duplicated=N sent=N`).
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>

#include <array>
#include <chrono>
#include <cstdio>
#include <deque>
#include <fstream>
#include <list>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "fault_schedule.h"  // beside it

namespace asio = boost::asio;
using asio::ip::tcp;
using asio::ip::udp;
using imc::lab::LinkModel;
using imc::lab::Schedule;

namespace {

using Clock = std::chrono::steady_clock;
Clock::time_point g_start;

std::int64_t now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - g_start).count();
}
Clock::time_point at_us(std::int64_t t) {
  return g_start + std::chrono::microseconds(t);
}

struct Counts {
  std::uint64_t connections = 0, resets = 0, chunks = 0, bytes = 0, corrupted = 0;
  std::uint64_t datagrams = 0, lost = 0, duplicated = 0, sent = 0;
};

// One direction of a TCP connection: read from `from`, release each chunk at the
// model's time, write it to `to` in order.
struct Direction {
  Direction(asio::io_context& io, const Schedule& s, std::uint64_t seed)
      : model(s, seed), timer(io) {}
  LinkModel model;
  asio::steady_timer timer;
  std::deque<std::pair<std::int64_t, std::vector<std::uint8_t>>> queue;
  std::size_t queued_bytes = 0;
  bool writing = false;
  bool reading = false;
  std::array<std::uint8_t, 65536> buffer{};
};

class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(asio::io_context& io, tcp::socket client, const Schedule& s, std::uint64_t seed,
             Counts& c)
      : client_(std::move(client)),
        upstream_(io),
        up_(io, s, seed * 2 + 1),
        down_(io, s, seed * 2 + 2),
        counts_(c) {}

  void start(const tcp::endpoint& upstream) {
    upstream_.async_connect(upstream,
                            [self = shared_from_this()](const boost::system::error_code& ec) {
                              if (ec) return self->close(false);
                              self->read(self->client_, self->upstream_, self->up_);
                              self->read(self->upstream_, self->client_, self->down_);
                            });
  }

  // rst: both ends get a RST (SO_LINGER 0) instead of a FIN.
  void close(bool rst) {
    if (closed_) return;
    closed_ = true;
    boost::system::error_code ignored;
    for (tcp::socket* s : {&client_, &upstream_}) {
      if (rst) s->set_option(asio::socket_base::linger(true, 0), ignored);
      s->close(ignored);
    }
    up_.timer.cancel();
    down_.timer.cancel();
  }
  bool closed() const { return closed_; }

 private:
  static constexpr std::size_t kMaxQueued = 32u << 20;  // stop reading beyond this

  void read(tcp::socket& from, tcp::socket& to, Direction& d) {
    if (closed_ || d.reading || d.queued_bytes > kMaxQueued) return;
    d.reading = true;
    from.async_read_some(asio::buffer(d.buffer),
                         [self = shared_from_this(), &from, &to, &d](
                             const boost::system::error_code& ec, std::size_t n) {
                           d.reading = false;
                           if (ec) return self->close(false);
                           ++self->counts_.chunks;
                           self->counts_.bytes += n;
                           const std::int64_t t = now_us();
                           std::vector<std::uint8_t> chunk(d.buffer.begin(), d.buffer.begin() + n);
                           if (const auto at = d.model.corrupt_at(t, n)) {
                             chunk[*at] = 0x01;
                             ++self->counts_.corrupted;
                           }
                           const std::int64_t due = d.model.stream(t, n);
                           d.queue.emplace_back(due, std::move(chunk));
                           d.queued_bytes += n;
                           self->pump(to, d);
                           self->read(from, to, d);
                         });
  }

  void pump(tcp::socket& to, Direction& d) {
    if (closed_ || d.writing || d.queue.empty()) return;
    d.writing = true;
    d.timer.expires_at(at_us(d.queue.front().first));
    d.timer.async_wait([self = shared_from_this(), &to, &d](const boost::system::error_code& ec) {
      if (ec || self->closed_) return;
      asio::async_write(to, asio::buffer(d.queue.front().second),
                        [self, &to, &d](const boost::system::error_code& wec, std::size_t n) {
                          d.writing = false;
                          if (wec) return self->close(false);
                          d.queued_bytes -= n;
                          d.queue.pop_front();
                          self->pump(to, d);
                          tcp::socket& from =
                              &to == &self->client_ ? self->upstream_ : self->client_;
                          self->read(from, to, d);
                        });
    });
  }

  tcp::socket client_, upstream_;
  Direction up_, down_;
  Counts& counts_;
  bool closed_ = false;
};

class TcpProxy {
 public:
  TcpProxy(asio::io_context& io, const tcp::endpoint& listen, tcp::endpoint upstream,
           const Schedule& s, std::uint64_t seed, Counts& c)
      : io_(io),
        acceptor_(io, listen),
        upstream_(std::move(upstream)),
        s_(s),
        seed_(seed),
        counts_(c),
        reset_timer_(io) {}

  std::uint16_t port() const { return acceptor_.local_endpoint().port(); }

  void start() {
    accept();
    arm_reset(-1);
  }

 private:
  void accept() {
    acceptor_.async_accept([this](const boost::system::error_code& ec, tcp::socket socket) {
      if (ec) return;
      ++counts_.connections;
      auto c = std::make_shared<Connection>(io_, std::move(socket), s_, seed_ + counts_.connections,
                                            counts_);
      live_.remove_if([](const std::weak_ptr<Connection>& w) { return w.expired(); });
      live_.push_back(c);
      c->start(upstream_);
      accept();
    });
  }

  void arm_reset(std::int64_t after) {
    const auto next = imc::lab::next_reset_after(s_, after);
    if (!next) return;
    reset_timer_.expires_at(at_us(*next));
    reset_timer_.async_wait([this, at = *next](const boost::system::error_code& ec) {
      if (ec) return;
      for (auto& w : live_)
        if (auto c = w.lock(); c && !c->closed()) {
          c->close(true);
          ++counts_.resets;
        }
      arm_reset(at);
    });
  }

  asio::io_context& io_;
  tcp::acceptor acceptor_;
  tcp::endpoint upstream_;
  const Schedule& s_;
  std::uint64_t seed_;
  Counts& counts_;
  asio::steady_timer reset_timer_;
  std::list<std::weak_ptr<Connection>> live_;
};

class UdpProxy {
 public:
  UdpProxy(asio::io_context& io, const udp::endpoint& listen, udp::endpoint upstream,
           const Schedule& s, std::uint64_t seed, Counts& c)
      : io_(io), socket_(io, listen), upstream_(std::move(upstream)), model_(s, seed), counts_(c) {}

  std::uint16_t port() const { return socket_.local_endpoint().port(); }

  void start() {
    socket_.async_receive_from(
        asio::buffer(buffer_), from_, [this](const boost::system::error_code& ec, std::size_t n) {
          if (ec) return;
          ++counts_.datagrams;
          auto bytes =
              std::make_shared<std::vector<std::uint8_t>>(buffer_.begin(), buffer_.begin() + n);
          const auto times = model_.datagram(now_us(), n);
          counts_.lost = model_.lost();
          counts_.duplicated = model_.duplicated();
          for (const std::int64_t t : times) {
            auto timer = std::make_shared<asio::steady_timer>(io_, at_us(t));
            timer->async_wait([this, timer, bytes](const boost::system::error_code& wec) {
              if (wec) return;
              boost::system::error_code ignored;
              socket_.send_to(asio::buffer(*bytes), upstream_, 0, ignored);
              if (!ignored) ++counts_.sent;
            });
          }
          start();
        });
  }

 private:
  asio::io_context& io_;
  udp::socket socket_;
  udp::endpoint upstream_, from_;
  LinkModel model_;
  Counts& counts_;
  std::array<std::uint8_t, 65536> buffer_{};
};

struct Flags {
  std::string mode, listen_host, upstream_host, schedule_text;
  std::uint16_t listen_port = 0, upstream_port = 0;
  std::uint64_t seed = 1;
  double exit_after_s = 0.0;
};

bool split_endpoint(const std::string& text, std::string& host, std::uint16_t& port) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0) return false;
  host = text.substr(0, colon);
  try {
    const unsigned long p = std::stoul(text.substr(colon + 1));
    if (p > 65535) return false;
    port = static_cast<std::uint16_t>(p);
  } catch (...) {
    return false;
  }
  return true;
}

int usage(const std::string& why) {
  std::fprintf(
      stderr,
      "imc-faultproxy: %s\nusage: imc-faultproxy --tcp|--udp LISTEN_HOST:PORT=UPSTREAM_HOST:PORT "
      "[--schedule FILE] [--fault \"FROM UNTIL KIND ARGS\"]... [--seed N] [--exit-after S]\n",
      why.c_str());
  return 2;
}

// 0: parsed; otherwise the exit code (2) after a message.
int parse_flags(int argc, char** argv, Flags& f) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage("'" + a + "' needs a value");
    const std::string v = argv[++i];
    if (a == "--tcp" || a == "--udp") {
      f.mode = a.substr(2);
      const auto eq = v.find('=');
      if (eq == std::string::npos ||
          !split_endpoint(v.substr(0, eq), f.listen_host, f.listen_port) ||
          !split_endpoint(v.substr(eq + 1), f.upstream_host, f.upstream_port))
        return usage("expected LISTEN_HOST:PORT=UPSTREAM_HOST:PORT, got '" + v + "'");
    } else if (a == "--schedule") {
      std::ifstream in(v);
      if (!in) return usage("cannot read '" + v + "'");
      std::ostringstream text;
      text << in.rdbuf();
      f.schedule_text += text.str() + "\n";
    } else if (a == "--fault") {
      f.schedule_text += v + "\n";
    } else if (a == "--seed") {
      f.seed = std::stoull(v);
    } else if (a == "--exit-after") {
      f.exit_after_s = std::stod(v);
    } else {
      return usage("unknown option '" + a + "'");
    }
  }
  return f.mode.empty() ? usage("--tcp or --udp is required") : 0;
}

int run(const Flags& f, const Schedule& schedule) {
  asio::io_context io;
  Counts counts;
  g_start = Clock::now();
  const auto listen_ip = asio::ip::make_address(f.listen_host);
  const auto upstream_ip = asio::ip::make_address(f.upstream_host);
  std::unique_ptr<TcpProxy> tcp_proxy;
  std::unique_ptr<UdpProxy> udp_proxy;
  std::uint16_t port = 0;
  if (f.mode == "tcp") {
    tcp_proxy = std::make_unique<TcpProxy>(io, tcp::endpoint(listen_ip, f.listen_port),
                                           tcp::endpoint(upstream_ip, f.upstream_port), schedule,
                                           f.seed, counts);
    tcp_proxy->start();
    port = tcp_proxy->port();
  } else {
    udp_proxy = std::make_unique<UdpProxy>(io, udp::endpoint(listen_ip, f.listen_port),
                                           udp::endpoint(upstream_ip, f.upstream_port), schedule,
                                           f.seed, counts);
    udp_proxy->start();
    port = udp_proxy->port();
  }
  std::printf("imc-faultproxy: listening on %s:%u (%s)\n", f.listen_host.c_str(), unsigned{port},
              f.mode.c_str());
  std::fflush(stdout);
  asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&io](const boost::system::error_code&, int) { io.stop(); });
  asio::steady_timer exit_timer(io);
  if (f.exit_after_s > 0.0) {
    exit_timer.expires_after(
        std::chrono::microseconds(static_cast<std::int64_t>(f.exit_after_s * 1e6)));
    exit_timer.async_wait([&io](const boost::system::error_code& ec) {
      if (!ec) io.stop();
    });
  }
  io.run();
  if (f.mode == "tcp")
    std::printf(
        "imc-faultproxy: tcp connections=%llu resets=%llu corrupted=%llu chunks=%llu bytes=%llu\n",
        static_cast<unsigned long long>(counts.connections),
        static_cast<unsigned long long>(counts.resets),
        static_cast<unsigned long long>(counts.corrupted),
        static_cast<unsigned long long>(counts.chunks),
        static_cast<unsigned long long>(counts.bytes));
  else
    std::printf("imc-faultproxy: udp datagrams=%llu lost=%llu duplicated=%llu sent=%llu\n",
                static_cast<unsigned long long>(counts.datagrams),
                static_cast<unsigned long long>(counts.lost),
                static_cast<unsigned long long>(counts.duplicated),
                static_cast<unsigned long long>(counts.sent));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Flags f;
  if (const int rc = parse_flags(argc, argv, f); rc != 0) return rc;
  auto schedule = imc::lab::parse_schedule(f.schedule_text, "schedule");
  if (!schedule) {
    std::fprintf(stderr, "imc-faultproxy: %s\n", schedule.error().message().c_str());
    return 2;
  }
  try {
    return run(f, *schedule);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "imc-faultproxy: %s\n", e.what());
    return 1;
  }
}
