// STUB (API placeholder so hil/ and render can compile against world.hpp); physics lands next.
#include "netrec/sim/world.hpp"

namespace netrec::sim {

struct World::Impl {
  SimConfig cfg;
  Truth truth;
  std::uint64_t steps = 0;
};

World::World(const SimConfig& cfg, std::uint64_t) : impl_(std::make_unique<Impl>()) { impl_->cfg = cfg; }
World::~World() = default;
void World::apply_setpoint(int, const Vec3&, double) {}
void World::apply_yaw_setpoint(int, double) {}
void World::step(double dt_s) {
  const auto n = static_cast<std::uint64_t>(dt_s * impl_->cfg.world.physics_rate_hz + 0.5);
  for (std::uint64_t k = 0; k < n; ++k) step();
}
void World::step() {
  ++impl_->steps;
  impl_->truth.step = impl_->steps;
  impl_->truth.t_s = time_s();
}
double World::time_s() const { return static_cast<double>(impl_->steps) / impl_->cfg.world.physics_rate_hz; }
double World::physics_dt_s() const { return 1.0 / impl_->cfg.world.physics_rate_hz; }
const Truth& World::truth() const { return impl_->truth; }
const SimConfig& World::config() const { return impl_->cfg; }
SensorBatch World::take_sensor_output() { return {}; }
NetMesh World::net_mesh() const { return {}; }
double World::net_mass_kg() const { return impl_->cfg.net_mass_kg(); }
int World::net_node_count() const { return 0; }
Vec3 World::aircraft_net_momentum() const { return {}; }

}  // namespace netrec::sim
