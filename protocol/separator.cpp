#include "protocol/separator.h"

#include "protocol/bytes.h"

namespace imc::protocol {

using base::ErrorKind;

void append_segment(std::vector<std::uint8_t>& merged, std::uint32_t sender,
                    std::span<const std::uint8_t> data) {
  merged.push_back(static_cast<std::uint8_t>(Category::separator));
  put_u32(merged, sender);
  put_u32(merged, static_cast<std::uint32_t>(data.size()));
  merged.insert(merged.end(), data.begin(), data.end());
}

void SeparatedStreamDecoder::feed(std::span<const std::uint8_t> merged) {
  if (failed_) return;
  if (head_ > 0 && head_ >= pending_.size() / 2) {
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
  pending_.insert(pending_.end(), merged.begin(), merged.end());
}

SeparatedStreamDecoder::SenderState* SeparatedStreamDecoder::sender_state(std::uint32_t sender) {
  auto it = senders_.find(sender);
  if (it != senders_.end()) return &it->second;
  if (senders_.size() >= limits_.max_senders) return nullptr;
  return &senders_.emplace(sender, SenderState{FrameDecoder(limits_), 0, false, 0}).first->second;
}

std::optional<SenderEvent> SeparatedStreamDecoder::next() {
  while (!failed_) {
    if (in_segment_) {
      SenderState* s = sender_state(sender_);
      // Move what is here of the segment into the sender's decoder, then pull a frame.
      const std::size_t avail = pending_.size() - head_;
      const std::size_t take = std::min<std::size_t>(avail, segment_left_);
      if (s == nullptr || s->skipping) {
        counters_.dropped_bytes += take;
      } else if (take > 0) {
        s->frames.feed({pending_.data() + head_, take});
      }
      if (s != nullptr) s->stream_offset += take;
      head_ += take;
      merged_offset_ += take;
      segment_left_ -= static_cast<std::uint32_t>(take);
      if (s != nullptr && !s->skipping) {
        if (std::optional<base::Result<Frame>> f = s->frames.next()) {
          if (f->ok()) {
            ++counters_.frames;
          } else {
            ++counters_.errors;
            counters_.dropped_bytes += s->frames.dropped_bytes() - s->drops_counted;
            s->drops_counted = s->frames.dropped_bytes();
            s->skipping = true;  // the rest of this segment is lost, nothing more
          }
          return SenderEvent{sender_, std::move(*f)};
        }
      }
      if (segment_left_ > 0) return std::nullopt;  // wait for the rest of the segment
      in_segment_ = false;
      if (s != nullptr && s->skipping) {
        s->skipping = false;
        s->frames.reset(s->stream_offset);  // resume at this sender's next segment
      }
      continue;
    }
    if (pending_.size() - head_ < kSeparatorBytes) return std::nullopt;
    const std::uint8_t* p = pending_.data() + head_;
    if (p[0] != static_cast<std::uint8_t>(Category::separator)) {
      failed_ = true;
      ++counters_.errors;
      return SenderEvent{0xFFFFFFFFu, base::Error{ErrorKind::bad_value, "separator",
                                                  base::at_offset(merged_offset_), "marker", "0",
                                                  std::to_string(p[0])}};
    }
    sender_ = load_u32(p + 1);
    segment_left_ = load_u32(p + 5);
    head_ += kSeparatorBytes;
    merged_offset_ += kSeparatorBytes;
    in_segment_ = true;
    ++counters_.segments;
    if (sender_state(sender_) == nullptr) {
      ++counters_.errors;
      return SenderEvent{sender_, base::Error{ErrorKind::over_limit, "separator",
                                              base::at_offset(merged_offset_ - kSeparatorBytes),
                                              "senders", std::to_string(limits_.max_senders),
                                              std::to_string(senders_.size() + 1)}};
    }
  }
  return std::nullopt;
}

}  // namespace imc::protocol
