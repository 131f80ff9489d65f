// DemSystem checkpoints: everything the next step reads — particle state, the forces of the
// last step (velocity Verlet's first half-kick uses them), tangential histories, and the
// neighbour list with the positions it was built from — so a loaded run takes exactly the
// same steps, rebuilds and summation orders as the run that saved it.

#include "../dem.hpp"
#include "binary_blocks.hpp"

#include <array>
#include <stdexcept>

namespace spa {

namespace {

constexpr const char* kMagic = "spa-validate DEM checkpoint v4";

}  // namespace

void DemSystem::save_checkpoint(const std::string& path) const {
  io::BlockWriter w(kMagic);
  write_blocks(w);
  w.write_atomically(path);
}

DemSystem DemSystem::load_checkpoint(const std::string& path) { return from_blocks(io::BlockReader(path, kMagic)); }

void DemSystem::write_blocks(io::BlockWriter& w) const {
  w.add_scalar("config.width", cfg_.width);
  w.add_scalar("config.height", cfg_.height);
  w.add_scalar("config.k_n", cfg_.material.k_n);
  w.add_scalar("config.kt_over_kn", cfg_.material.kt_over_kn);
  w.add_scalar("config.e", cfg_.material.e);
  w.add_scalar("config.mu", cfg_.material.mu);
  w.add_scalar("config.gx", cfg_.gx);
  w.add_scalar("config.gy", cfg_.gy);
  w.add_scalar("config.dt", cfg_.dt);
  w.add_scalar("config.skin_over_d", cfg_.skin_over_d);
  w.add("config.cohesion.model", std::vector<char>(cfg_.cohesion.model.begin(), cfg_.cohesion.model.end()));
  w.add_scalar("config.cohesion.params", cfg_.cohesion.params);
  w.add_scalar("config.cohesion.radius_ratio", cfg_.cohesion.radius_ratio);
  w.add_scalar("config.cohesion.force_factor", cfg_.cohesion.force_factor);
  w.add_scalar("config.cohesion.wall_force_factor", cfg_.cohesion.wall_force_factor);
  w.add_scalar("config.cohesion.gap_ratio", cfg_.cohesion.gap_ratio);
  w.add_scalar("config.cohesion.walls", static_cast<std::int32_t>(cfg_.cohesion.walls));
  w.add_scalar("time", t_);
  w.add_scalar("steps", step_);
  w.add_scalar("prepared", static_cast<std::int32_t>(prepared_));
  w.add("p.x", p_.x);
  w.add("p.y", p_.y);
  w.add("p.vx", p_.vx);
  w.add("p.vy", p_.vy);
  w.add("p.omega", p_.omega);
  w.add("p.radius", p_.radius);
  w.add("p.lever", p_.lever);
  w.add("p.mass", p_.mass);
  w.add("p.inv_mass", p_.inv_mass);
  w.add("p.inv_inertia", p_.inv_inertia);
  w.add("p.id", p_.id);
  w.add("p.tag", p_.tag);
  w.add("f.fx", f_.fx);
  w.add("f.fy", f_.fy);
  w.add("f.torque", f_.torque);
  w.add("wall_history", wall_history_);
  w.add("pair_history", pair_history_);
  w.add("pair_bridge", pair_bridge_);
  w.add("wall_bridge", wall_bridge_);
  w.add_scalar("list.skin", list_.skin());
  w.add_scalar("list.range", list_.range());
  w.add("list.x_ref", list_.x_ref());
  w.add("list.y_ref", list_.y_ref());
  w.add("list.row_start", list_.row_start());
  w.add("list.neighbors", list_.neighbors());
}

DemSystem DemSystem::from_blocks(const io::BlockReader& r) {
  const std::string& path = r.path();
  DemConfig cfg;
  cfg.width = r.get_scalar<double>("config.width");
  cfg.height = r.get_scalar<double>("config.height");
  cfg.material.k_n = r.get_scalar<double>("config.k_n");
  cfg.material.kt_over_kn = r.get_scalar<double>("config.kt_over_kn");
  cfg.material.e = r.get_scalar<double>("config.e");
  cfg.material.mu = r.get_scalar<double>("config.mu");
  cfg.gx = r.get_scalar<double>("config.gx");
  cfg.gy = r.get_scalar<double>("config.gy");
  cfg.dt = r.get_scalar<double>("config.dt");
  cfg.skin_over_d = r.get_scalar<double>("config.skin_over_d");
  const std::vector<char> model = r.get<char>("config.cohesion.model");
  cfg.cohesion.model.assign(model.begin(), model.end());
  cfg.cohesion.params = r.get_scalar<cohesion::CohesionParams>("config.cohesion.params");
  cfg.cohesion.radius_ratio = r.get_scalar<double>("config.cohesion.radius_ratio");
  cfg.cohesion.force_factor = r.get_scalar<double>("config.cohesion.force_factor");
  // Checkpoints from before the wall rule scaled wall bridges as pairs.
  cfg.cohesion.wall_force_factor = r.has("config.cohesion.wall_force_factor")
                                       ? r.get_scalar<double>("config.cohesion.wall_force_factor")
                                       : cfg.cohesion.force_factor;
  cfg.cohesion.gap_ratio = r.get_scalar<double>("config.cohesion.gap_ratio");
  cfg.cohesion.walls = r.get_scalar<std::int32_t>("config.cohesion.walls") != 0;

  DemSystem s(cfg);
  s.t_ = r.get_scalar<double>("time");
  s.step_ = r.get_scalar<std::int64_t>("steps");
  s.p_.x = r.get<double>("p.x");
  s.p_.y = r.get<double>("p.y");
  s.p_.vx = r.get<double>("p.vx");
  s.p_.vy = r.get<double>("p.vy");
  s.p_.omega = r.get<double>("p.omega");
  s.p_.radius = r.get<double>("p.radius");
  s.p_.lever = r.get<double>("p.lever");
  s.p_.mass = r.get<double>("p.mass");
  s.p_.inv_mass = r.get<double>("p.inv_mass");
  s.p_.inv_inertia = r.get<double>("p.inv_inertia");
  s.p_.id = r.get<std::int32_t>("p.id");
  s.p_.tag = r.get<std::int32_t>("p.tag");
  const std::size_t n = s.p_.size();
  for (const auto* a : {&s.p_.y, &s.p_.vx, &s.p_.vy, &s.p_.omega, &s.p_.radius, &s.p_.lever, &s.p_.mass, &s.p_.inv_mass,
                        &s.p_.inv_inertia})
    if (a->size() != n) throw std::runtime_error("'" + path + "': particle arrays have different lengths");

  if (r.get_scalar<std::int32_t>("prepared") == 0) return s;  // saved before the first step
  s.f_.fx = r.get<double>("f.fx");
  s.f_.fy = r.get<double>("f.fy");
  s.f_.torque = r.get<double>("f.torque");
  s.wall_history_ = r.get<std::array<double, 4>>("wall_history");
  s.pair_history_ = r.get<double>("pair_history");
  s.pair_bridge_ = r.get<std::uint8_t>("pair_bridge");
  s.wall_bridge_ = r.get<std::array<std::uint8_t, 4>>("wall_bridge");
  s.list_.set_cutoff(r.get_scalar<double>("list.skin"), r.get_scalar<double>("list.range"));
  auto row_start = r.get<std::int32_t>("list.row_start");
  auto neighbors = r.get<std::int32_t>("list.neighbors");
  if (row_start.size() != n + 1 || neighbors.size() != s.pair_history_.size() ||
      s.pair_bridge_.size() != s.pair_history_.size() || s.wall_bridge_.size() != n || s.wall_history_.size() != n ||
      static_cast<std::size_t>(row_start.back()) != neighbors.size())
    throw std::runtime_error("'" + path + "': neighbour list does not match the particles");
  s.list_.restore(r.get<double>("list.x_ref"), r.get<double>("list.y_ref"), std::move(row_start), std::move(neighbors));
  s.set_wall_reach();
  s.size_scratch();
  s.prepared_ = true;
  return s;
}

}  // namespace spa
