#include "netrec/lcmlog/lcm_log_writer.h"

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <unistd.h>
#include <vector>

#include "netrec/lcmlog/lcm_log_event.h"
#include "netrec/lcmlog/write_behind.h"

namespace netrec::lcmlog {
namespace {
void put32(std::vector<uint8_t>& b, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<uint8_t>(v >> s));
}
void put64(std::vector<uint8_t>& b, int64_t v) {
  const auto u = static_cast<uint64_t>(v);
  put32(b, static_cast<uint32_t>(u >> 32));
  put32(b, static_cast<uint32_t>(u));
}
}  // namespace

LcmLogWriter::LcmLogWriter(const std::string& path, LcmLogWriterPolicy policy)
    : path_(path), policy_(policy) {
  if (!policy_.group_commit) policy_.write_behind = nullptr;  // every append() is acknowledged as it returns
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot create LCM log: " + std::strerror(errno));
}

LcmLogWriter::~LcmLogWriter() {
  try {
    close();
  } catch (...) {
    // Destructors must not throw; the error was already unrecoverable.
  }
}

int64_t LcmLogWriter::append(const std::string& channel, std::span<const uint8_t> data,
                             int64_t timestamp_us) {
  if (fd_ < 0) throw std::runtime_error(path_ + ": append after close");
  if (channel.empty() || channel.size() > kMaxChannelBytes) {
    throw std::runtime_error(path_ + ": invalid channel name '" + channel + "'");
  }
  std::vector<uint8_t>& rec = pending_;  // its capacity is kept: no allocation per event
  put32(rec, kSyncWord);
  put64(rec, next_event_);
  put64(rec, timestamp_us);
  put32(rec, static_cast<uint32_t>(channel.size()));
  put32(rec, static_cast<uint32_t>(data.size()));
  rec.insert(rec.end(), channel.begin(), channel.end());
  rec.insert(rec.end(), data.begin(), data.end());
  if (!policy_.group_commit) commit();
  ++since_sync_;
  if (policy_.fsync_every_events > 0 && since_sync_ >= policy_.fsync_every_events) sync();
  return next_event_++;
}

void LcmLogWriter::commit() {
  commit_queue(fd_, pending_, committed_bytes_, policy_.write_behind,
               [this] { return path_ + ": write failed (events up to " + std::to_string(next_event_) + ")"; });
}

void LcmLogWriter::sync() {
  if (fd_ < 0 || since_sync_ == 0) return;
  commit();
  if (policy_.write_behind != nullptr) policy_.write_behind->drain();  // the writes before the sync
  if (::fdatasync(fd_) != 0) {
    throw std::runtime_error(path_ + ": fdatasync failed: " + std::strerror(errno));
  }
  since_sync_ = 0;
}

void LcmLogWriter::close() {
  if (fd_ < 0) return;
  sync();
  ::close(fd_);
  fd_ = -1;
}

}  // namespace netrec::lcmlog
