#include "netrec/runner/realtime.h"

#include <filesystem>
#include <stdexcept>
#include <unistd.h>

namespace netrec::runner {

std::string own_bin_dir(const char* argv0) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) return self.parent_path().string();
  return std::filesystem::absolute(argv0).parent_path().string();
}

nlohmann::json run_realtime(const Scenario&, const RealtimeOptions&) {
  throw std::runtime_error("--realtime is not built yet");
}

}  // namespace netrec::runner
