#include "record/command_log.h"

#include "protocol/bytes.h"

namespace imc::record {

using base::ErrorKind;

namespace {

constexpr std::uint32_t kMinEntryBytes = 20;  // u64 seq, u64 post_hash, u32 length

protocol::Limits payload_limits() {
  protocol::Limits l;
  l.max_string_bytes = kMaxChunkBytes;
  l.max_blob_bytes = kMaxChunkBytes;
  l.max_list_items = kMaxChunkBytes / kMinEntryBytes;
  return l;
}

base::Error writer_error(std::uint64_t seq, std::string field, std::string expected,
                         std::string got) {
  return base::Error{ErrorKind::bad_value,
                     "command log seq " + std::to_string(seq),
                     {},
                     std::move(field),
                     std::move(expected),
                     std::move(got)};
}

}  // namespace

base::Status check_link(std::uint64_t last_seq, std::uint64_t last_hash,
                        const protocol::Command& next) {
  auto broken = [](std::string field, std::string expected, std::string got) {
    return base::Error{ErrorKind::bad_value, "", {}, std::move(field), std::move(expected),
                       std::move(got)};
  };
  if (protocol::sequence_number(next) != last_seq + 1) {
    return broken("seq", std::to_string(last_seq + 1),
                  std::to_string(protocol::sequence_number(next)));
  }
  if (protocol::pre_state_hash(next) != last_hash) {
    return broken("pre_state_hash", protocol::hex64(last_hash),
                  protocol::hex64(protocol::pre_state_hash(next)));
  }
  return base::Ok{};
}

base::Status check_chain(const CommandLog& log) {
  std::uint64_t seq = 0, hash = log.initial_hash;
  for (std::size_t i = 0; i < log.entries.size(); ++i) {
    if (auto s = check_link(seq, hash, log.entries[i].command); !s) {
      base::Error e = s.error();
      e.set_context("command log entry " + std::to_string(i));
      return e;
    }
    seq = log.entries[i].seq();
    hash = log.entries[i].post_hash;
  }
  return base::Ok{};
}

CommandLogWriter::CommandLogWriter(std::string session_name, std::uint64_t initial_hash,
                                   std::uint32_t commands_per_chunk)
    : chunks_(kCommandLogMagic, kCommandLogVersion),
      commands_(kCommandsChunk, commands_per_chunk),
      last_hash_(initial_hash) {
  Bytes payload;
  protocol::Writer w(payload);
  w.string("session_name", session_name);
  w.u64("initial_hash", initial_hash);
  chunks_.add(kLogHeaderChunk, payload);
}

CommandLogWriter::CommandLogWriter(ChunkWriter chunks, std::uint32_t commands_per_chunk,
                                   std::uint64_t last_seq, std::uint64_t last_hash)
    : chunks_(std::move(chunks)),
      commands_(kCommandsChunk, commands_per_chunk),
      last_seq_(last_seq),
      last_hash_(last_hash) {}

CommandLogWriter CommandLogWriter::continuing(std::uint32_t chunks, std::uint64_t bytes,
                                              std::uint64_t last_seq, std::uint64_t last_hash,
                                              std::uint32_t commands_per_chunk) {
  return CommandLogWriter(ChunkWriter::continuing(chunks, bytes), commands_per_chunk, last_seq,
                          last_hash);
}

base::Status CommandLogWriter::add(const protocol::Command& command, std::uint64_t post_hash) {
  const std::uint64_t seq = last_seq_ + 1;
  if (finished_) return writer_error(seq, "state", "an open log", "add() after finish()");
  if (!protocol::is_replicated(command)) {
    return writer_error(seq, "command", "a replicated command",
                        std::string(protocol::command_name(command)));
  }
  if (auto s = check_link(last_seq_, last_hash_, command); !s) {
    const base::Error& e = s.error();
    return writer_error(seq, e.field(), e.expected(), e.got());
  }
  Bytes& records = commands_.records();
  protocol::put_u64(records, seq);
  protocol::put_u64(records, post_hash);
  const Bytes encoded = protocol::encode(command);
  protocol::put_u32(records, static_cast<std::uint32_t>(encoded.size()));
  records.insert(records.end(), encoded.begin(), encoded.end());
  last_seq_ = seq;
  last_hash_ = post_hash;
  commands_.added(chunks_);
  return base::Ok{};
}

base::Status CommandLogWriter::add_keyframe(std::uint64_t hash,
                                            std::span<const std::uint8_t> scene) {
  if (finished_)
    return writer_error(last_seq_, "state", "an open log", "add_keyframe() after finish()");
  if (hash != last_hash_) {
    return writer_error(last_seq_, "keyframe hash", protocol::hex64(last_hash_),
                        protocol::hex64(hash));
  }
  commands_.flush(chunks_);
  Bytes payload;
  protocol::put_u64(payload, last_seq_);
  protocol::put_u64(payload, hash);
  payload.insert(payload.end(), scene.begin(), scene.end());
  chunks_.add(kKeyframeChunk, payload);
  return base::Ok{};
}

void CommandLogWriter::finish() {
  if (finished_) return;
  commands_.flush(chunks_);
  Bytes payload;
  protocol::put_u64(payload, last_seq_);
  protocol::put_u64(payload, last_hash_);
  chunks_.add(kEndChunk, payload);
  finished_ = true;
}

Bytes encode_command_log(const CommandLog& log) {
  CommandLogWriter w(log.session_name, log.initial_hash);
  std::size_t k = 0;
  auto keyframes_at = [&](std::uint64_t seq) {
    for (; k < log.keyframes.size() && log.keyframes[k].seq == seq; ++k) {
      (void)w.add_keyframe(log.keyframes[k].hash, log.keyframes[k].scene);
    }
  };
  keyframes_at(0);
  for (const LogEntry& e : log.entries) {
    if (!w.add(e.command, e.post_hash)) break;  // a malformed value is the caller's bug
    keyframes_at(e.seq());
  }
  w.finish();
  return w.take_bytes();
}

CommandLogRead read_command_log(std::span<const std::uint8_t> file) {
  CommandLogRead out;
  CommandLog& log = out.log;
  ChunkReader chunks(file, kCommandLogMagic, kCommandLogVersion, "command log");
  std::uint64_t last_seq = 0, last_hash = 0;
  bool ended = false;
  auto stop = [&](base::Error e) {
    out.error = std::move(e);
    out.ended = ended;
    return out;
  };
  while (true) {
    auto next = chunks.next();
    if (!next) return stop(next.error());
    if (!next.value()) break;
    const Chunk& c = *next.value();
    auto wrong = [&](std::string field, std::string expected, std::string got) {
      return chunk_error("command log", c.index, c.offset, ErrorKind::bad_value, std::move(field),
                         std::move(expected), std::move(got));
    };
    if (ended) return stop(wrong("type", "the end of the file", chunk_type_name(c.type)));
    if ((c.index == 0) != (c.type == kLogHeaderChunk)) {
      return stop(wrong("type",
                        c.index == 0 ? chunk_type_name(kLogHeaderChunk) : "CMDS, SNAP or END.",
                        chunk_type_name(c.type)));
    }
    const std::string where = "command log chunk " + std::to_string(c.index) + " payload";
    protocol::Reader r(c.payload, where, 0, payload_limits());
    if (c.type == kLogHeaderChunk) {
      r.string("session_name", log.session_name);
      r.u64("initial_hash", log.initial_hash);
      if (r.ok() && r.expect_end("header")) {
        last_hash = log.initial_hash;
        out.has_header = true;
      }
    } else if (c.type == kCommandsChunk) {
      std::uint32_t n = 0;
      r.count("commands", n, kMinEntryBytes);
      for (std::uint32_t i = 0; i < n && r.ok(); ++i) {
        LogEntry e;
        const std::uint64_t at = r.offset();
        std::uint64_t stored_seq = 0;
        Bytes encoded;
        r.u64("seq", stored_seq);
        r.u64("post_hash", e.post_hash);
        r.blob("command", encoded);
        if (!r.ok()) break;
        const std::uint64_t body = r.offset() - encoded.size();
        auto decoded =
            protocol::decode(encoded, protocol::DecodeOptions{{}, protocol::Peer::server, body});
        if (!decoded) return stop(nested_error(decoded.error(), where, "command"));
        e.command = std::move(decoded.value());
        auto chain = [&](std::string field, std::string expected, std::string got) {
          r.fail_at(at, ErrorKind::bad_value, "entry " + std::to_string(i) + " " + field, expected,
                    got);
        };
        if (stored_seq != last_seq + 1) {
          chain("seq", std::to_string(last_seq + 1), std::to_string(stored_seq));
        } else if (auto link = check_link(last_seq, last_hash, e.command); !link) {
          const base::Error& le = link.error();
          chain(le.field() == "seq" ? "command seq" : le.field(), le.expected(), le.got());
        }
        if (!r.ok()) break;
        last_seq = stored_seq;
        last_hash = e.post_hash;
        log.entries.push_back(std::move(e));
      }
      if (r.ok()) r.expect_end("commands");
    } else if (c.type == kKeyframeChunk) {
      Keyframe k;
      r.u64("seq", k.seq);
      r.u64("hash", k.hash);
      if (r.ok()) {
        if (k.seq != last_seq)
          return stop(wrong("keyframe seq", std::to_string(last_seq), std::to_string(k.seq)));
        if (k.hash != last_hash) {
          return stop(wrong("keyframe hash", protocol::hex64(last_hash), protocol::hex64(k.hash)));
        }
        k.scene.assign(c.payload.begin() + 16, c.payload.end());
        log.keyframes.push_back(std::move(k));
      }
    } else if (c.type == kEndChunk) {
      std::uint64_t seq = 0, hash = 0;
      r.u64("last_seq", seq);
      r.u64("last_hash", hash);
      if (r.ok() && r.expect_end("end chunk")) {
        if (seq != last_seq)
          return stop(wrong("last_seq", std::to_string(last_seq), std::to_string(seq)));
        if (hash != last_hash)
          return stop(wrong("last_hash", protocol::hex64(last_hash), protocol::hex64(hash)));
        ended = true;
      }
    } else {
      return stop(wrong("type", "CMDS, SNAP or END.", chunk_type_name(c.type)));
    }
    if (!r.ok()) return stop(r.error());
    if (ended) continue;  // the END. chunk is not part of what a continuing writer keeps
    out.intact_chunks = c.index + 1;
    out.intact_bytes = chunks.offset();
    out.intact_entries = log.entries.size();
  }
  out.ended = ended;
  if (!ended) {
    return stop(chunk_error("command log", chunks.chunks_read(), chunks.offset(),
                            ErrorKind::truncated_header, "chunk header",
                            std::to_string(kChunkHeaderBytes), "0"));
  }
  return out;
}

const Keyframe* keyframe_before(const CommandLog& log, std::uint64_t seq) {
  const Keyframe* best = nullptr;
  for (const Keyframe& k : log.keyframes) {
    if (k.seq < seq) best = &k;
  }
  return best;
}

}  // namespace imc::record
