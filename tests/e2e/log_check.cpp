// imc-e2e-logcheck LOG: the in-process reference for the end-to-end tests. Reads a command
// log written by `imc-master --command-log`, applies every command to a fresh Scene with
// the same Scene::apply the replicas run, checks each post hash against the log, and
// prints `final seq=<N> hash=<hex>` (to compare with the nine processes' lines) and one
// `commands NAME=count ...` line. Exit 0 ok, 1 a hash differs, 2 usage, 3 damaged log.
#include <cstdio>
#include <map>
#include <string>

#include "protocol/bytes.h"
#include "record/command_log.h"
#include "record/file_io.h"
#include "replica/scene.h"

int main(int argc, char** argv) {
  using namespace imc;
  if (argc != 2) {
    std::fprintf(stderr, "usage: imc-e2e-logcheck COMMAND_LOG\n");
    return 2;
  }
  auto bytes = imc::record::read_file(argv[1]);
  if (!bytes) {
    std::fprintf(stderr, "%s\n", bytes.error().message().c_str());
    return 2;
  }
  const auto read = imc::record::read_command_log(bytes.value());
  if (!read.complete()) {
    std::fprintf(stderr, "%s: %s\n", argv[1], read.error->message().c_str());
    return 3;
  }
  replica::Scene scene;
  if (scene.hash() != read.log.initial_hash) {
    std::fprintf(stderr, "initial hash %s != log's %s\n", protocol::hex64(scene.hash()).c_str(),
                 protocol::hex64(read.log.initial_hash).c_str());
    return 1;
  }
  std::map<std::string, std::uint64_t> counts;
  for (const auto& e : read.log.entries) {
    const auto applied = scene.apply(e.command);
    if (!applied) {
      std::fprintf(stderr, "seq %llu refused: %s\n", static_cast<unsigned long long>(e.seq()),
                   applied.rejection().message().c_str());
      return 1;
    }
    if (scene.hash() != e.post_hash) {
      std::fprintf(stderr, "seq %llu: hash %s != log's %s\n",
                   static_cast<unsigned long long>(e.seq()), protocol::hex64(scene.hash()).c_str(),
                   protocol::hex64(e.post_hash).c_str());
      return 1;
    }
    ++counts[std::string(protocol::command_name(e.command))];
  }
  // The `final` line: the content hash, as the programs print it (no undo history).
  std::printf("final seq=%llu hash=%s\n", static_cast<unsigned long long>(scene.last_seq()),
              protocol::hex64(scene.content_hash()).c_str());
  std::string line = "commands";
  for (const auto& [name, n] : counts) line += " " + name + "=" + std::to_string(n);
  std::printf("%s\n", line.c_str());
  return 0;
}
