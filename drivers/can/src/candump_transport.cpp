#include "netrec/can/candump_transport.h"

#include <cstdio>
#include <deque>
#include <fstream>

namespace netrec::can {
namespace {

class CandumpReader final : public Transport {
 public:
  explicit CandumpReader(std::string path)
      : path_(std::move(path)),
        parser_([this](const TimedFrame& f, uint64_t) { pending_.push_back(f); },
                [this](const CandumpError& e) {
                  ++counters_.errors;
                  ++counters_.drops;
                  last_error_ = path_ + ":" + std::to_string(e.line) + ": " + e.reason;
                }) {}

  bool open(std::string& error) {
    in_.open(path_, std::ios::binary);
    if (!in_) {
      error = "candump:" + path_ + ": cannot open for reading";
      return false;
    }
    return true;
  }

  Status send(const TimedFrame&) override {
    return Status::Error(Status::Code::kUnsupported, describe() + ": read-only (use ?mode=write to record)");
  }

  Status receive(TimedFrame& out, int) override {
    while (pending_.empty() && !eof_) {
      char buf[8192];
      in_.read(buf, sizeof buf);
      const auto n = static_cast<size_t>(in_.gcount());
      if (n > 0) parser_.feed(std::string_view(buf, n));
      if (!in_) {
        eof_ = true;
        if (parser_.finish()) last_error_ = path_ + ": truncated last record";
      }
    }
    if (pending_.empty()) return Status::Error(Status::Code::kEndOfStream, describe() + ": end of log");
    out = std::move(pending_.front());
    pending_.pop_front();
    ++counters_.received;
    return Status::Ok();
  }

  std::string describe() const override { return "candump:" + path_; }
  Counters counters() const override { return counters_; }

 private:
  std::string path_;
  std::ifstream in_;
  CandumpParser parser_;
  std::deque<TimedFrame> pending_;
  bool eof_ = false;
  Counters counters_;
  std::string last_error_;
};

class CandumpWriter final : public Transport {
 public:
  CandumpWriter(std::string path, std::string iface) : path_(std::move(path)), iface_(std::move(iface)) {}
  ~CandumpWriter() override {
    if (f_) std::fclose(f_);
  }

  bool open(std::string& error) {
    f_ = std::fopen(path_.c_str(), "wb");
    if (!f_) {
      error = "candump:" + path_ + ": cannot open for writing";
      return false;
    }
    return true;
  }

  Status send(const TimedFrame& tf) override {
    const std::string why = validate(tf.frame);
    if (!why.empty()) return Status::Error(Status::Code::kInvalid, describe() + ": " + why);
    if (tf.t_us < 0) return Status::Error(Status::Code::kInvalid, describe() + ": negative timestamp");
    TimedFrame copy = tf;
    copy.iface = iface_;
    std::string line = format_candump_line(copy);
    line += '\n';
    // One write + flush per frame: a frame send() acknowledged is in the file (recorder rule).
    if (std::fwrite(line.data(), 1, line.size(), f_) != line.size() || std::fflush(f_) != 0)
      return Status::Error(Status::Code::kIo, describe() + ": write failed");
    ++counters_.sent;
    return Status::Ok();
  }

  Status receive(TimedFrame&, int) override {
    return Status::Error(Status::Code::kUnsupported, describe() + ": write-only");
  }
  std::string describe() const override { return "candump:" + path_ + "?mode=write"; }
  Counters counters() const override { return counters_; }

 private:
  std::string path_, iface_;
  std::FILE* f_ = nullptr;
  Counters counters_;
};

}  // namespace

std::unique_ptr<Transport> open_candump_reader(const std::string& path, std::string& error) {
  auto r = std::make_unique<CandumpReader>(path);
  if (!r->open(error)) return nullptr;
  return r;
}

std::unique_ptr<Transport> open_candump_writer(const std::string& path, const std::string& iface,
                                               std::string& error) {
  auto w = std::make_unique<CandumpWriter>(path, iface.empty() ? "can0" : iface);
  if (!w->open(error)) return nullptr;
  return w;
}

}  // namespace netrec::can
