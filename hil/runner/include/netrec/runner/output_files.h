// The raw files of a run directory besides the LCM log: can.log (candump -l format, every CAN
// frame), gnss_<vehicle>.ubx|.pos (receiver bytes per vehicle), summary.json.
// Every write goes to the kernel at once (write(2) per record), so a killed run keeps all
// records written before the kill — or, with group commit (lockstep runs, as the LCM log:
// lcm_log_writer.h), every record of the ticks committed before it; summary.json is written to a
// temporary file and renamed, so readers never see half a summary. Group commit may hand the
// writes to a write-behind thread (netrec/lcmlog/write_behind.h): then a commit is acknowledged
// when that thread's drain() returns.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace netrec::lcmlog {
class WriteBehind;
}

namespace netrec::runner {

class AppendFile {
 public:
  // Creates/truncates; throws naming the path. group_commit: write() queues, commit() writes
  // (or, given write_behind, which must outlive the file, hands the queue to that thread).
  explicit AppendFile(const std::string& path, bool group_commit = false, lcmlog::WriteBehind* write_behind = nullptr);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  void write(const void* data, size_t n);
  void commit();  // the queued records in one write(2); close() commits first
  void close();
  uint64_t bytes() const { return bytes_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  uint64_t bytes_ = 0;
  bool group_commit_ = false;
  lcmlog::WriteBehind* write_behind_ = nullptr;
  uint64_t committed_bytes_ = 0;  // the file's length once every commit so far is written
  std::vector<uint8_t> pending_;
};

class OutputFiles {
 public:
  // gnss_format "ubx" -> .ubx files, "rtklib" -> .pos files.
  // group_commit: records are written at commit() (every file, one write(2) each), by
  // write_behind's thread when given.
  OutputFiles(const std::string& dir, const std::string& gnss_format, const std::string& can_iface = "can0",
              bool group_commit = false, lcmlog::WriteBehind* write_behind = nullptr);
  // One whole candump -l line (with its newline).
  void can_line(const std::string& line);
  void gnss_bytes(int vehicle, const std::vector<uint8_t>& bytes);
  void commit();
  void close();
  // {"lcm_log":..., "candump":..., "gnss": {"fw":..., "mr1":..., "mr2":...}} relative paths.
  nlohmann::json manifest() const;
  void write_summary(const nlohmann::json& j) const;
  uint64_t can_frames() const { return can_frames_; }

 private:
  std::string dir_;
  std::string iface_;
  std::string gnss_ext_;
  AppendFile can_;
  std::array<std::unique_ptr<AppendFile>, 3> gnss_;
  uint64_t can_frames_ = 0;
};

// Writes JSON atomically (tmp + rename). Throws naming the path.
void write_json_file(const std::string& path, const nlohmann::json& j);

}  // namespace netrec::runner
