#include "limbmatch/io/scenario_json.hpp"

#include <cmath>

#include "limbmatch/sim/validate.hpp"

namespace limbmatch {

namespace {

// A required [x, y] pair of finite numbers.
std::optional<Vec2> parse_pair(ObjectReader& r, std::string_view key) {
  const Json* j = r.member(key, true);
  if (!j) return std::nullopt;
  if (!j->is_array() || j->size() != 2 || !(*j)[0].is_number() || !(*j)[1].is_number()) {
    r.diagnostics().add(r.path(key), "must be an array of two numbers [x, y], got " +
                                         (j->is_array() ? j->dump() : type_name(*j)));
    return std::nullopt;
  }
  const Vec2 v((*j)[0].get<double>(), (*j)[1].get<double>());
  if (!v.allFinite()) {
    r.diagnostics().add(r.path(key), "must be finite");
    return std::nullopt;
  }
  return v;
}

// The JSON forms of a surface: a wall by its x, a ground by its y, a
// half-plane by a point and a normal of any length (normalised here).
Surface read_surface(const Json& j, const std::string& path, Diagnostics& diag) {
  ObjectReader r(j, path, diag);
  Surface s;
  const bool has_kind = r.has("kind");
  const std::string kind = r.choice("kind", {"wall", "ground", "half_plane"}, "");
  if (r.is_object() && !has_kind) diag.add(r.path("kind"), "missing required field");
  s.restitution = r.number("restitution", 0.0);
  const std::string knee = r.choice("knee", {"rigid", "impulse"}, "rigid");
  const KneeImpact k = knee == "impulse" ? KneeImpact::impulse : KneeImpact::rigid;
  if (kind == "wall") {
    s = make_wall(r.number("x"), s.restitution, k);
  } else if (kind == "ground") {
    s = make_ground(r.number("y"), s.restitution, k);
  } else if (kind == "half_plane") {
    const auto point = parse_pair(r, "point");
    const auto normal = parse_pair(r, "normal");
    s.kind = SurfaceKind::half_plane;
    s.knee = k;
    if (point) s.point = *point;
    if (normal) {
      if (normal->norm() > 0.0) {
        // Normalised, but a unit vector is kept bit for bit so that the
        // resolved scenario reads back to itself.
        s.normal = std::abs(normal->norm() - 1.0) <= 1e-15 ? *normal : normal->normalized();
      } else {
        diag.add(r.path("normal"), "must not be the zero vector");
      }
    }
    // Which side the hip is on is said at the point, and needs the normal.
    if (!normal || normal->norm() == 0.0) diag.leave_unchecked(r.path("point"));
  }
  r.finish();
  return s;
}

std::vector<TorqueKnot> read_torques(const Json& arr, const std::string& path,
                                     Diagnostics& diag) {
  std::vector<TorqueKnot> table;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    ObjectReader r(arr[i], index_path(path, i), diag);
    TorqueKnot k;
    k.t = r.number("t");
    k.hip = r.number("hip", 0.0);
    k.knee = r.number("knee", 0.0);
    r.finish();
    table.push_back(k);
  }
  return table;
}

std::string_view kind_name(SurfaceKind k) {
  switch (k) {
    case SurfaceKind::wall: return "wall";
    case SurfaceKind::ground: return "ground";
    case SurfaceKind::half_plane: return "half_plane";
  }
  return "?";
}

}  // namespace

Scenario read_scenario(const Json& j, const std::string& path, Diagnostics& diag) {
  ObjectReader r(j, path, diag);
  Scenario sc;
  if (const Json* init = r.member("initial", false)) {
    ObjectReader ri(*init, r.path("initial"), diag);
    sc.initial.hip = ri.number("hip", 0.0);
    sc.initial.knee = ri.number("knee", 0.0);
    sc.initial.hip_rate = ri.number("hip_rate", 0.0);
    sc.initial.knee_rate = ri.number("knee_rate", 0.0);
    ri.finish();
  }
  sc.duration = r.number("duration", sc.duration);
  sc.sample_interval = r.number("sample_interval", sc.sample_interval);
  sc.gravity = r.number("gravity", sc.gravity);
  sc.knee_lock = r.boolean("knee_lock", sc.knee_lock);
  if (const Json* surfaces = r.array("surfaces", false))
    for (std::size_t i = 0; i < surfaces->size(); ++i)
      sc.surfaces.push_back(read_surface((*surfaces)[i], index_path(r.path("surfaces"), i), diag));
  if (const Json* tol = r.member("tolerance", false)) {
    ObjectReader rt(*tol, r.path("tolerance"), diag);
    sc.tolerance.relative = rt.number("relative", sc.tolerance.relative);
    sc.tolerance.absolute = rt.number("absolute", sc.tolerance.absolute);
    rt.finish();
  }
  const std::string stepper =
      r.choice("stepper", {"dop853", "dopri5", "bulirsch_stoer"}, "dop853");
  sc.stepper = stepper == "bulirsch_stoer" ? StepperKind::bulirsch_stoer
               : stepper == "dopri5"       ? StepperKind::dopri5
                                           : StepperKind::dop853;
  if (const Json* stop = r.member("stop", false)) {
    ObjectReader rs(*stop, r.path("stop"), diag);
    sc.stop.first_contact = rs.boolean("first_contact", false);
    sc.stop.after_events = rs.int_number("after_events", 0);
    rs.finish();
  }
  sc.max_events = r.int_number("max_events", sc.max_events);
  sc.max_step = r.number("max_step", sc.max_step);
  sc.max_steps = r.int_number("max_steps", sc.max_steps);
  if (const Json* torques = r.array("torques", false))
    sc.torques = read_torques(*torques, r.path("torques"), diag);
  r.finish();
  return sc;
}

Scenario parse_scenario(const Json& j, const std::string& path, Diagnostics& diag) {
  Scenario sc = read_scenario(j, path, diag);
  diag.add_all(path, validate(sc));
  return sc;
}

Json scenario_to_json(const Scenario& sc) {
  Json j;
  j["initial"] = {{"hip", sc.initial.hip},
                  {"knee", sc.initial.knee},
                  {"hip_rate", sc.initial.hip_rate},
                  {"knee_rate", sc.initial.knee_rate}};
  j["duration"] = sc.duration;
  j["sample_interval"] = sc.sample_interval;
  j["gravity"] = sc.gravity;
  j["knee_lock"] = sc.knee_lock;
  j["surfaces"] = Json::array();
  for (const Surface& s : sc.surfaces) {
    Json o;
    o["kind"] = kind_name(s.kind);
    if (s.kind == SurfaceKind::wall) o["x"] = s.point.x();
    if (s.kind == SurfaceKind::ground) o["y"] = s.point.y();
    if (s.kind == SurfaceKind::half_plane) {
      o["point"] = {s.point.x(), s.point.y()};
      o["normal"] = {s.normal.x(), s.normal.y()};
    }
    o["restitution"] = s.restitution;
    o["knee"] = s.knee == KneeImpact::impulse ? "impulse" : "rigid";
    j["surfaces"].push_back(o);
  }
  j["tolerance"] = {{"relative", sc.tolerance.relative}, {"absolute", sc.tolerance.absolute}};
  j["stepper"] = to_string(sc.stepper);
  j["stop"] = {{"first_contact", sc.stop.first_contact},
               {"after_events", sc.stop.after_events}};
  j["max_events"] = sc.max_events;
  j["max_step"] = sc.max_step;
  j["max_steps"] = sc.max_steps;
  j["torques"] = Json::array();
  for (const TorqueKnot& k : sc.torques)
    j["torques"].push_back({{"t", k.t}, {"hip", k.hip}, {"knee", k.knee}});
  return j;
}

}  // namespace limbmatch
