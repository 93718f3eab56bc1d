#include "limbmatch/io/limb_json.hpp"

#include <stdexcept>

#include "limbmatch/model/anthropometry.hpp"
#include "limbmatch/model/validate.hpp"

namespace limbmatch {

namespace {

PartRole read_role(ObjectReader& r) {
  return r.choice("role", {"prosthesis", "residual_limb"}, "prosthesis") == "residual_limb"
             ? PartRole::residual_limb
             : PartRole::prosthesis;
}

void put_role(std::vector<PartRole>* roles, PartRole role) {
  if (roles) roles->push_back(role);
}

PointMass read_point_mass(const Json& j, const std::string& path, Diagnostics& diag,
                          std::vector<PartRole>* roles) {
  ObjectReader r(j, path, diag);
  put_role(roles, read_role(r));
  PointMass p;
  p.mass = r.number("mass");
  p.position = r.number("position");
  r.finish();
  return p;
}

// Where a cone sits on a link of `length` (unknown when 0): on it.
void require_on_link(ObjectReader& r, double start, double cone_length, double length) {
  if (length > 0.0)
    r.require("start", start >= 0.0 && start + cone_length <= length * (1.0 + 1e-12),
              "the cone [start, start + length] = [" + format_number(start) + ", " +
                  format_number(start + cone_length) + "] m must lie on the link [0, " +
                  format_number(length) + "] m");
}

// A segment's `"cone"`: the shape limbmatch wrote beside a segment it made
// from a cone. A description for drawings (the segment's own fields are what
// the dynamics uses), checked as a cone's shape is.
ConeShape read_cone_description(const Json& j, const std::string& path, double length, Diagnostics& diag) {
  ObjectReader r(j, path, diag);
  ConeShape c;
  c.start = r.number("start", 0.0);
  c.length = r.number("length");
  c.radius_proximal = r.number("radius_proximal");
  c.radius_distal = r.number("radius_distal");
  c.density = r.number("density");
  r.finish();
  diag.add_all(path, validate(TruncatedCone{c.length, c.radius_proximal, c.radius_distal, c.density}));
  require_on_link(r, c.start, c.length, length);
  return c;
}

// A segment; one given by its inertia about the proximal joint is converted,
// and that JSON-only form checked here (validate() sees only inertia_com).
Segment read_segment(const Json& j, const std::string& path, double length, Diagnostics& diag,
                     std::vector<PartRole>* roles, SegmentCones* cones) {
  ObjectReader r(j, path, diag);
  put_role(roles, read_role(r));
  std::optional<ConeShape> cone;
  if (const Json* c = r.member("cone", false)) cone = read_cone_description(*c, r.path("cone"), length, diag);
  if (cones) cones->push_back(cone);
  const double mass = r.number("mass");
  const double com = r.number("com");
  const auto inertia_com = r.optional_number("inertia_com");
  const auto inertia_proximal = r.optional_number("inertia_proximal");
  Segment s{mass, com, 0.0};
  if (r.is_object() && inertia_com.has_value() == inertia_proximal.has_value()) {
    diag.add_form(path, "give exactly one of inertia_com and inertia_proximal");
  } else if (inertia_com) {
    s.inertia_com = *inertia_com;
  } else if (inertia_proximal) {
    s = segment_from_proximal_inertia(mass, com, *inertia_proximal);
    diag.alias(r.path("inertia_com"), r.path("inertia_proximal"), false);
    r.require("inertia_proximal", s.inertia_com >= 0.0,
              "must be at least mass * com^2 = " + format_number(mass * com * com) +
                  " kg m^2 (parallel-axis theorem); got " + format_number(*inertia_proximal));
  }
  r.finish();
  return s;
}

// A cone is a JSON-only form of a segment: its own fields and where it
// starts are checked here, the segment it becomes by validate().
Segment read_cone(const Json& j, const std::string& path, double length, Diagnostics& diag,
                  std::vector<PartRole>* roles, SegmentCones* cones) {
  ObjectReader r(j, path, diag);
  put_role(roles, read_role(r));
  TruncatedCone cone;
  cone.length = r.number("length");
  cone.radius_proximal = r.number("radius_proximal");
  cone.radius_distal = r.number("radius_distal");
  cone.density = r.number("density");
  const double start = r.number("start", 0.0);
  const std::string model = r.choice("inertia", {"slender", "solid"}, "slender");
  r.finish();
  diag.add_all(path, validate(cone));
  require_on_link(r, start, cone.length, length);
  if (cones) cones->push_back(ConeShape{start, cone.length, cone.radius_proximal, cone.radius_distal, cone.density});
  Segment s = truncated_cone(cone, model == "solid" ? ConeInertia::solid : ConeInertia::slender);
  s.com += start;
  return s;
}

}  // namespace

Link read_link(const Json& j, const std::string& path, Diagnostics& diag,
               std::vector<PartRole>* mass_roles, std::vector<PartRole>* segment_roles,
               SegmentCones* segment_cones) {
  ObjectReader r(j, path, diag);
  Link link;
  link.length = r.number("length");
  if (const Json* masses = r.array("masses", false))
    for (std::size_t i = 0; i < masses->size(); ++i)
      link.masses.push_back(read_point_mass((*masses)[i], index_path(r.path("masses"), i), diag, mass_roles));
  if (const Json* segments = r.array("segments", false))
    for (std::size_t i = 0; i < segments->size(); ++i)
      link.segments.push_back(read_segment((*segments)[i], index_path(r.path("segments"), i), link.length, diag,
                                          segment_roles, segment_cones));
  if (const Json* cones = r.array("cones", false))
    for (std::size_t i = 0; i < cones->size(); ++i) {
      // The cone's segment follows the JSON segments; its problems are the cone's.
      diag.alias(index_path(r.path("segments"), link.segments.size()),
                 index_path(r.path("cones"), i), true);
      link.segments.push_back(
          read_cone((*cones)[i], index_path(r.path("cones"), i), link.length, diag, segment_roles, segment_cones));
    }
  r.finish();
  return link;
}

Link parse_link(const Json& j, const std::string& path, Diagnostics& diag) {
  Link link = read_link(j, path, diag);
  diag.add_all(path, validate(link));
  return link;
}

Limb parse_limb(const Json& j, const std::string& path, Diagnostics& diag, LimbCones* cones) {
  ObjectReader r(j, path, diag);
  Limb limb;
  r.string("description", "");
  if (const Json* thigh = r.member("thigh", true))
    limb.thigh = read_link(*thigh, r.path("thigh"), diag, nullptr, nullptr, cones ? &cones->thigh : nullptr);
  if (const Json* shank = r.member("shank", true))
    limb.shank = read_link(*shank, r.path("shank"), diag, nullptr, nullptr, cones ? &cones->shank : nullptr);
  r.finish();
  diag.add_all(path, validate(limb));
  return limb;
}

namespace {

// `"amputation": {"level": 0.35}` (a fraction of the thigh) or
// `{"length": 0.16}` (metres from the hip), optionally with
// "confine_free_masses": false.
std::optional<Amputation> read_amputation(const Json& j, const std::string& path,
                                          const AnthropometricTable& table,
                                          const AnthropometrySpec& spec, Diagnostics& diag) {
  ObjectReader r(j, path, diag);
  if (!r.is_object()) {
    diag.add(path, "must be an object {\"level\": fraction} or {\"length\": metres}");
    return std::nullopt;
  }
  const auto level = r.optional_number("level");
  const auto length = r.optional_number("length");
  const bool confine = r.boolean("confine_free_masses", true);
  r.finish();
  if (level.has_value() == length.has_value()) {
    diag.add(path, "give exactly one of \"level\" (a fraction of the thigh length) and "
                   "\"length\" (metres from the hip)");
    return std::nullopt;
  }
  const double thigh = spec.thigh_length;
  double fraction = 0.0;
  if (level) {
    if (!(*level > 0.0 && *level < 1.0)) {
      diag.add(r.path("level"), "must be a fraction of the thigh length in (0, 1); got " +
                                    format_number(*level));
      return std::nullopt;
    }
    fraction = *level;
  } else {
    if (!(*length > 0.0 && *length < thigh)) {
      diag.add(r.path("length"), "must be in (0, " + format_number(thigh) +
                                     ") m, inside the thigh; got " + format_number(*length));
      return std::nullopt;
    }
    fraction = *length / thigh;
  }
  try {
    Amputation a = amputation_at(table, spec, fraction);
    a.confine_free_masses = confine;
    return a;
  } catch (const std::invalid_argument& e) {
    diag.add(path, e.what());
    return std::nullopt;
  }
}

Limb parse_anthropometry(const Json& j, const std::string& path, Diagnostics& diag,
                         std::optional<Amputation>* amputation) {
  ObjectReader r(j, path, diag);
  std::vector<std::string> names;
  for (const auto& t : anthropometric_tables()) names.push_back(t.name);
  AnthropometrySpec spec;
  spec.table = r.choice("table", names, "winter2009");
  const AnthropometricTable& table = *find_anthropometric_table(spec.table);
  spec.body_mass = r.number("body_mass");
  const auto height = r.optional_number("height");
  // The height is JSON-only: it stands for the lengths it gives.
  if (height) r.require("height", *height > 0.0 && *height < 3.0,
                        "must be a body height in (0, 3) m; got " + format_number(*height));
  const auto thigh = r.optional_number("thigh_length");
  const auto shank = r.optional_number("shank_length");
  spec.foot = r.boolean("foot", true);
  // Segment lengths: given, else from the height by the table's proportions,
  // else the table's mean lengths.
  auto length = [&](const std::optional<double>& given, double per_height, double mean,
                    const char* key) {
    if (given) return *given;
    if (height && per_height > 0.0) {
      diag.alias(r.path(key), r.path("height"), false);
      return per_height * *height;
    }
    if (mean > 0.0) return mean;
    diag.add(r.path(key), "missing: table " + table.name +
                              " gives no segment proportions; give the length or the height");
    return 1.0;
  };
  spec.thigh_length = length(thigh, table.thigh_per_height, table.mean_thigh_length, "thigh_length");
  spec.shank_length = length(shank, table.shank_per_height, table.mean_shank_length, "shank_length");
  const Json* cut = r.member("amputation", false);
  r.finish();
  const std::size_t before = diag.problems().size();
  diag.add_all(path, validate(spec));
  if (cut && diag.problems().size() == before) {
    std::optional<Amputation> a = read_amputation(*cut, r.path("amputation"), table, spec, diag);
    if (amputation) *amputation = std::move(a);
  }
  return anthropometric_limb(table, spec);
}

}  // namespace

Limb parse_reference(const Json& j, const std::string& path, Diagnostics& diag,
                     std::optional<Amputation>* amputation, LimbCones* cones) {
  if (j.is_object() && j.contains("anthropometry")) {
    ObjectReader r(j, path, diag);
    r.string("description", "");
    Limb limb;
    if (const Json* a = r.member("anthropometry", true))
      limb = parse_anthropometry(*a, r.path("anthropometry"), diag, amputation);
    r.finish();
    return limb;
  }
  return parse_limb(j, path, diag, cones);
}

Limb parse_limb_document(const Json& doc, const std::string& source) {
  Diagnostics diag;
  Limb limb;
  if (doc.is_object() && doc.contains("reference") && !doc.contains("thigh"))
    limb = parse_reference(doc["reference"], "reference", diag);
  else
    limb = parse_limb(doc, "", diag);
  diag.throw_if_any(source);
  return limb;
}

Limb load_limb_file(const std::string& filename) {
  return parse_limb_document(load_json_file(filename), filename);
}

Json link_to_json(const Link& link, const SegmentCones& cones) {
  Json j;
  j["length"] = link.length;
  j["masses"] = Json::array();
  for (const auto& p : link.masses) j["masses"].push_back({{"mass", p.mass}, {"position", p.position}});
  if (!link.segments.empty()) {
    j["segments"] = Json::array();
    for (std::size_t i = 0; i < link.segments.size(); ++i) {
      const Segment& s = link.segments[i];
      Json seg = {{"mass", s.mass}, {"com", s.com}, {"inertia_com", s.inertia_com}};
      if (i < cones.size() && cones[i]) {
        const ConeShape& c = *cones[i];
        seg["cone"] = {{"start", c.start},
                       {"length", c.length},
                       {"radius_proximal", c.radius_proximal},
                       {"radius_distal", c.radius_distal},
                       {"density", c.density}};
      }
      j["segments"].push_back(std::move(seg));
    }
  }
  return j;
}

Json link_to_json(const Link& link, const std::vector<PartRole>& mass_roles,
                  const std::vector<PartRole>& segment_roles, const SegmentCones& cones) {
  Json j = link_to_json(link, cones);
  for (std::size_t i = 0; i < mass_roles.size() && i < link.masses.size(); ++i)
    if (mass_roles[i] == PartRole::residual_limb) j["masses"][i]["role"] = "residual_limb";
  for (std::size_t i = 0; i < segment_roles.size() && i < link.segments.size(); ++i)
    if (segment_roles[i] == PartRole::residual_limb) j["segments"][i]["role"] = "residual_limb";
  return j;
}

Json limb_to_json(const Limb& limb, const LimbCones& cones) {
  return {{"thigh", link_to_json(limb.thigh, cones.thigh)}, {"shank", link_to_json(limb.shank, cones.shank)}};
}

}  // namespace limbmatch
