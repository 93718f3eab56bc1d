#include "limbmatch/io/limb_json.hpp"

#include "limbmatch/model/anthropometry.hpp"

namespace limbmatch {

namespace {

void check_on_link(ObjectReader& r, std::string_view key, double x, double length) {
  r.require(key, x >= 0.0 && x <= length,
            "must lie on the link, in [0, " + format_number(length) + "] m; got " +
                format_number(x));
}

PointMass parse_point_mass(const Json& j, const std::string& path, double length,
                           Diagnostics& diag) {
  ObjectReader r(j, path, diag);
  PointMass p;
  p.mass = r.number("mass");
  p.position = r.number("position");
  r.require("mass", p.mass >= 0.0, "must be >= 0 kg; got " + format_number(p.mass));
  if (length > 0.0) check_on_link(r, "position", p.position, length);
  r.finish();
  return p;
}

Segment parse_segment(const Json& j, const std::string& path, double length, Diagnostics& diag) {
  ObjectReader r(j, path, diag);
  const double mass = r.number("mass");
  const double com = r.number("com");
  const auto inertia_com = r.optional_number("inertia_com");
  const auto inertia_proximal = r.optional_number("inertia_proximal");
  r.require("mass", mass >= 0.0, "must be >= 0 kg; got " + format_number(mass));
  if (length > 0.0) check_on_link(r, "com", com, length);
  Segment s{mass, com, 0.0};
  if (r.is_object() && inertia_com.has_value() == inertia_proximal.has_value()) {
    diag.add(path, "give exactly one of inertia_com and inertia_proximal");
  } else if (inertia_com) {
    s.inertia_com = *inertia_com;
    r.require("inertia_com", *inertia_com >= 0.0,
              "must be >= 0 kg m^2; got " + format_number(*inertia_com));
  } else if (inertia_proximal) {
    s = segment_from_proximal_inertia(mass, com, *inertia_proximal);
    r.require("inertia_proximal", s.inertia_com >= 0.0,
              "must be at least mass * com^2 = " + format_number(mass * com * com) +
                  " kg m^2 (parallel-axis theorem); got " + format_number(*inertia_proximal));
  }
  r.finish();
  return s;
}

Segment parse_cone(const Json& j, const std::string& path, double length, Diagnostics& diag) {
  ObjectReader r(j, path, diag);
  TruncatedCone cone;
  cone.length = r.number("length");
  cone.radius_proximal = r.number("radius_proximal");
  cone.radius_distal = r.number("radius_distal");
  cone.density = r.number("density");
  const double start = r.number("start", 0.0);
  const std::string model = r.choice("inertia", {"slender", "solid"}, "slender");
  r.require("length", cone.length > 0.0, "must be > 0 m; got " + format_number(cone.length));
  r.require("radius_proximal", cone.radius_proximal >= 0.0,
            "must be >= 0 m; got " + format_number(cone.radius_proximal));
  r.require("radius_distal", cone.radius_distal >= 0.0,
            "must be >= 0 m; got " + format_number(cone.radius_distal));
  r.require("density", cone.density > 0.0,
            "must be > 0 kg/m^3; got " + format_number(cone.density));
  if (length > 0.0)
    r.require("start", start >= 0.0 && start + cone.length <= length * (1.0 + 1e-12),
              "the cone [start, start + length] = [" + format_number(start) + ", " +
                  format_number(start + cone.length) + "] m must lie on the link [0, " +
                  format_number(length) + "] m");
  r.finish();
  Segment s = truncated_cone(cone, model == "solid" ? ConeInertia::solid : ConeInertia::slender);
  s.com += start;
  return s;
}

}  // namespace

Link parse_link(const Json& j, const std::string& path, Diagnostics& diag) {
  ObjectReader r(j, path, diag);
  Link link;
  link.length = r.number("length");
  r.require("length", link.length > 0.0, "must be > 0 m; got " + format_number(link.length));
  if (const Json* masses = r.array("masses", false))
    for (std::size_t i = 0; i < masses->size(); ++i)
      link.masses.push_back(
          parse_point_mass((*masses)[i], index_path(r.path("masses"), i), link.length, diag));
  if (const Json* segments = r.array("segments", false))
    for (std::size_t i = 0; i < segments->size(); ++i)
      link.segments.push_back(
          parse_segment((*segments)[i], index_path(r.path("segments"), i), link.length, diag));
  if (const Json* cones = r.array("cones", false))
    for (std::size_t i = 0; i < cones->size(); ++i)
      link.segments.push_back(
          parse_cone((*cones)[i], index_path(r.path("cones"), i), link.length, diag));
  r.finish();
  return link;
}

Limb parse_limb(const Json& j, const std::string& path, Diagnostics& diag) {
  ObjectReader r(j, path, diag);
  Limb limb;
  r.string("description", "");
  if (const Json* thigh = r.member("thigh", true))
    limb.thigh = parse_link(*thigh, r.path("thigh"), diag);
  if (const Json* shank = r.member("shank", true))
    limb.shank = parse_link(*shank, r.path("shank"), diag);
  r.finish();
  if (!diag.empty()) return limb;
  // The swing is defined only with a positive definite mass matrix at every
  // knee angle: det = J1 J2 + l1^2 (M2 J2 - S2^2) > 0.
  const LinkMoments m1 = moments(limb.thigh), m2 = moments(limb.shank);
  const double l1 = limb.thigh.length;
  if (m2.second <= 0.0) {
    diag.add(r.path("shank"), "carries no mass away from the knee: the swing is undefined");
  } else {
    const double det = m1.second * m2.second + l1 * l1 * (m2.mass * m2.second - m2.first * m2.first);
    if (!(det > 1e-12 * (m1.second + m2.mass * l1 * l1) * m2.second))
      diag.add(path, "degenerate limb: a thigh without inertia and a shank with all its mass at "
                     "one point make the mass matrix singular at full extension");
  }
  return limb;
}

namespace {

Limb parse_anthropometry(const Json& j, const std::string& path, Diagnostics& diag) {
  ObjectReader r(j, path, diag);
  std::vector<std::string> names;
  for (const auto& t : anthropometric_tables()) names.push_back(t.name);
  AnthropometrySpec spec;
  spec.table = r.choice("table", names, "winter2009");
  const AnthropometricTable& table = *find_anthropometric_table(spec.table);
  spec.body_mass = r.number("body_mass");
  r.require("body_mass", spec.body_mass > 0.0 && spec.body_mass < 500.0,
            "must be a body mass in (0, 500) kg; got " + format_number(spec.body_mass));
  const auto height = r.optional_number("height");
  const auto thigh = r.optional_number("thigh_length");
  const auto shank = r.optional_number("shank_length");
  spec.foot = r.boolean("foot", true);
  if (height) r.require("height", *height > 0.0 && *height < 3.0,
                        "must be a body height in (0, 3) m; got " + format_number(*height));
  // Segment lengths: given, else from the height by the table's proportions,
  // else the table's mean lengths.
  auto length = [&](const std::optional<double>& given, double per_height, double mean,
                    const char* key) {
    if (given) {
      r.require(key, *given > 0.0 && *given < 1.5,
                "must be a segment length in (0, 1.5) m; got " + format_number(*given));
      return *given;
    }
    if (height && per_height > 0.0) return per_height * *height;
    if (mean > 0.0) return mean;
    diag.add(r.path(key), "missing: table " + table.name +
                              " gives no segment proportions; give the length or the height");
    return 1.0;
  };
  spec.thigh_length = length(thigh, table.thigh_per_height, table.mean_thigh_length, "thigh_length");
  spec.shank_length = length(shank, table.shank_per_height, table.mean_shank_length, "shank_length");
  r.finish();
  return anthropometric_limb(table, spec);
}

}  // namespace

Limb parse_reference(const Json& j, const std::string& path, Diagnostics& diag) {
  if (j.is_object() && j.contains("anthropometry")) {
    ObjectReader r(j, path, diag);
    r.string("description", "");
    Limb limb;
    if (const Json* a = r.member("anthropometry", true))
      limb = parse_anthropometry(*a, r.path("anthropometry"), diag);
    r.finish();
    return limb;
  }
  return parse_limb(j, path, diag);
}

Limb load_limb_file(const std::string& filename) {
  const Json doc = load_json_file(filename);
  Diagnostics diag;
  Limb limb;
  if (doc.is_object() && doc.contains("reference") && !doc.contains("thigh"))
    limb = parse_reference(doc["reference"], "reference", diag);
  else
    limb = parse_limb(doc, "", diag);
  diag.throw_if_any(filename);
  return limb;
}

Json link_to_json(const Link& link) {
  Json j;
  j["length"] = link.length;
  j["masses"] = Json::array();
  for (const auto& p : link.masses) j["masses"].push_back({{"mass", p.mass}, {"position", p.position}});
  if (!link.segments.empty()) {
    j["segments"] = Json::array();
    for (const auto& s : link.segments)
      j["segments"].push_back({{"mass", s.mass}, {"com", s.com}, {"inertia_com", s.inertia_com}});
  }
  return j;
}

Json limb_to_json(const Limb& limb) {
  return {{"thigh", link_to_json(limb.thigh)}, {"shank", link_to_json(limb.shank)}};
}

}  // namespace limbmatch
