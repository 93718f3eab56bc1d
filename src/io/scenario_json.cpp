#include "limbmatch/io/scenario_json.hpp"

#include <cmath>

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

Surface parse_surface(const Json& j, const std::string& path, Diagnostics& diag) {
  ObjectReader r(j, path, diag);
  Surface s;
  const bool has_kind = r.has("kind");
  const std::string kind = r.choice("kind", {"wall", "ground", "half_plane"}, "");
  if (r.is_object() && !has_kind) diag.add(r.path("kind"), "missing required field");
  s.restitution = r.number("restitution", 0.0);
  r.require("restitution", s.restitution >= 0.0 && s.restitution <= 1.0,
            "must lie in [0, 1]; got " + format_number(s.restitution));
  const std::string knee = r.choice("knee", {"rigid", "impulse"}, "rigid");
  const KneeImpact k = knee == "impulse" ? KneeImpact::impulse : KneeImpact::rigid;
  if (kind == "wall") {
    const double x = r.number("x");
    r.require("x", x != 0.0, "must not be 0: the wall would pass through the hip");
    s = make_wall(x, s.restitution, k);
  } else if (kind == "ground") {
    const double y = r.number("y");
    r.require("y", y < 0.0, "must be < 0 m (below the hip); got " + format_number(y));
    s = make_ground(y, s.restitution, k);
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
    if (point && normal && normal->norm() > 0.0)
      r.require("point", surface_gap(s, Vec2::Zero()) > 0.0,
                "the hip must lie on the free side of the boundary (the normal points out of "
                "the obstacle); got a hip gap of " +
                    format_number(surface_gap(s, Vec2::Zero())) + " m");
  }
  r.finish();
  return s;
}

std::vector<TorqueKnot> parse_torques(const Json& arr, const std::string& path,
                                      Diagnostics& diag) {
  std::vector<TorqueKnot> table;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    ObjectReader r(arr[i], index_path(path, i), diag);
    TorqueKnot k;
    k.t = r.number("t");
    k.hip = r.number("hip", 0.0);
    k.knee = r.number("knee", 0.0);
    if (!table.empty())
      r.require("t", k.t > table.back().t,
                "must be greater than the previous knot's " + format_number(table.back().t) +
                    " s; got " + format_number(k.t));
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

Scenario parse_scenario(const Json& j, const std::string& path, Diagnostics& diag) {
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
  r.require("duration", sc.duration > 0.0, "must be > 0 s; got " + format_number(sc.duration));
  sc.sample_interval = r.number("sample_interval", sc.sample_interval);
  r.require("sample_interval", sc.sample_interval > 0.0,
            "must be > 0 s; got " + format_number(sc.sample_interval));
  if (sc.duration > 0.0 && sc.sample_interval > 0.0)
    r.require("sample_interval", sc.duration / sc.sample_interval <= 1e7,
              "gives more than 10^7 samples over the duration; choose a larger interval");
  sc.gravity = r.number("gravity", sc.gravity);
  r.require("gravity", sc.gravity >= 0.0,
            "must be >= 0 m/s^2; got " + format_number(sc.gravity));
  sc.knee_lock = r.boolean("knee_lock", sc.knee_lock);
  if (sc.knee_lock && sc.initial.knee < 0.0)
    diag.add(join_path(r.path("initial"), "knee"),
             "must be >= 0 rad with knee_lock on (the stop forbids hyperextension); got " +
                 format_number(sc.initial.knee));
  if (const Json* surfaces = r.array("surfaces", false))
    for (std::size_t i = 0; i < surfaces->size(); ++i)
      sc.surfaces.push_back(
          parse_surface((*surfaces)[i], index_path(r.path("surfaces"), i), diag));
  if (const Json* tol = r.member("tolerance", false)) {
    ObjectReader rt(*tol, r.path("tolerance"), diag);
    sc.tolerance.relative = rt.number("relative", sc.tolerance.relative);
    sc.tolerance.absolute = rt.number("absolute", sc.tolerance.absolute);
    rt.require("relative", sc.tolerance.relative >= 1e-15 && sc.tolerance.relative < 1.0,
               "must lie in [1e-15, 1); got " + format_number(sc.tolerance.relative));
    rt.require("absolute", sc.tolerance.absolute >= 1e-15 && sc.tolerance.absolute < 1.0,
               "must lie in [1e-15, 1); got " + format_number(sc.tolerance.absolute));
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
    const long long n = rs.integer("after_events", 0);
    rs.require("after_events", n >= 0 && n <= 1000000,
               "must be a count in [0, 10^6] (0 = never); got " + std::to_string(n));
    sc.stop.after_events = static_cast<int>(std::clamp(n, 0LL, 1000000LL));
    rs.finish();
  }
  const long long cap = r.integer("max_events", sc.max_events);
  r.require("max_events", cap >= 1 && cap <= 1000000,
            "must be a count in [1, 10^6]; got " + std::to_string(cap));
  sc.max_events = static_cast<int>(std::clamp(cap, 1LL, 1000000LL));
  sc.max_step = r.number("max_step", sc.max_step);
  r.require("max_step", sc.max_step > 0.0, "must be > 0 s; got " + format_number(sc.max_step));
  if (const Json* torques = r.array("torques", false))
    sc.torques = parse_torques(*torques, r.path("torques"), diag);
  r.finish();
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
  j["torques"] = Json::array();
  for (const TorqueKnot& k : sc.torques)
    j["torques"].push_back({{"t", k.t}, {"hip", k.hip}, {"knee", k.knee}});
  return j;
}

}  // namespace limbmatch
