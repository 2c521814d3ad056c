#include "master/cli/publish_session.h"

#include <spdlog/spdlog.h>

#if IMC_WITH_NATS
#include "publish/publisher.h"
#include "record/civil_time.h"
#endif

namespace imc::master::cli {

#if IMC_WITH_NATS
struct PublishSession::Impl {
  std::unique_ptr<publish::Publisher> publisher;
  std::unique_ptr<record::CaptureWriter> capture;
  void add(const record::InputEvent& e) {
    if (auto added = capture->add(e); !added) {
      spdlog::warn("publish: capture: {}", added.error().message());
      return;
    }
    publisher->capture_bytes(capture->take_bytes());
  }
};

void PublishSession::finish() {
  if (!impl_->publisher) return;
  impl_->capture->finish();
  impl_->publisher->capture_bytes(impl_->capture->take_bytes());
  const auto stats = impl_->publisher->finish();
  spdlog::info("{}", impl_->publisher->describe(stats));
}

namespace {

// "s" + the session start without separators: s20261217T044501Z.
std::string session_from_start(const record::CivilTime& t) {
  std::string s = "s";
  for (char ch : record::format_utc(t))
    if (ch != '-' && ch != ':') s += ch;
  return s;
}

}  // namespace

base::Result<std::unique_ptr<PublishSession>> attach_publish(const std::string& url,
                                                             const config::Config& config,
                                                             const record::CaptureInfo& info,
                                                             net::LiveMasterOptions& options,
                                                             net::LiveMasterHooks& hooks) {
  const std::string& chosen = url.empty() ? config.publish_nats : url;
  if (chosen.empty()) return std::unique_ptr<PublishSession>{};
  auto target = publish::parse_nats_url(chosen);
  if (!target) return std::move(target).error().within("--publish");
  const std::string session =
      target->session.empty() ? session_from_start(options.session_start) : target->session;
  auto names = publish::stream_names(session);
  if (!names) return std::move(names).error().within("--publish");
  publish::PublisherOptions po;
  po.servers = target->servers;
  po.names = names.value();
  po.replicas = config.publish_replicas;
  auto started = publish::Publisher::start(po);
  if (!started) return std::move(started).error();
  auto impl = std::make_unique<PublishSession::Impl>();
  impl->publisher = std::move(started).value();
  publish::Publisher* p = impl->publisher.get();
  // An empty initial scene: the master's default start scene, as SessionFiles writes it.
  impl->capture = std::make_unique<record::CaptureWriter>(info, std::span<const std::uint8_t>{});
  p->capture_bytes(impl->capture->take_bytes());
  PublishSession::Impl* raw = impl.get();
  auto input_before = std::move(hooks.on_input);
  hooks.on_input = [input_before = std::move(input_before), raw](
                       std::uint64_t tick_us, bool timeout, const std::string& line) {
    if (input_before) input_before(tick_us, timeout, line);
    record::InputEvent e;
    e.time_us = tick_us;
    e.kind = timeout ? record::EventKind::tracking_timeout : record::EventKind::tracking_reply;
    if (!timeout) e.reply = line;
    raw->add(e);
  };
  auto operator_before = std::move(hooks.on_operator);
  hooks.on_operator = [operator_before = std::move(operator_before),
                       raw](const record::InputEvent& e) {
    if (operator_before) operator_before(e);
    raw->add(e);
  };
  spdlog::info("publish: session {} to stream {} (subjects {}, {}) on {}", session, names->stream,
               names->command_subject, names->keyframe_subject, chosen);
  auto before = std::move(hooks.on_command);
  hooks.on_command = [before = std::move(before), p](const protocol::Command& c,
                                                     std::uint64_t post_hash) {
    if (before) before(c, post_hash);
    p->command(c);
  };
  hooks.on_keyframe = [p](const protocol::Bytes& blob, std::uint64_t seq) {
    p->keyframe(blob, seq);
  };
  hooks.keyframe_wanted = [p] { return p->keyframe_wanted(); };
  options.keyframe_interval_ms = static_cast<int>(config.publish_keyframe_interval_s * 1000.0);
  return std::make_unique<PublishSession>(std::move(impl));
}
#else
struct PublishSession::Impl {};

void PublishSession::finish() {}

base::Result<std::unique_ptr<PublishSession>> attach_publish(const std::string& url,
                                                             const config::Config& config,
                                                             const record::CaptureInfo&,
                                                             net::LiveMasterOptions&,
                                                             net::LiveMasterHooks&) {
  if (url.empty() && config.publish_nats.empty()) return std::unique_ptr<PublishSession>{};
  return base::Error(base::ErrorKind::unsupported, "--publish", {},
                     "this build has no NATS JetStream (built without libnats)");
}
#endif

PublishSession::PublishSession(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PublishSession::~PublishSession() = default;
PublishSession::PublishSession(PublishSession&&) noexcept = default;

}  // namespace imc::master::cli
