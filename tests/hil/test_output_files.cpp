// The run directory's raw files (netrec/runner/output_files.h) with group commit, in line and
// written behind (netrec/lcmlog/write_behind.h): the same bytes, nothing before the commit, and a
// write error that names the file instead of a silently short file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include "netrec/lcmlog/write_behind.h"
#include "netrec/runner/output_files.h"

namespace fs = std::filesystem;
using netrec::lcmlog::WriteBehind;
using netrec::runner::AppendFile;
using netrec::runner::OutputFiles;

namespace {
fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("netrec_test_output_files_" + std::to_string(::getpid())) / name;
  fs::create_directories(d);
  return d;
}
std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}
// A tick of a run: some CAN frames and, every 10th tick, a receiver's bytes.
void write_tick(OutputFiles& files, int tick) {
  for (int i = 0; i < 1 + tick % 5; ++i) files.can_line("(" + std::to_string(tick * 10000 + i) + ") can0 123#DEADBEEF\n");
  if (tick % 10 == 0) files.gnss_bytes(tick % 3, std::vector<uint8_t>(static_cast<size_t>(20 + tick % 7), static_cast<uint8_t>(tick)));
  files.commit();
}
}  // namespace

TEST(OutputFiles, WrittenBehindAreTheFilesWrittenInLine) {
  const auto a = temp_dir("inline"), b = temp_dir("behind");
  {
    OutputFiles files(a.string(), "ubx", "can0", /*group_commit=*/true);
    for (int t = 0; t < 400; ++t) write_tick(files, t);
    files.close();
  }
  {
    WriteBehind wb(4);
    OutputFiles files(b.string(), "ubx", "can0", /*group_commit=*/true, &wb);
    for (int t = 0; t < 400; ++t) write_tick(files, t);
    files.close();
  }
  for (const char* f : {"can.log", "gnss_fw.ubx", "gnss_mr1.ubx", "gnss_mr2.ubx"}) {
    const std::string x = slurp(a / f), y = slurp(b / f);
    EXPECT_FALSE(x.empty()) << f;
    EXPECT_TRUE(x == y) << f << " differs when written behind";
  }
}

TEST(OutputFiles, GroupCommitWritesNothingBeforeTheCommit) {
  const auto d = temp_dir("queued");
  WriteBehind wb;
  AppendFile f((d / "x.log").string(), /*group_commit=*/true, &wb);
  f.write("abc", 3);
  wb.drain();
  EXPECT_EQ(fs::file_size(d / "x.log"), 0u);
  f.commit();
  wb.drain();
  EXPECT_EQ(slurp(d / "x.log"), "abc");
}

TEST(OutputFiles, AWriteErrorBehindNamesTheFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  WriteBehind wb;
  AppendFile f("/dev/full", /*group_commit=*/true, &wb);
  f.write("abc", 3);
  f.commit();
  try {
    f.close();
    FAIL() << "close() did not report the failed write";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full: write failed: No space left"), std::string::npos) << e.what();
  }
}
