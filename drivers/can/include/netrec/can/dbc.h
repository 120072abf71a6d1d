// DBC database (the subset netrec uses and most tools write): BO_ messages, SG_ signals (Intel
// and Motorola byte order, signed/unsigned, factor/offset, min/max, unit, simple multiplexing
// M / mN), VAL_ value tables, CM_ comments, BA_ attributes (ignored), VERSION/NS_/BS_/BU_.
// Extended ids are written with bit 31 set (0x80000000 | id), as in every DBC.
//
// decode() follows cantools' conventions exactly (so the two can be compared frame by frame):
// raw = bits as unsigned or two's-complement, physical = raw * factor + offset, no clamping
// to [min|max]. Messages shorter than their DLC are decoded only for signals that fit.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "netrec/can/frame.h"

namespace netrec::can {

struct DbcSignal {
  std::string name;
  uint32_t start_bit = 0;  // as written in the DBC (Motorola: MSB position in sawtooth numbering)
  uint32_t length = 0;     // 1..64
  bool little_endian = true;  // @1 = Intel, @0 = Motorola
  bool is_signed = false;
  double factor = 1.0;
  double offset = 0.0;
  double minimum = 0.0, maximum = 0.0;
  std::string unit;
  bool is_multiplexer = false;
  std::optional<uint32_t> multiplexer_value;  // set for mN signals
  std::map<int64_t, std::string> choices;     // VAL_ table
  std::string comment;
};

struct DbcMessage {
  uint32_t id = 0;  // without the extended flag
  bool extended = false;
  std::string name;
  uint8_t dlc = 0;
  std::string sender;
  std::vector<DbcSignal> signals;
  std::string comment;
};

struct DecodedSignal {
  std::string name;
  int64_t raw = 0;     // sign-extended when signed
  uint64_t raw_bits = 0;
  double value = 0.0;  // raw * factor + offset
};

class DbcDatabase {
 public:
  // Parses DBC text; on error returns nullopt and sets error to "<source>:<line>: <reason>".
  static std::optional<DbcDatabase> parse(std::string_view text, const std::string& source_name,
                                          std::string& error);
  static std::optional<DbcDatabase> load(const std::string& path, std::string& error);

  const std::vector<DbcMessage>& messages() const { return messages_; }
  const DbcMessage* find(uint32_t id, bool extended) const;
  const DbcMessage* find(std::string_view name) const;

  // Decodes every signal present (respecting multiplexing). Returns false if the id is unknown.
  bool decode(const Frame& f, const DbcMessage*& msg, std::vector<DecodedSignal>& out) const;

 private:
  std::vector<DbcMessage> messages_;
  std::map<uint64_t, size_t> by_key_;  // (extended << 32 | id) -> index
};

// Bit-level codec (also used by tests and the generator check).
uint64_t dbc_extract_raw(const uint8_t* data, size_t len, const DbcSignal& s, bool& fits);
void dbc_insert_raw(uint8_t* data, size_t len, const DbcSignal& s, uint64_t raw_bits);

}  // namespace netrec::can
