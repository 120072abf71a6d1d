// Standalone driver for libFuzzer targets in builds without libFuzzer (gcc). It replays every
// file of the corpus directories/files given on the command line, then NETREC_FUZZ_ITERATIONS
// (default 20000) deterministic mutations of them (bit flips, byte sets, truncation,
// duplication, splicing) so each CTest run exercises the parser on broken input. A crash,
// sanitizer report or abort fails the test. Real coverage-guided fuzzing: NETREC_FUZZ=ON + clang.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {
struct XorShift {
  uint64_t s = 0x9E3779B97F4A7C15ull;
  uint64_t next() {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return s;
  }
  size_t below(size_t n) { return n == 0 ? 0 : static_cast<size_t>(next() % n); }
};

void add_file(const std::filesystem::path& p, std::vector<std::vector<uint8_t>>& out) {
  std::ifstream f(p, std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  // Cap seeds so a 1 MB capture does not make every mutation slow.
  if (bytes.size() > 65536) bytes.resize(65536);
  out.push_back(std::move(bytes));
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::vector<uint8_t>> corpus;
  for (int i = 1; i < argc; ++i) {
    std::filesystem::path p(argv[i]);
    if (std::filesystem::is_directory(p)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::recursive_directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) add_file(f, corpus);
    } else if (std::filesystem::is_regular_file(p)) {
      add_file(p, corpus);
    } else {
      std::fprintf(stderr, "fuzz driver: corpus path %s not found (skipped)\n", argv[i]);
    }
  }
  if (corpus.empty()) corpus.push_back({});
  for (const auto& c : corpus) LLVMFuzzerTestOneInput(c.data(), c.size());

  long iterations = 20000;
  if (const char* e = std::getenv("NETREC_FUZZ_ITERATIONS")) iterations = std::atol(e);
  XorShift rng;
  std::vector<uint8_t> buf;
  for (long it = 0; it < iterations; ++it) {
    buf = corpus[rng.below(corpus.size())];
    const int edits = 1 + static_cast<int>(rng.below(8));
    for (int e = 0; e < edits; ++e) {
      switch (rng.below(6)) {
        case 0:
          if (!buf.empty()) buf[rng.below(buf.size())] ^= static_cast<uint8_t>(1u << rng.below(8));
          break;
        case 1:
          if (!buf.empty()) buf[rng.below(buf.size())] = static_cast<uint8_t>(rng.next());
          break;
        case 2:
          buf.resize(rng.below(buf.size() + 1));
          break;
        case 3: {
          if (buf.empty()) break;
          size_t a = rng.below(buf.size()), n = rng.below(std::min<size_t>(64, buf.size() - a) + 1);
          buf.insert(buf.begin() + static_cast<long>(a), buf.begin() + static_cast<long>(a),
                     buf.begin() + static_cast<long>(a + n));
          break;
        }
        case 4: {
          const auto& other = corpus[rng.below(corpus.size())];
          if (other.empty()) break;
          size_t a = rng.below(other.size()), n = rng.below(std::min<size_t>(256, other.size() - a) + 1);
          buf.insert(buf.begin() + static_cast<long>(rng.below(buf.size() + 1)),
                     other.begin() + static_cast<long>(a), other.begin() + static_cast<long>(a + n));
          break;
        }
        default:
          buf.push_back(static_cast<uint8_t>(rng.next()));
      }
    }
    LLVMFuzzerTestOneInput(buf.data(), buf.size());
  }
  std::printf("fuzz driver: %zu seeds + %ld mutations, no crash\n", corpus.size(), iterations);
  return 0;
}
