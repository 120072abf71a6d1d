// Helpers for the HIL tests: temp dirs, running a scenario, reading files.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "netrec/runner/lockstep.h"
#include "netrec/runner/scenario.h"

namespace hiltest {
namespace fs = std::filesystem;

inline fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("netrec_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
inline std::string scenario(const std::string& file) { return std::string(NETREC_SOURCE_DIR) + "/hil/scenarios/" + file; }
inline std::string bin(const std::string& name) {
  const char* b = std::getenv("NETREC_BIN");
  return (b ? std::string(b) : std::string(NETREC_BINARY_DIR) + "/bin") + "/" + name;
}
inline std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}
inline nlohmann::json run(const std::string& scenario_file, const fs::path& out, uint64_t seed,
                          const std::vector<std::string>& overrides = {}) {
  const auto sc = netrec::runner::load_scenario(scenario(scenario_file), overrides);
  netrec::runner::RunOptions opt;
  opt.out_dir = out.string();
  opt.seed = seed;
  opt.snapshots = false;
  opt.progress = false;
  return netrec::runner::run_lockstep(sc, opt);
}
inline nlohmann::json without_wall_time(nlohmann::json j) {
  for (const char* k : netrec::runner::kWallTimeFields) j.erase(k);
  return j;
}
// Runs a shell command, returns its exit status (or -1).
inline int sh(const std::string& cmd) {
  const int r = std::system(cmd.c_str());
  return WIFEXITED(r) ? WEXITSTATUS(r) : -1;
}
}  // namespace hiltest
