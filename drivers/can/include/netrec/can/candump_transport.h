// candump -l log files as a Transport: a reader (replay; receive() returns records in file order
// with the log's timestamps, kEndOfStream at the end; malformed lines are skipped and counted
// and the first ones kept in errors()) and a writer (record; every send() is one line, flushed,
// so a recorder never loses an acknowledged frame on a crash).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "netrec/can/candump.h"
#include "netrec/can/transport.h"

namespace netrec::can {

std::unique_ptr<Transport> open_candump_reader(const std::string& path, std::string& error);
std::unique_ptr<Transport> open_candump_writer(const std::string& path, const std::string& iface,
                                               std::string& error);

}  // namespace netrec::can
