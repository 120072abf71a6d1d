// What the LCM log tests share: a file in the test binary's own temp folder (TMPDIR, set per test
// binary by the test main), a whole file as bytes, and a deterministic payload of varying length.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>
#include <vector>

namespace netrec::lcmlog::test_util {

inline std::filesystem::path temp_path(const std::string& name) {
  std::filesystem::path d = std::filesystem::temp_directory_path() / ("netrec_test_lcm_log_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d / name;
}

inline std::vector<uint8_t> slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

inline std::vector<uint8_t> payload(int i) {
  std::vector<uint8_t> d(static_cast<std::size_t>(10 + i * 7));
  for (std::size_t k = 0; k < d.size(); ++k) d[k] = static_cast<uint8_t>(k * 31 + static_cast<std::size_t>(i));
  return d;
}

}  // namespace netrec::lcmlog::test_util
