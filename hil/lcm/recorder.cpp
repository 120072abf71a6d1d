#include "netrec/lcmlog/recorder.h"

namespace netrec::lcmlog {

Recorder::Recorder(MessageBus& bus, LcmLogWriter& writer, const std::string& channel_regex)
    : writer_(writer) {
  bus.subscribe(channel_regex, [this](const BusMessage& m) { on_message(m); });
}

void Recorder::on_message(const BusMessage& m) {
  writer_.append(m.channel, m.data, m.t_us);
  ++events_;
  ++by_channel_[m.channel];
}

}  // namespace netrec::lcmlog
