// Helpers for the loopback transport tests: run an io_context until a condition holds
// (bounded by a deadline, so a broken transport fails the test instead of hanging).
#pragma once

#include <boost/asio/io_context.hpp>

#include <chrono>
#include <functional>

namespace imc::protocol::net::test {

// Runs handlers until `done()` is true; false when `limit` passes first.
inline bool run_until(boost::asio::io_context& io, const std::function<bool()>& done,
                      std::chrono::milliseconds limit = std::chrono::milliseconds(5000)) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    if (io.stopped()) io.restart();
    io.run_one_for(std::chrono::milliseconds(5));
  }
  return true;
}

// Runs every handler that is ready now, without waiting.
inline void drain(boost::asio::io_context& io) {
  if (io.stopped()) io.restart();
  io.poll();
}

}  // namespace imc::protocol::net::test
