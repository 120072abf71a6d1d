#include "netrec/can/inproc.h"

#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <vector>

namespace netrec::can {
namespace {

struct Endpoint;

struct Bus {
  std::string name;
  std::mutex mu;
  std::condition_variable cv;
  std::vector<Endpoint*> endpoints;
};

struct Endpoint {
  std::deque<TimedFrame> queue;
  size_t limit = 65536;
  Transport::Counters counters;
};

std::mutex g_registry_mu;
std::map<std::string, std::weak_ptr<Bus>> g_buses;

std::shared_ptr<Bus> attach_bus(const std::string& name) {
  std::lock_guard<std::mutex> lock(g_registry_mu);
  auto& w = g_buses[name];
  auto bus = w.lock();
  if (!bus) {
    bus = std::make_shared<Bus>();
    bus->name = name;
    w = bus;
  }
  return bus;
}

class InprocTransport final : public Transport {
 public:
  InprocTransport(std::shared_ptr<Bus> bus, size_t limit) : bus_(std::move(bus)) {
    ep_.limit = limit == 0 ? 1 : limit;
    std::lock_guard<std::mutex> lock(bus_->mu);
    bus_->endpoints.push_back(&ep_);
  }
  ~InprocTransport() override {
    std::lock_guard<std::mutex> lock(bus_->mu);
    auto& v = bus_->endpoints;
    for (auto it = v.begin(); it != v.end(); ++it)
      if (*it == &ep_) {
        v.erase(it);
        break;
      }
  }

  Status send(const TimedFrame& f) override {
    const std::string why = validate(f.frame);
    if (!why.empty()) return Status::Error(Status::Code::kInvalid, describe() + ": " + why);
    {
      std::lock_guard<std::mutex> lock(bus_->mu);
      TimedFrame out = f;
      out.iface = "inproc:" + bus_->name;
      for (Endpoint* e : bus_->endpoints) {
        if (e == &ep_) continue;
        if (e->queue.size() >= e->limit) {
          ++e->counters.drops;
          continue;
        }
        e->queue.push_back(out);
      }
      ++ep_.counters.sent;
    }
    bus_->cv.notify_all();
    return Status::Ok();
  }

  Status receive(TimedFrame& out, int timeout_ms) override {
    std::unique_lock<std::mutex> lock(bus_->mu);
    if (ep_.queue.empty() && timeout_ms != 0) {
      // Only a multi-threaded user blocks here; lockstep code polls (timeout 0).
      auto ready = [&] { return !ep_.queue.empty(); };
      if (timeout_ms < 0)
        bus_->cv.wait(lock, ready);
      else
        bus_->cv.wait_for(lock, std::chrono::milliseconds(timeout_ms), ready);
    }
    if (ep_.queue.empty()) return Status::Error(Status::Code::kTimeout, "");
    out = std::move(ep_.queue.front());
    ep_.queue.pop_front();
    ++ep_.counters.received;
    return Status::Ok();
  }

  std::string describe() const override { return "inproc://" + bus_->name; }
  Counters counters() const override {
    std::lock_guard<std::mutex> lock(bus_->mu);
    return ep_.counters;
  }

 private:
  std::shared_ptr<Bus> bus_;
  Endpoint ep_;
};

}  // namespace

std::unique_ptr<Transport> make_inproc_endpoint(const std::string& bus_name, size_t queue_limit) {
  return std::make_unique<InprocTransport>(attach_bus(bus_name), queue_limit);
}

}  // namespace netrec::can
