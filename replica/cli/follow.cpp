#include "replica/cli/follow.h"

#include <spdlog/spdlog.h>

#include <cstdio>

#if IMC_WITH_NATS
#include "publish/follower.h"
#endif

namespace imc::replica::cli {

#if IMC_WITH_NATS
int follow_main(const FollowFlags& flags) {
  auto target = publish::parse_nats_url(flags.url);
  if (!target) {
    std::fprintf(stderr, "imc-replica: --follow: %s\n", target.error().message().c_str());
    return 2;
  }
  if (target->session.empty()) {
    std::fprintf(stderr, "imc-replica: --follow: name the session: nats://HOST:PORT/SESSION\n");
    return 2;
  }
  publish::FollowOptions o;
  o.servers = target->servers;
  o.names = publish::stream_names(target->session).value();
  o.exit_after_s = flags.exit_after_s;
  o.corrupt_first_keyframe = flags.corrupt_keyframe;
  o.on_frame = flags.on_frame;
  o.on_applied = flags.on_applied;
  const auto ran = publish::run_follow(o);
  if (!ran) {
    std::fprintf(stderr, "imc-replica: %s\n", ran.error().message().c_str());
    return 1;
  }
  std::printf("%s\n", publish::final_line(ran.value()).c_str());
  if (flags.json) std::printf("%s\n", publish::json_report(ran.value()).c_str());
  std::fflush(stdout);
  return 0;
}
#else
int follow_main(const FollowFlags&) {
  std::fprintf(stderr,
               "imc-replica: --follow: this build has no NATS JetStream (built without libnats)\n");
  return 2;
}
#endif

}  // namespace imc::replica::cli
