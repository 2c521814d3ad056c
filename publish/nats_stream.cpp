#include "publish/nats_stream.h"

#include <nats/nats.h>

#include <mutex>

#include "publish/nats_impl.h"

namespace imc::publish {

namespace {

base::Error bad_url(const std::string& url, const std::string& why) {
  return base::Error(base::ErrorKind::syntax, "NATS URL '" + url + "'", {}, why);
}

// nats_Open once per process; the library's threads live until exit.
void open_library() {
  static std::once_flag once;
  std::call_once(once, [] { (void)nats_Open(-1); });
}

}  // namespace

base::Result<StreamNames> stream_names(const std::string& session) {
  const bool ok = !session.empty() && session.size() <= 64 &&
                  session.find_first_not_of(
                      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                      "0123456789_-") == std::string::npos;
  if (!ok) {
    return base::Error(base::ErrorKind::invalid_argument, "session name '" + session + "'", {},
                       "expected 1 to 64 of A-Z a-z 0-9 _ -");
  }
  return StreamNames{session, "IMC_" + session, "imc." + session + ".cmd",
                     "imc." + session + ".key", "imc." + session + ".capture"};
}

base::Result<NatsTarget> parse_nats_url(const std::string& url) {
  NatsTarget t;
  std::string rest = url;
  // The session is the path after the last server's host:port.
  const std::size_t scheme = rest.rfind("://");
  if (scheme == std::string::npos) return bad_url(url, "expected nats://HOST:PORT[/SESSION]");
  const std::size_t slash = rest.find('/', scheme + 3);
  if (slash != std::string::npos) {
    t.session = rest.substr(slash + 1);
    rest.resize(slash);
    if (auto names = stream_names(t.session); !names) return std::move(names).error();
  }
  std::size_t start = 0;
  while (start <= rest.size()) {
    std::size_t comma = rest.find(',', start);
    if (comma == std::string::npos) comma = rest.size();
    const std::string server = rest.substr(start, comma - start);
    if (server.rfind("nats://", 0) != 0 || server.size() <= 7) {
      return bad_url(url, "expected nats://HOST:PORT, got '" + server + "'");
    }
    t.servers.push_back(server);
    start = comma + 1;
  }
  return t;
}

base::Error nats_error(const std::string& what, natsStatus s, jsErrCode code) {
  std::string text = natsStatus_GetText(s);
  if (code != 0) text += " (JetStream error " + std::to_string(static_cast<int>(code)) + ")";
  return base::Error(base::ErrorKind::io, what, {}, text);
}

NatsLink::Impl::~Impl() {
  if (js != nullptr) jsCtx_Destroy(js);
  if (connection != nullptr) {
    natsConnection_Close(connection);
    natsConnection_Destroy(connection);
  }
  if (options != nullptr) natsOptions_Destroy(options);
}

NatsLink::NatsLink(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
NatsLink::~NatsLink() = default;

bool NatsLink::connected() const {
  return natsConnection_Status(impl_->connection) == NATS_CONN_STATUS_CONNECTED;
}

base::Result<std::unique_ptr<NatsLink>> NatsLink::connect(const std::vector<std::string>& servers,
                                                          bool retry_first,
                                                          const std::string& name) {
  open_library();
  auto impl = std::make_unique<Impl>();
  std::vector<const char*> urls;
  for (const auto& s : servers) urls.push_back(s.c_str());
  natsStatus s = natsOptions_Create(&impl->options);
  if (s == NATS_OK)
    s = natsOptions_SetServers(impl->options, urls.data(), static_cast<int>(urls.size()));
  if (s == NATS_OK) s = natsOptions_SetName(impl->options, name.c_str());
  // The servers in the order given (the first is the one to use while it is up).
  if (s == NATS_OK) s = natsOptions_SetNoRandomize(impl->options, true);
  if (s == NATS_OK) s = natsOptions_SetMaxReconnect(impl->options, -1);  // forever
  if (s == NATS_OK) s = natsOptions_SetReconnectWait(impl->options, 200);
  if (s == NATS_OK) s = natsOptions_SetTimeout(impl->options, 2000);
  // While disconnected, publishes wait in a buffer of this size, then fail fast.
  if (s == NATS_OK) s = natsOptions_SetReconnectBufSize(impl->options, 8 << 20);
  // With a callback the first connect returns at once (NATS_NOT_YET_CONNECTED) and
  // goes on in the background; without one it would block until a server answers.
  if (s == NATS_OK && retry_first)
    s = natsOptions_SetRetryOnFailedConnect(
        impl->options, true, [](natsConnection*, void*) {}, nullptr);
  if (s != NATS_OK) return nats_error("NATS options", s);
  s = natsConnection_Connect(&impl->connection, impl->options);
  if (s != NATS_OK && !(retry_first && s == NATS_NOT_YET_CONNECTED)) {
    return nats_error("connecting to " + servers.front(), s);
  }
  s = natsConnection_JetStream(&impl->js, impl->connection, nullptr);
  if (s != NATS_OK) return nats_error("JetStream context", s);
  return std::unique_ptr<NatsLink>(new NatsLink(std::move(impl)));
}

base::Status ensure_stream(NatsLink& link, const StreamNames& names, int replicas, int timeout_ms) {
  jsOptions jo;
  jsOptions_Init(&jo);
  jo.Wait = timeout_ms;
  jsStreamInfo* info = nullptr;
  jsErrCode code = static_cast<jsErrCode>(0);
  natsStatus s = js_GetStreamInfo(&info, link.impl().js, names.stream.c_str(), &jo, &code);
  if (s == NATS_OK) {
    jsStreamInfo_Destroy(info);
    return base::Ok{};
  }
  jsStreamConfig cfg;
  jsStreamConfig_Init(&cfg);
  const std::string subjects = "imc." + names.session + ".>";
  const char* subject_list[] = {subjects.c_str()};
  cfg.Name = names.stream.c_str();
  cfg.Subjects = subject_list;
  cfg.SubjectsLen = 1;
  cfg.Storage = js_FileStorage;
  cfg.Replicas = replicas;
  cfg.Duplicates = static_cast<int64_t>(10) * 60 * 1000 * 1000 * 1000;  // 10 min, in ns
  code = static_cast<jsErrCode>(0);
  s = js_AddStream(&info, link.impl().js, &cfg, &jo, &code);
  if (s != NATS_OK) return nats_error("creating stream " + names.stream, s, code);
  jsStreamInfo_Destroy(info);
  return base::Ok{};
}

}  // namespace imc::publish
