#include "master/net/dtrack_receiver.h"

#include <optional>

#include "protocol/net/shared_bytes.h"

namespace imc::master::net {

DtrackReceiver::DtrackReceiver(boost::asio::io_context& io, DtrackReceiverOptions options,
                               DtrackReceiverHandlers handlers)
    : options_(std::move(options)),
      handlers_(std::move(handlers)),
      input_(options_.input),
      socket_(io, [this](std::span<const std::uint8_t> bytes, const std::string& sender) {
        on_datagram(bytes, sender);
      }) {}

base::Status DtrackReceiver::open() {
  std::optional<std::string> group;
  if (!options_.multicast.empty()) group = options_.multicast;
  auto opened = socket_.open(options_.address, options_.port, group, options_.multicast_interface);
  if (!opened) return std::move(opened).error().within("dtrack");
  log("dtrack: receiving on " + describe());
  return base::Ok{};
}

void DtrackReceiver::stop() {
  started_ = false;
  socket_.close();
}

std::string DtrackReceiver::describe() const {
  std::string text = options_.address + ":" + std::to_string(port());
  if (!options_.multicast.empty()) text += " (multicast group " + options_.multicast + ")";
  return text;
}

void DtrackReceiver::report(const std::string& what) {
  ++reports_;
  if (reports_ <= options_.log_first) {
    log(what.rfind("dtrack", 0) == 0 ? what : "dtrack: " + what);
  } else if (reports_ % 1000 == 0) {
    const auto& s = input_.stats();
    log("dtrack: " + std::to_string(reports_) + " problems so far (" +
        std::to_string(s.malformed_lines) + " malformed lines, " + std::to_string(s.late) +
        " late, " + std::to_string(s.duplicates) + " duplicated, " + std::to_string(s.refused) +
        " refused, " + std::to_string(s.no_frame_counter) +
        " without frame counter); latest: " + what);
  }
}

void DtrackReceiver::on_datagram(std::span<const std::uint8_t> bytes, const std::string& sender) {
  if (!started_) {
    ++stats_.before_start;
    return;
  }
  DtrackFeed fed = input_.feed(protocol::net::as_text(bytes));
  stats_.input = input_.stats();
  for (const auto& problem : fed.problems) report(problem.message() + " (from " + sender + ")");
  switch (fed.verdict) {
    case DtrackVerdict::accepted:
      if (handlers_.on_frame)
        handlers_.on_frame(fed.input->time_us, fed.input->line, fed.input->frame);
      if (handlers_.on_tool)
        for (const room::ToolId tool : fed.input->tools) handlers_.on_tool(tool);
      return;
    case DtrackVerdict::refused:
      return;  // its reason is among the problems
    case DtrackVerdict::no_frame_counter:
      report("datagram without a frame counter dropped (from " + sender + ")");
      return;
    case DtrackVerdict::duplicate:
    case DtrackVerdict::late:
      report("frame " + std::to_string(fed.frame_counter.value_or(0)) + ": " +
             verdict_name(fed.verdict) + " datagram dropped (from " + sender + ")");
      return;
  }
}

}  // namespace imc::master::net
