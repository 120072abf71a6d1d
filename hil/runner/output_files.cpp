#include "netrec/runner/output_files.h"

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include "netrec/lcmlog/write_behind.h"

namespace netrec::runner {
namespace {
const char* kVehicleFile[3] = {"gnss_fw", "gnss_mr1", "gnss_mr2"};
}

AppendFile::AppendFile(const std::string& path, bool group_commit, lcmlog::WriteBehind* write_behind)
    : path_(path), group_commit_(group_commit), write_behind_(group_commit ? write_behind : nullptr) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot create: " + std::strerror(errno));
}

AppendFile::~AppendFile() {
  try {
    close();
  } catch (...) {
    // Destructors must not throw; a write error was the caller's to see from commit()/close().
  }
}

void AppendFile::write(const void* data, size_t n) {
  const auto* p = static_cast<const uint8_t*>(data);
  pending_.insert(pending_.end(), p, p + n);
  bytes_ += n;
  if (!group_commit_) commit();
}

void AppendFile::commit() {
  lcmlog::commit_queue(fd_, pending_, committed_bytes_, write_behind_, [this] { return path_ + ": write failed"; });
}

void AppendFile::close() {
  if (fd_ >= 0) {
    commit();
    if (write_behind_ != nullptr) write_behind_->drain();  // the writes before the sync
    ::fdatasync(fd_);
    ::close(fd_);
    fd_ = -1;
  }
}

OutputFiles::OutputFiles(const std::string& dir, const std::string& gnss_format, const std::string& can_iface,
                         bool group_commit, lcmlog::WriteBehind* write_behind)
    : dir_(dir), iface_(can_iface), gnss_ext_(gnss_format == "rtklib" ? ".pos" : ".ubx"),
      can_((std::filesystem::path(dir) / "can.log").string(), group_commit, write_behind) {
  for (int v = 0; v < 3; ++v) {
    gnss_[static_cast<size_t>(v)] =
        std::make_unique<AppendFile>((std::filesystem::path(dir) / (std::string(kVehicleFile[v]) + gnss_ext_)).string(), group_commit, write_behind);
  }
}

void OutputFiles::commit() {
  can_.commit();
  for (auto& g : gnss_) g->commit();
}

void OutputFiles::can_line(const std::string& line) {
  can_.write(line.data(), line.size());
  ++can_frames_;
}

void OutputFiles::gnss_bytes(int vehicle, const std::vector<uint8_t>& bytes) {
  if (vehicle < 0 || vehicle > 2) return;
  gnss_[static_cast<size_t>(vehicle)]->write(bytes.data(), bytes.size());
}

void OutputFiles::close() {
  can_.close();
  for (auto& g : gnss_) g->close();
}

nlohmann::json OutputFiles::manifest() const {
  nlohmann::json g;
  g["fw"] = std::string(kVehicleFile[0]) + gnss_ext_;
  g["mr1"] = std::string(kVehicleFile[1]) + gnss_ext_;
  g["mr2"] = std::string(kVehicleFile[2]) + gnss_ext_;
  return {{"lcm_log", "run.lcmlog"}, {"candump", "can.log"}, {"gnss", g}, {"summary", "summary.json"}};
}

void OutputFiles::write_summary(const nlohmann::json& j) const {
  write_json_file((std::filesystem::path(dir_) / "summary.json").string(), j);
}

void write_json_file(const std::string& path, const nlohmann::json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error(tmp + ": cannot create");
    f << j.dump(2) << "\n";
    if (!f) throw std::runtime_error(tmp + ": write failed");
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace netrec::runner
