#include "node/live/snapshot.hpp"

#include <cmath>
#include <string>

#include "config/exercise.hpp"
#include "node/io/usage_error.hpp"
#include "node/live/local_flight.hpp"
#include "node/live/world_view.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"

namespace disnode::node {

void check_view(render::View view, const LocalFlight& flight) {
  bool piloted = false;
  for (std::size_t i = 0; i < flight.fleet().size(); ++i) {
    piloted = piloted || flight.setup(i).initial.status == dyn::FlightStatus::piloted;
  }
  check_view(view, piloted);
}

void check_view(render::View view, bool piloted) {
  if (view == render::View::cockpit && !piloted) {
    throw UsageError(
        "--view cockpit needs a piloted aircraft (status 0) among this node's "
        "aircraft; choose chase, tower or map");
  }
}

render::View default_view(const config::Exercise& exercise) {
  if (exercise.aircraft.empty()) return render::View::map;
  for (const config::AircraftSetup& setup : exercise.aircraft) {
    if (setup.initial.status == dyn::FlightStatus::piloted) return render::View::cockpit;
  }
  return render::View::chase;
}

render::WorldSnapshot world_at(const config::Exercise& exercise, render::View view, double at_s,
                               double trail_s, double rate_hz) {
  LocalFlight flight(exercise, dyn::OrientationMethod::quaternion);
  check_view(view, flight);
  if (flight.fleet().size() == 0 && view != render::View::map) {
    throw UsageError("--view " + std::string(render::view_name(view)) +
                     " needs an aircraft to look at; this exercise has none");
  }
  const dyn::TangentPlane plane(dyn::geodetic_from_deg(
      exercise.origin.latitude_deg, exercise.origin.longitude_deg, exercise.origin.altitude_m));
  WorldView world_view(view, trail_s);

  // fly up to the frame's time, keeping the trails
  const double dt_s = 1.0 / rate_hz;
  const long frames = std::lround(at_s / dt_s);
  flight.apply_controls(0.0);
  for (long k = 0;; ++k) {
    const double t_s = static_cast<double>(k) * dt_s;
    const render::WorldSnapshot& world = world_view.update(t_s, flight, nullptr, plane);
    if (k == frames) return world;
    flight.next_frame(dt_s, static_cast<double>(k + 1) * dt_s);
  }
}

int snapshot(const SnapshotOptions& options) {
  const config::Exercise exercise = config::load_exercise(options.exercise);
  const render::WorldSnapshot world =
      world_at(exercise, options.view.value_or(default_view(exercise)), options.at_s,
               options.trail_s, options.rate_hz);
  render::Renderer renderer({.width = options.width, .height = options.height});
  render::write_png(options.out, renderer.render(world));
  return 0;
}

}  // namespace disnode::node
