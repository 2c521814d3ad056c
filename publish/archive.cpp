#include "publish/archive.h"

#include "publish/nats_impl.h"
#include "publish/nats_stream.h"

namespace imc::publish {

namespace {

struct SubGuard {
  natsSubscription* s = nullptr;
  ~SubGuard() {
    if (s != nullptr) {
      natsSubscription_Unsubscribe(s);
      natsSubscription_Destroy(s);
    }
  }
};

}  // namespace

base::Result<protocol::Bytes> fetch_capture(const std::string& url) {
  auto target = parse_nats_url(url);
  if (!target) return std::move(target).error();
  if (target->session.empty()) {
    return base::Error(base::ErrorKind::invalid_argument, url, {},
                       "name the session: nats://HOST:PORT/SESSION");
  }
  const StreamNames names = stream_names(target->session).value();
  auto link = NatsLink::connect(target->servers, false, "imc-replay");
  if (!link) return std::move(link).error();
  auto* js = link.value()->impl().js;
  jsStreamInfo* info = nullptr;
  jsErrCode code = static_cast<jsErrCode>(0);
  natsStatus s = js_GetStreamInfo(&info, js, names.stream.c_str(), nullptr, &code);
  if (s != NATS_OK) return nats_error(url + ": no session '" + names.session + "'", s, code);
  jsStreamInfo_Destroy(info);
  jsSubOptions so;
  jsSubOptions_Init(&so);
  so.Stream = names.stream.c_str();
  so.Ordered = true;
  so.Config.DeliverPolicy = js_DeliverAll;
  SubGuard sub;
  s = js_SubscribeSync(&sub.s, js, names.capture_subject.c_str(), nullptr, &so, &code);
  if (s != NATS_OK) return nats_error(url + ": subscribing to the capture", s, code);
  protocol::Bytes bytes;
  for (;;) {
    natsMsg* m = nullptr;
    s = natsSubscription_NextMsg(&m, sub.s, 2000);
    if (s == NATS_TIMEOUT && bytes.empty()) {
      return base::Error(base::ErrorKind::io, url, {},
                         "the session has no capture (" + names.capture_subject + " is empty)");
    }
    if (s != NATS_OK) return nats_error(url + ": reading the capture", s);
    const auto* data = reinterpret_cast<const std::uint8_t*>(natsMsg_GetData(m));
    bytes.insert(bytes.end(), data, data + natsMsg_GetDataLength(m));
    jsMsgMetaData* meta = nullptr;
    std::uint64_t pending = 1;
    if (natsMsg_GetMetaData(&meta, m) == NATS_OK) {
      pending = meta->NumPending;
      jsMsgMetaData_Destroy(meta);
    }
    natsMsg_Destroy(m);
    if (pending == 0) return bytes;  // the last stored piece
  }
}

}  // namespace imc::publish
