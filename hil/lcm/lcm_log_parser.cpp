#include "netrec/lcmlog/lcm_log_parser.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace netrec::lcmlog {
namespace {
uint32_t be32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}
int64_t be64(const uint8_t* p) {
  return static_cast<int64_t>((uint64_t{be32(p)} << 32) | uint64_t{be32(p + 4)});
}
constexpr size_t kMaxErrorSamples = 16;
}  // namespace

void LcmLogParser::note_error(uint64_t offset, const std::string& what) {
  if (stats_.error_samples.size() < kMaxErrorSamples) {
    stats_.error_samples.push_back("offset " + std::to_string(offset) + ": " + what);
  }
}

void LcmLogParser::feed(std::span<const uint8_t> bytes, std::vector<LcmLogEvent>& out) {
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
  while (buf_.size() - pos_ >= kHeaderBytes) {
    const uint8_t* h = buf_.data() + pos_;
    const uint64_t offset = buf_offset_ + pos_;
    const uint32_t sync = be32(h);
    const uint32_t chan_len = be32(h + 20);
    const uint32_t data_len = be32(h + 24);
    const char* bad = nullptr;
    if (sync != kSyncWord) {
      bad = "no sync word";
    } else if (chan_len == 0 || chan_len > kMaxChannelBytes) {
      bad = "implausible channel length";
    } else if (data_len > kMaxDataBytes) {
      bad = "implausible data length";
    }
    if (bad != nullptr) {
      if (!skipping_) {
        ++stats_.resyncs;
        note_error(offset, std::string(bad) + ", resynchronizing");
        skipping_ = true;
      }
      ++pos_;
      ++stats_.skipped_bytes;
      continue;
    }
    const size_t total = kHeaderBytes + chan_len + data_len;
    if (buf_.size() - pos_ < total) break;  // wait for more bytes
    skipping_ = false;
    LcmLogEvent ev;
    ev.event_number = be64(h + 4);
    ev.timestamp_us = be64(h + 12);
    ev.channel.assign(reinterpret_cast<const char*>(h + kHeaderBytes), chan_len);
    ev.data.assign(h + kHeaderBytes + chan_len, h + total);
    ev.file_offset = offset;
    out.push_back(std::move(ev));
    pos_ += total;
    ++stats_.events;
    stats_.bytes_consumed += total;
  }
  // Compact so the buffer holds at most one partial event.
  if (pos_ > 0) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos_));
    buf_offset_ += pos_;
    pos_ = 0;
  }
}

void LcmLogParser::finish() {
  if (buf_.empty()) return;
  // A cut-off event starts with the sync word, or with a prefix of it when the cut fell inside.
  static constexpr uint8_t kSyncBytes[4] = {0xED, 0xA1, 0xDA, 0x01};
  bool header_ok = true;
  for (size_t i = 0; i < buf_.size() && i < 4; ++i) header_ok = header_ok && buf_[i] == kSyncBytes[i];
  if (header_ok) {
    stats_.truncated = true;
    stats_.truncated_offset = buf_offset_;
    note_error(buf_offset_, "event truncated by end of file (" + std::to_string(buf_.size()) +
                                " bytes present)");
  } else {
    stats_.skipped_bytes += buf_.size();
    note_error(buf_offset_, "trailing bytes without a sync word");
  }
  buf_offset_ += buf_.size();
  buf_.clear();
}

LcmLogFile read_lcm_log(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open LCM log");
  LcmLogParser p;
  LcmLogFile r;
  std::vector<uint8_t> chunk(1 << 16);
  while (f) {
    f.read(reinterpret_cast<char*>(chunk.data()), static_cast<std::streamsize>(chunk.size()));
    const auto n = static_cast<size_t>(f.gcount());
    if (n == 0) break;
    p.feed(std::span<const uint8_t>(chunk.data(), n), r.events);
  }
  p.finish();
  r.stats = p.stats();
  return r;
}

}  // namespace netrec::lcmlog
