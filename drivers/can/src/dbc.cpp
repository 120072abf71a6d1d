#include "netrec/can/dbc.h"

#include <bitset>
#include <charconv>
#include <fstream>
#include <regex>
#include <sstream>

namespace netrec::can {
namespace {

constexpr uint32_t kDbcExtFlag = 0x80000000u;

uint64_t key(uint32_t id, bool ext) { return (static_cast<uint64_t>(ext) << 32) | id; }

std::string trim(std::string_view s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return std::string(s.substr(a, b - a));
}

// True when `s` ends a statement: a ';' outside a quoted string at the end.
bool statement_complete(const std::string& s) {
  bool in_str = false;
  char last = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '"' && (i == 0 || s[i - 1] != '\\')) in_str = !in_str;
    if (!in_str && c != ' ' && c != '\t' && c != '\r' && c != '\n') last = c;
  }
  return !in_str && last == ';';
}

// Decimal integers from the regex groups; false on overflow (never throws, unlike std::stoull).
bool to_u64(const std::string& s, uint64_t& v) {
  const char* e = s.data() + s.size();
  auto r = std::from_chars(s.data(), e, v);
  return r.ec == std::errc() && r.ptr == e;
}
bool to_i64(const std::string& s, int64_t& v) {
  const char* e = s.data() + s.size();
  auto r = std::from_chars(s.data(), e, v);
  return r.ec == std::errc() && r.ptr == e;
}

constexpr size_t kMaxRegexStatement = 2048;

// VAL_ <id> <signal> (<int> "<text>")* ;
bool parse_val(const std::string& t, uint64_t& id, std::string& sig, std::vector<std::pair<int64_t, std::string>>& out) {
  size_t i = 4;
  auto skip_ws = [&] {
    while (i < t.size() && (t[i] == ' ' || t[i] == '\t' || t[i] == '\r' || t[i] == '\n')) ++i;
  };
  auto token = [&] {
    skip_ws();
    const size_t b = i;
    while (i < t.size() && t[i] != ' ' && t[i] != '\t' && t[i] != '\r' && t[i] != '\n' && t[i] != ';' && t[i] != '"') ++i;
    return t.substr(b, i - b);
  };
  if (!to_u64(token(), id)) return false;
  sig = token();
  if (sig.empty()) return false;
  for (;;) {
    skip_ws();
    if (i < t.size() && t[i] == ';') return true;
    int64_t v = 0;
    if (!to_i64(token(), v)) return false;
    skip_ws();
    if (i >= t.size() || t[i] != '"') return false;
    const size_t close = t.find('"', i + 1);
    if (close == std::string::npos) return false;
    out.emplace_back(v, t.substr(i + 1, close - i - 1));
    i = close + 1;
  }
}

bool parse_double(const std::string& s, double& v) {
  std::istringstream is(s);
  is.imbue(std::locale::classic());
  is >> v;
  return !is.fail() && is.eof();
}

}  // namespace

uint64_t dbc_extract_raw(const uint8_t* data, size_t len, const DbcSignal& s, bool& fits) {
  fits = true;
  uint64_t raw = 0;
  if (s.little_endian) {
    if (s.start_bit + s.length > len * 8) {
      fits = false;
      return 0;
    }
    for (uint32_t i = 0; i < s.length; ++i) {
      const uint32_t pos = s.start_bit + i;
      raw |= static_cast<uint64_t>((data[pos / 8] >> (pos % 8)) & 1u) << i;
    }
  } else {
    uint32_t pos = s.start_bit;
    for (uint32_t i = 0; i < s.length; ++i) {
      if (pos / 8 >= len) {
        fits = false;
        return 0;
      }
      raw = (raw << 1) | ((data[pos / 8] >> (pos % 8)) & 1u);
      if (pos % 8 == 0)
        pos += 15;
      else
        --pos;
    }
  }
  return raw;
}

void dbc_insert_raw(uint8_t* data, size_t len, const DbcSignal& s, uint64_t raw) {
  if (s.little_endian) {
    for (uint32_t i = 0; i < s.length; ++i) {
      const uint32_t pos = s.start_bit + i;
      if (pos / 8 >= len) return;
      const uint8_t bit = static_cast<uint8_t>(1u << (pos % 8));
      if ((raw >> i) & 1u)
        data[pos / 8] |= bit;
      else
        data[pos / 8] &= static_cast<uint8_t>(~bit);
    }
  } else {
    uint32_t pos = s.start_bit;
    for (uint32_t i = 0; i < s.length; ++i) {
      if (pos / 8 >= len) return;
      const uint8_t bit = static_cast<uint8_t>(1u << (pos % 8));
      if ((raw >> (s.length - 1 - i)) & 1u)
        data[pos / 8] |= bit;
      else
        data[pos / 8] &= static_cast<uint8_t>(~bit);
      if (pos % 8 == 0)
        pos += 15;
      else
        --pos;
    }
  }
}

std::optional<DbcDatabase> DbcDatabase::parse(std::string_view text, const std::string& src, std::string& error) {
  static const std::regex bo_re(R"re(^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)\s*$)re");
  static const std::regex sg_re(
      R"re(^SG_\s+(\w+)\s*(M|m\d+)?\s*:\s*(\d+)\s*\|\s*(\d+)\s*@\s*([01])\s*([+-])\s*\(\s*([^,\s]+)\s*,\s*([^)\s]+)\s*\)\s*\[\s*([^|\s]+)\s*\|\s*([^\]\s]+)\s*\]\s*"([^"]*)"\s*(.*)$)re");
  static const std::regex cm_sg_re(R"re(^CM_\s+SG_\s+(\d+)\s+(\w+)\s+"((?:[^"\\]|\\.)*)"\s*;\s*$)re");
  static const std::regex cm_bo_re(R"re(^CM_\s+BO_\s+(\d+)\s+"((?:[^"\\]|\\.)*)"\s*;\s*$)re");

  DbcDatabase db;
  DbcMessage* cur = nullptr;
  std::istringstream in{std::string(text)};
  std::string line;
  size_t line_no = 0;
  auto fail = [&](size_t ln, const std::string& why) {
    error = src + ":" + std::to_string(ln) + ": " + why;
    return std::nullopt;
  };
  auto find_msg = [&](uint64_t raw_id) -> DbcMessage* {
    const bool ext = (raw_id & kDbcExtFlag) != 0;
    const uint32_t id = static_cast<uint32_t>(raw_id & kExtIdMask);
    auto it = db.by_key_.find(key(id, ext));
    return it == db.by_key_.end() ? nullptr : &db.messages_[it->second];
  };
  while (std::getline(in, line)) {
    ++line_no;
    std::string t = trim(line);
    if (t.empty() || t.rfind("//", 0) == 0) continue;
    const size_t start_line = line_no;
    // A bare keyword (the NS_ block's list "CM_", "BA_DEF_", ...) is not a statement.
    if (t.find_first_of(" \t\";") == std::string::npos) continue;
    // Multi-line statements (comments with newlines, long VAL_ lists).
    if ((t.rfind("CM_", 0) == 0 || t.rfind("VAL_", 0) == 0 || t.rfind("BA_", 0) == 0 ||
         t.rfind("VAL_TABLE_", 0) == 0) &&
        !statement_complete(t)) {
      std::string more;
      while (!statement_complete(t) && std::getline(in, more)) {
        ++line_no;
        t += "\n" + more;
        if (t.size() > (64u << 10)) return fail(start_line, "statement longer than 64 KiB (missing ';' or '\"'?)");
      }
      if (!statement_complete(t)) return fail(start_line, "unterminated statement (missing ';')");
    }
    std::smatch m;
    // libstdc++'s regex engine recurses per character: keep regex input short. Real BO_/SG_
    // lines are < 200 characters; an over-long comment is ignored rather than parsed.
    if (t.size() > kMaxRegexStatement && t.rfind("VAL_ ", 0) != 0) {
      if (t.rfind("CM_", 0) == 0 || t.rfind("BA_", 0) == 0) continue;
      if (t.rfind("BO_", 0) == 0 || t.rfind("SG_", 0) == 0)
        return fail(start_line, "statement longer than " + std::to_string(kMaxRegexStatement) + " characters");
      continue;
    }
    if (t.rfind("BO_ ", 0) == 0 || t.rfind("BO_\t", 0) == 0) {
      if (!std::regex_match(t, m, bo_re)) return fail(start_line, "cannot parse BO_ (expected 'BO_ id Name: dlc Sender')");
      uint64_t raw_id = 0, dlc = 0;
      if (!to_u64(m[1], raw_id) || raw_id > 0xFFFFFFFFull) return fail(start_line, "message id out of range");
      if (!to_u64(m[3], dlc) || dlc > 64) return fail(start_line, "DLC " + std::string(m[3]) + " > 64");
      DbcMessage msg;
      msg.extended = (raw_id & kDbcExtFlag) != 0;
      msg.id = static_cast<uint32_t>(raw_id & (msg.extended ? kExtIdMask : 0x7FFFFFFFu));
      if (!msg.extended && msg.id > kStdIdMask) {
        // cantools treats such ids as extended too; keep the same behaviour.
        msg.extended = true;
      }
      msg.name = m[2];
      msg.dlc = static_cast<uint8_t>(dlc);
      msg.sender = m[4];
      if (db.by_key_.count(key(msg.id, msg.extended))) return fail(start_line, "duplicate message id");
      db.by_key_[key(msg.id, msg.extended)] = db.messages_.size();
      db.messages_.push_back(std::move(msg));
      cur = &db.messages_.back();
      continue;
    }
    if (t.rfind("SG_ ", 0) == 0 || t.rfind("SG_\t", 0) == 0) {
      if (!cur) return fail(start_line, "SG_ before any BO_");
      if (!std::regex_match(t, m, sg_re)) return fail(start_line, "cannot parse SG_ (expected 'SG_ Name : start|len@order(+|-) (factor,offset) [min|max] \"unit\" receivers')");
      DbcSignal s;
      s.name = m[1];
      const std::string mux = m[2];
      if (mux == "M") s.is_multiplexer = true;
      uint64_t mux_v = 0, start = 0, len = 0;
      if (!mux.empty() && mux != "M") {
        if (!to_u64(mux.substr(1), mux_v) || mux_v > 0xFFFFFFFFull) return fail(start_line, "multiplexer value out of range");
        s.multiplexer_value = static_cast<uint32_t>(mux_v);
      }
      if (!to_u64(m[3], start) || start >= 512) return fail(start_line, "signal " + s.name + ": start bit >= 512");
      if (!to_u64(m[4], len) || len == 0 || len > 64) return fail(start_line, "signal " + s.name + ": length must be 1..64");
      s.start_bit = static_cast<uint32_t>(start);
      s.length = static_cast<uint32_t>(len);
      s.little_endian = m[5] == "1";
      s.is_signed = m[6] == "-";
      if (!parse_double(m[7], s.factor)) return fail(start_line, "bad factor '" + std::string(m[7]) + "'");
      if (!parse_double(m[8], s.offset)) return fail(start_line, "bad offset '" + std::string(m[8]) + "'");
      if (!parse_double(m[9], s.minimum) || !parse_double(m[10], s.maximum)) return fail(start_line, "bad [min|max]");
      s.unit = m[11];
      if (s.length == 0 || s.length > 64) return fail(start_line, "signal " + s.name + ": length must be 1..64");
      if (s.start_bit >= 512) return fail(start_line, "signal " + s.name + ": start bit >= 512");
      // A signal must lie inside the message (cantools rejects such databases too).
      uint8_t probe[64] = {};
      bool fits = true;
      dbc_extract_raw(probe, cur->dlc, s, fits);
      if (!fits) return fail(start_line, "signal " + s.name + " does not fit in DLC " + std::to_string(cur->dlc));
      cur->signals.push_back(std::move(s));
      continue;
    }
    if (t.rfind("CM_", 0) == 0) {
      if (std::regex_match(t, m, cm_sg_re)) {
        uint64_t id = 0;
        if (auto* msg = to_u64(m[1], id) ? find_msg(id) : nullptr)
          for (auto& s : msg->signals)
            if (s.name == m[2].str()) s.comment = m[3];
      } else if (std::regex_match(t, m, cm_bo_re)) {
        uint64_t id = 0;
        if (auto* msg = to_u64(m[1], id) ? find_msg(id) : nullptr) msg->comment = m[2];
      }
      continue;  // other comment kinds (BU_, global) are ignored
    }
    if (t.rfind("VAL_ ", 0) == 0) {
      // Hand-parsed (value tables can be long; a regex over them recurses per character).
      std::vector<std::pair<int64_t, std::string>> pairs;
      uint64_t vid = 0;
      std::string sig;
      if (!parse_val(t, vid, sig, pairs)) return fail(start_line, "cannot parse VAL_ (expected 'VAL_ id Signal n \"text\" ... ;')");
      if (auto* msg = find_msg(vid))
        for (auto& sg : msg->signals)
          if (sg.name == sig)
            for (auto& [v, text] : pairs) sg.choices[v] = text;
      continue;
    }
    // VERSION, NS_ (and its indented keyword list), BS_, BU_, BA_DEF_, BA_, VAL_TABLE_, SIG_VALTYPE_...
  }
  // Overlapping signals are a database error (cantools rejects them too), except signals of
  // different multiplexer values, which share bits by design.
  for (const auto& msg : db.messages_) {
    std::vector<std::bitset<512>> bits(msg.signals.size());
    for (size_t i = 0; i < msg.signals.size(); ++i) {
      DbcSignal probe = msg.signals[i];
      for (uint32_t b = 0; b < probe.length; ++b) {
        uint8_t d[64] = {};
        dbc_insert_raw(d, msg.dlc, probe, 1ull << b);
        for (size_t k = 0; k < msg.dlc * 8u; ++k)
          if ((d[k / 8] >> (k % 8)) & 1u) bits[i].set(k);
      }
    }
    for (size_t i = 0; i < msg.signals.size(); ++i)
      for (size_t j = i + 1; j < msg.signals.size(); ++j) {
        const auto& a = msg.signals[i];
        const auto& b = msg.signals[j];
        if (a.multiplexer_value && b.multiplexer_value && *a.multiplexer_value != *b.multiplexer_value) continue;
        if ((bits[i] & bits[j]).any()) {
          error = src + ": message " + msg.name + ": signals " + a.name + " and " + b.name + " overlap";
          return std::nullopt;
        }
      }
  }
  return db;
}

std::optional<DbcDatabase> DbcDatabase::load(const std::string& path, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open";
    return std::nullopt;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path, error);
}

const DbcMessage* DbcDatabase::find(uint32_t id, bool extended) const {
  auto it = by_key_.find(key(id, extended));
  return it == by_key_.end() ? nullptr : &messages_[it->second];
}

const DbcMessage* DbcDatabase::find(std::string_view name) const {
  for (const auto& m : messages_)
    if (m.name == name) return &m;
  return nullptr;
}

bool DbcDatabase::decode(const Frame& f, const DbcMessage*& msg, std::vector<DecodedSignal>& out) const {
  out.clear();
  msg = f.error || f.remote ? nullptr : find(f.id, f.extended);
  if (!msg) return false;
  // Multiplexer value first (if any).
  std::optional<uint64_t> mux;
  for (const auto& s : msg->signals) {
    if (!s.is_multiplexer) continue;
    bool fits = false;
    const uint64_t raw = dbc_extract_raw(f.data.data(), f.len, s, fits);
    if (fits) mux = raw;
  }
  for (const auto& s : msg->signals) {
    if (s.multiplexer_value && (!mux || *mux != *s.multiplexer_value)) continue;
    bool fits = false;
    const uint64_t bits = dbc_extract_raw(f.data.data(), f.len, s, fits);
    if (!fits) continue;
    DecodedSignal d;
    d.name = s.name;
    d.raw_bits = bits;
    if (s.is_signed && s.length < 64) {
      const uint64_t sign = 1ull << (s.length - 1);
      d.raw = static_cast<int64_t>((bits ^ sign) - sign);
    } else {
      d.raw = static_cast<int64_t>(bits);
    }
    d.value = (s.is_signed ? static_cast<double>(d.raw) : static_cast<double>(bits)) * s.factor + s.offset;
    out.push_back(std::move(d));
  }
  return true;
}

}  // namespace netrec::can
