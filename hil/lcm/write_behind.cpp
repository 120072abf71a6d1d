#include "netrec/lcmlog/write_behind.h"

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <stdexcept>
#include <unistd.h>

namespace netrec::lcmlog {
namespace {
// This thread's CPU time: what the jobs cost, not how long they waited for the disk or the core.
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}
}  // namespace

int write_all(int fd, std::span<const uint8_t> bytes, std::size_t& written) {
  written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    written += static_cast<std::size_t>(n);
  }
  return 0;
}

void commit_queue(int fd, std::vector<uint8_t>& queue, std::uint64_t& committed_bytes, WriteBehind* behind,
                  const std::function<std::string()>& failure) {
  if (queue.empty()) return;
  if (behind != nullptr) {
    // The queue goes to the thread whole; the next tick's records start a new one, as large.
    std::vector<uint8_t> bytes;
    bytes.reserve(queue.capacity());
    bytes.swap(queue);
    const std::uint64_t offset = committed_bytes;
    committed_bytes += bytes.size();
    behind->post_write(fd, offset, std::move(bytes), failure());
    return;
  }
  std::size_t done = 0;
  const int err = write_all(fd, queue, done);
  committed_bytes += done;
  queue.erase(queue.begin(), queue.begin() + static_cast<std::ptrdiff_t>(done));  // never twice
  if (err != 0) throw std::runtime_error(failure() + ": " + std::strerror(err));
}

WriteBehind::WriteBehind(std::size_t max_queued_units) : max_queued_(max_queued_units < 1 ? 1 : max_queued_units), thread_([this] { run(); }) {}

WriteBehind::~WriteBehind() {
  try {
    drain();
  } catch (...) {
    // The error was the caller's to see through drain(); a destructor must not throw.
  }
  {
    std::lock_guard lock(mu_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void WriteBehind::rethrow_locked(std::unique_lock<std::mutex>& lock) {
  if (!error_ || error_reported_) return;
  error_reported_ = true;  // once: the caller handles it (a destructor's drain must not throw it again)
  const std::exception_ptr e = error_;
  lock.unlock();
  std::rethrow_exception(e);
}

void WriteBehind::post(std::function<void()> job) { staged_.push_back(std::move(job)); }

void WriteBehind::post_write(int fd, std::uint64_t offset, std::vector<uint8_t> bytes, std::string failure) {
  post([fd, offset, bytes = std::move(bytes), failure = std::move(failure)] {
    std::size_t done = 0;
    if (const int err = write_all(fd, bytes, done); err != 0) throw std::runtime_error(failure + ": " + std::strerror(err));
    const std::uint64_t chunk = offset / kWritebackChunkBytes, end_chunk = (offset + bytes.size()) / kWritebackChunkBytes;
    if (end_chunk > chunk) {
      // Asynchronous (SYNC_FILE_RANGE_WRITE only): starts the writeback and returns. Advisory:
      // a file system without it just leaves the work to the fdatasync() at close.
      const auto from = static_cast<off64_t>(chunk * kWritebackChunkBytes);
      ::sync_file_range(fd, from, static_cast<off64_t>(end_chunk * kWritebackChunkBytes) - from, SYNC_FILE_RANGE_WRITE);
    }
  });
}

void WriteBehind::flush() {
  std::unique_lock lock(mu_);
  changed_.wait(lock, [this] { return queue_.size() < max_queued_ || error_; });
  rethrow_locked(lock);
  if (error_) {
    staged_.clear();  // stopped: later jobs are dropped
    return;
  }
  if (staged_.empty()) return;
  queue_.push_back(std::move(staged_));
  staged_ = Unit{};
  lock.unlock();
  changed_.notify_all();
}

void WriteBehind::drain() {
  flush();
  std::unique_lock lock(mu_);
  changed_.wait(lock, [this] { return (queue_.empty() && !running_job_) || error_; });
  rethrow_locked(lock);
}

double WriteBehind::busy_s() const {
  std::lock_guard lock(mu_);
  return busy_s_;
}

void WriteBehind::run() {
  std::unique_lock lock(mu_);
  for (;;) {
    changed_.wait(lock, [this] { return !queue_.empty() || stopping_; });
    if (queue_.empty()) return;  // stopping, and drained
    Unit unit = std::move(queue_.front());
    queue_.pop_front();
    running_job_ = true;
    lock.unlock();
    const double c0 = thread_cpu_s();
    std::exception_ptr failed;
    try {
      for (auto& job : unit) job();
    } catch (...) {
      failed = std::current_exception();  // the unit's later jobs are dropped with the queue
    }
    const double cost_s = thread_cpu_s() - c0;
    lock.lock();
    busy_s_ += cost_s;
    running_job_ = false;
    if (failed && !error_) {
      error_ = failed;
      queue_.clear();  // dropped: a file stays a prefix of what was posted
    }
    changed_.notify_all();
  }
}

}  // namespace netrec::lcmlog
