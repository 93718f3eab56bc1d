#include "limbmatch/app/report.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "limbmatch/core/input_error.hpp"
#include "limbmatch/io/simulation_json.hpp"
#include "limbmatch/model/coefficients.hpp"
#include "report_nearest.hpp"

namespace limbmatch {

namespace {

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------- text

std::string escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Four significant digits, as the summary shows figures (and its test reads
// them: Python's "%.4g" is the same).
std::string num(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", x);
  return text;
}
std::string signed_num(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%+.4g", x);
  return text;
}

// A change in percent: round-off off the healthy leg's mass reads as none.
std::string change_text(double percent) { return std::abs(percent) < 1e-9 ? "+0" : signed_num(percent); }

// JSON for a <script> block: "</" never closes it early ("<\/" is the same
// JSON string).
std::string script_json(const Json& j) {
  std::string s = j.dump();
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<' && i + 1 < s.size() && s[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += s[i];
    }
  }
  return out;
}

// A plotted value to 6 significant digits: a plot shows no more, and the
// page stays small.
double plotted(double x) {
  // printf's "%.6g" read back (to_chars with a precision is printf's text).
  char text[32];
  const auto written = std::to_chars(text, text + sizeof text, x, std::chars_format::general, 6);
  double y = x;
  std::from_chars(text, written.ptr, y);
  return y;
}

double number(const Json& j, const char* key, double otherwise = 0.0) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : otherwise;
}

std::string objective_phrase(const std::string& objective) {
  if (objective == "min_mass") return "lightest";
  if (objective == "max_mass") return "heaviest";
  if (objective == "min_ratio") return "lowest thigh/shank mass ratio";
  if (objective == "max_ratio") return "highest thigh/shank mass ratio";
  if (objective == "closest") return "closest to the given design";
  return objective;
}

// ---------------------------------------------------------------- the run's parts

const Json* design_by_label(const Json& results, const std::string& label) {
  for (const Json& d : results.at("designs"))
    if (d.value("label", std::string()) == label) return &d;
  return nullptr;
}

// The found answers of results.json's `best`, in the job's order.
std::vector<const Json*> found_best(const Json& results) {
  std::vector<const Json*> out;
  for (const Json& b : results.at("best"))
    if (b.value("found", false)) out.push_back(&b);
  return out;
}

// The objective whose answer the swing shows: min_mass, else the first found.
const Json* lightest(const Json& results) {
  const auto found = found_best(results);
  for (const Json* b : found)
    if (b->at("objective") == "min_mass") return b;
  return found.empty() ? nullptr : found.front();
}

double link_mass(const Json& link) {
  double m = 0.0;
  for (const char* kind : {"masses", "segments"})
    if (link.contains(kind))
      for (const Json& p : link.at(kind)) m += number(p, "mass");
  return m;
}

double limb_mass(const Json& limb) { return link_mass(limb.at("thigh")) + link_mass(limb.at("shank")); }

std::string match_text(const Json& match) {
  if (match.is_string()) return match.get<std::string>();
  std::string s = match.value("level", std::string("similar"));
  if (match.contains("lambda"))
    s += ", lambda in [" + num(match["lambda"][0].get<double>()) + ", " +
         num(match["lambda"][1].get<double>()) + "]";
  return s;
}

std::string reference_text(const Json& results) {
  const Json& ref = results.at("job").at("reference");
  const Json& limb = results.at("reference_limb");
  std::string s;
  if (ref.contains("anthropometry")) {
    const Json& a = ref.at("anthropometry");
    s = "anthropometric preset " + a.value("table", std::string("?"));
    if (a.contains("body_mass")) s += ", body mass " + num(a["body_mass"].get<double>()) + " kg";
    if (a.contains("height")) s += ", height " + num(a["height"].get<double>()) + " m";
    s += ": ";
  } else {
    s = "limb: ";
  }
  s += "thigh " + num(number(limb["thigh"], "length")) + " m, " + num(link_mass(limb["thigh"])) +
       " kg; shank " + num(number(limb["shank"], "length")) + " m, " +
       num(link_mass(limb["shank"])) + " kg; " + num(limb_mass(limb)) + " kg in all";
  return s;
}

std::string range_text(const Json& r, const char* unit) {
  return "[" + num(r[0].get<double>()) + ", " + num(r[1].get<double>()) + "] " + unit;
}

// "m1a in [0, 8] kg at l1a in [0, 0.6] m" per free mass, per link.
std::string design_space_html(const Json& design) {
  std::string out = "<ul>";
  for (const char* link : {"thigh", "shank"}) {
    const Json& l = design.at(link);
    out += "<li>" + std::string(link) + " (" + num(number(l, "length")) + " m): ";
    bool first = true;
    for (const Json& fm : l.at("free")) {
      const std::string name = fm.value("name", std::string());
      std::string pos = name.size() > 1 && name[0] == 'm' ? "l" + name.substr(1)
                                                          : name + (fm.contains("offset") ? "_offset" : "_position");
      out += (first ? "" : "; ") + escape(name) + " in " + range_text(fm.at("mass"), "kg") + " at " +
             escape(pos) + " in " +
             (fm.contains("offset") ? range_text(fm.at("offset"), "m") + " after the previous mass"
                                    : range_text(fm.at("position"), "m"));
      first = false;
    }
    std::size_t fixed = 0;
    if (l.contains("fixed"))
      for (const char* kind : {"masses", "segments", "cones"})
        if (l["fixed"].contains(kind)) fixed += l["fixed"][kind].size();
    if (fixed > 0) out += "; " + std::to_string(fixed) + " fixed part" + (fixed > 1 ? "s" : "");
    out += "</li>";
  }
  return out + "</ul>";
}

std::size_t scenario_count(const Json& results) {
  const Json& verify = results.at("job").at("verify");
  return verify.value("enabled", true) ? verify.at("scenarios").size() : 0;
}

// "verified on 2 scenarios", "not verified", "not simulated (verification off)".
std::string verification_text(const Json* design) {
  if (design == nullptr || !design->contains("verification")) return "not simulated (verification off)";
  const Json& v = design->at("verification");
  const std::size_t n = v.at("scenarios").size();
  if (v.value("verified", false))
    return "verified on " + std::to_string(n) + " scenario" + (n == 1 ? "" : "s");
  return "not verified" + (v.contains("reason") ? " (" + escape(v["reason"].get<std::string>()) + ")" : "");
}

// ---------------------------------------------------------------- styles

// Reference dark and solid, designs lighter and dashed, each its own marker:
// apart in colour, in grey and in print.
struct Style {
  const char* colour;
  Json dash;
  const char* shape;
};
Style design_style(std::size_t i) {
  static const Style styles[] = {
      {"#5b9bd5", Json::array({6, 3}), "square"},     {"#ed7d31", Json::array({2, 2}), "triangle-up"},
      {"#70ad47", Json::array({8, 3, 2, 3}), "diamond"}, {"#a66fc2", Json::array({12, 4}), "triangle-down"},
      {"#9e9e9e", Json::array({1, 3}), "cross"}};
  return styles[i % std::size(styles)];
}
constexpr const char* kReferenceColour = "#000000";

// The legend name of a trajectory's design.
std::string series_name(const std::string& design) {
  return design == "reference" ? "reference" : objective_phrase(design) + " (" + design + ")";
}

// The series of the plots: the reference first, then each found objective.
struct Series {
  std::vector<std::string> designs, names;
  Json colours = Json::array(), dashes = Json::array();
};
Series plot_series(const Json& results) {
  Series s;
  s.designs.push_back("reference");
  for (const Json* b : found_best(results)) s.designs.push_back(b->at("objective").get<std::string>());
  for (std::size_t i = 0; i < s.designs.size(); ++i) {
    s.names.push_back(series_name(s.designs[i]));
    s.colours.push_back(i == 0 ? kReferenceColour : design_style(i - 1).colour);
    s.dashes.push_back(i == 0 ? Json::array({1, 0}) : design_style(i - 1).dash);
  }
  return s;
}

std::size_t stride_for(std::size_t n, std::size_t max) { return n <= max ? 1 : (n + max - 1) / max; }

// The samples a curve plots: every k-th, at most kReportMaxCurvePoints, the
// last (where the swing ends) always among them.
std::vector<std::size_t> curve_points(std::size_t n) {
  std::vector<std::size_t> out;
  const std::size_t step = stride_for(n, kReportMaxCurvePoints - 1);
  for (std::size_t i = 0; i < n; i += step) out.push_back(i);
  if (!out.empty() && out.back() != n - 1) out.push_back(n - 1);
  return out;
}

// ---------------------------------------------------------------- figures

Json axis(const std::string& field, const std::string& title) {
  return {{"field", field}, {"type", "quantitative"}, {"title", title}};
}

// The angles and joint forces against time in scenario k, events marked.
ReportFigure trajectory_figure(const Json& results, const std::vector<ReportTrajectory>& trajectories,
                               std::size_t k) {
  const Series series = plot_series(results);
  Json values = Json::array();
  for (std::size_t i = 0; i < series.designs.size(); ++i)
    for (const ReportTrajectory& tr : trajectories) {
      if (tr.scenario != k || tr.design != series.designs[i]) continue;
      for (std::size_t n : curve_points(tr.samples.size())) {
        const Sample& s = tr.samples[n];
        values.push_back({{"design", series.names[i]},
                          {"t", plotted(s.t)},
                          {"hip", plotted(s.state.theta1 * 180.0 / kPi)},
                          {"knee", plotted(s.state.knee() * 180.0 / kPi)},
                          {"hip_force", plotted(s.forces.hip.norm())},
                          {"knee_force", plotted(s.forces.knee.norm())}});
      }
    }
  Json events = Json::array();
  const Json& swings = results.at("reference_swings");
  if (k < swings.size())
    for (const Json& e : swings[k].at("events")) events.push_back({{"t", e.at("t")}, {"event", e.at("kind")}});

  const Json colour = {{"field", "design"},     {"type", "nominal"},
                       {"title", "design"},     {"sort", series.names},
                       {"scale", {{"domain", series.names}, {"range", series.colours}}}};
  const Json dash = {{"field", "design"},
                     {"type", "nominal"},
                     {"sort", series.names},
                     {"scale", {{"domain", series.names}, {"range", series.dashes}}}};
  auto chart = [&](const std::string& field, const std::string& title) {
    Json line = {{"data", {{"name", "swing"}}},
                 {"mark", {{"type", "line"}, {"strokeWidth", 2}}},
                 {"encoding",
                  {{"x", axis("t", "time t [s]")},
                   {"y", axis(field, title)},
                   {"color", colour},
                   {"strokeDash", dash},
                   {"order", {{"field", "t"}, {"type", "quantitative"}}}}}};
    Json layers = Json::array({line});
    if (!events.empty())
      layers.push_back({{"data", {{"name", "events"}}},
                        {"mark", {{"type", "rule"}, {"color", "#777777"}, {"strokeDash", {1, 2}}}},
                        {"encoding",
                         {{"x", {{"field", "t"}, {"type", "quantitative"}}},
                          {"tooltip", Json::array({{{"field", "event"}, {"type", "nominal"}},
                                                   {{"field", "t"}, {"type", "quantitative"},
                                                    {"title", "t [s]"}}})}}}});
    return Json{{"width", 340}, {"height", 180}, {"layer", layers}};
  };
  ReportFigure f;
  f.name = "trajectories_scenario" + std::to_string(k);
  f.title = "Verify scenario " + std::to_string(k) + ": hip angle, knee flexion and joint forces" +
            (events.empty() ? "" : " (dotted lines: the reference's events)");
  // The data once, named by the four charts.
  f.spec = {{"$schema", "https://vega.github.io/schema/vega-lite/v6.json"},
            {"datasets", {{"swing", values}, {"events", events}}},
            {"columns", 2},
            {"concat", Json::array({chart("hip", "hip angle θ1 [deg]"), chart("knee", "knee flexion κ [deg]"),
                                    chart("hip_force", "hip joint force |F_hip| [N]"),
                                    chart("knee_force", "knee joint force |F_knee| [N]")})}};
  return f;
}

// The swing as a stroboscopic stick figure (hip, knee, foot at evenly spaced
// times), the reference beside the lightest answer, scenario 0.
ReportFigure swing_figure(const Json& results, const std::vector<ReportTrajectory>& trajectories) {
  const Json* best = lightest(results);
  ReportFigure f;
  f.name = "swing";
  std::vector<std::pair<std::string, const Json*>> shown = {{"reference", &results.at("reference_limb")}};
  if (best != nullptr)
    if (const Json* d = design_by_label(results, best->at("label").get<std::string>()))
      shown.push_back({best->at("objective").get<std::string>(), &d->at("limb")});
  Json values = Json::array(), paths = Json::array();
  double lo_x = 0.0, hi_x = 0.0, lo_y = 0.0, hi_y = 0.0;
  for (const auto& [design, limb] : shown) {
    const double l1 = number(limb->at("thigh"), "length"), l2 = number(limb->at("shank"), "length");
    for (const ReportTrajectory& tr : trajectories) {
      if (tr.scenario != 0 || tr.design != design || tr.samples.empty()) continue;
      const double end = tr.samples.back().t;
      constexpr int kFrames = 16;
      std::size_t n = 0;
      for (int frame = 0; frame < kFrames; ++frame) {
        const double at = end * frame / (kFrames - 1);
        while (n + 1 < tr.samples.size() && tr.samples[n].t < at) ++n;
        const Sample& s = tr.samples[n];
        const double kx = l1 * std::sin(s.state.theta1), ky = -l1 * std::cos(s.state.theta1);
        const double fx = kx + l2 * std::sin(s.state.phi), fy = ky - l2 * std::cos(s.state.phi);
        const double xs[] = {0.0, kx, fx}, ys[] = {0.0, ky, fy};
        for (int p = 0; p < 3; ++p) {
          values.push_back({{"design", series_name(design)}, {"frame", frame}, {"t", plotted(s.t)},
                            {"point", p}, {"x", plotted(xs[p])}, {"y", plotted(ys[p])}});
          lo_x = std::min(lo_x, xs[p]);
          hi_x = std::max(hi_x, xs[p]);
          lo_y = std::min(lo_y, ys[p]);
          hi_y = std::max(hi_y, ys[p]);
        }
      }
      for (std::size_t i : curve_points(tr.samples.size()))
        paths.push_back({{"design", series_name(design)}, {"t", plotted(tr.samples[i].t)},
                         {"x", plotted(tr.samples[i].foot.x())}, {"y", plotted(tr.samples[i].foot.y())}});
    }
  }
  // To scale: one metre is as long on both axes.
  const double pad = 0.05;
  lo_x -= pad, hi_x += pad, lo_y -= pad, hi_y += pad;
  const double height = 320.0, width = std::clamp(height * (hi_x - lo_x) / (hi_y - lo_y), 120.0, 640.0);
  Json panels = Json::array();
  for (std::size_t i = 0; i < shown.size(); ++i) {
    const std::string name = series_name(shown[i].first);
    const Json filter = {{"filter", {{"field", "design"}, {"equal", name}}}};
    const Json x = {{"field", "x"}, {"type", "quantitative"}, {"title", "x (forward) [m]"},
                    {"scale", {{"domain", {lo_x, hi_x}}, {"nice", false}}}};
    const Json y = {{"field", "y"}, {"type", "quantitative"}, {"title", "y (up) [m]"},
                    {"scale", {{"domain", {lo_y, hi_y}}, {"nice", false}}}};
    const Json colour = {{"field", "t"}, {"type", "quantitative"}, {"title", "t [s]"},
                         {"scale", {{"scheme", i == 0 ? "greys" : "blues"}, {"domainMin", 0}}}};
    panels.push_back(
        {{"title", name},
         {"width", width},
         {"height", height},
         {"layer",
          Json::array(
              {{{"data", {{"name", "foot"}}},
                {"transform", Json::array({filter})},
                {"mark", {{"type", "line"}, {"color", "#999999"}, {"strokeDash", {3, 3}}, {"strokeWidth", 1}}},
                {"encoding", {{"x", x}, {"y", y}, {"order", {{"field", "t"}, {"type", "quantitative"}}}}}},
               {{"data", {{"name", "sticks"}}},
                {"transform", Json::array({filter})},
                {"mark", {{"type", "line"}, {"point", {{"filled", true}, {"size", 18}}}, {"strokeWidth", 2}}},
                {"encoding",
                 {{"x", x},
                  {"y", y},
                  {"detail", {{"field", "frame"}, {"type", "nominal"}}},
                  {"order", {{"field", "point"}, {"type", "quantitative"}}},
                  {"color", colour}}}}})}});
  }
  f.title = "The swing, stroboscopic (scenario 0, " + std::to_string(16) +
            " instants; dashed: the foot's path): the reference beside the " +
            (best ? objective_phrase(best->at("objective").get<std::string>()) + " design" : "reference");
  f.spec = {{"$schema", "https://vega.github.io/schema/vega-lite/v6.json"},
            {"datasets", {{"sticks", values}, {"foot", paths}}},
            {"hconcat", panels},
            {"resolve", {{"scale", {{"color", "independent"}}}}}};
  return f;
}

// The design space's solutions: the run's deterministic sample, thinned by
// stride past kReportMaxSolutionPoints, as inline CSV (Vega reads it itself:
// a tenth of the bytes of objects, and no key repeated per point). Sets the
// legend's label, which says how many are shown of how many.
Json design_space_solutions(const Json& results, std::string& label, std::size_t& shown) {
  const Json& sample = results.at("search").at("sample");
  const std::size_t step = stride_for(sample.size(), kReportMaxSolutionPoints);
  std::string csv = "total_mass,mass_ratio,lambda\n";
  csv.reserve(32 * (sample.size() / step + 1));
  char line[96];
  shown = 0;
  for (std::size_t i = 0; i < sample.size(); i += step, ++shown) {
    const Json& d = sample[i];
    std::snprintf(line, sizeof line, "%.6g,%.6g,%.6g\n", number(d, "total_mass"), number(d, "mass_ratio"),
                  number(d, "lambda", 1.0));
    csv += line;
  }
  label = "solutions (" + std::to_string(shown) + " of " +
          std::to_string(results.at("search").value("solutions", std::uint64_t{0})) + ")";
  return {{"values", csv},
          {"format",
           {{"type", "csv"},
            {"parse", {{"total_mass", "number"}, {"mass_ratio", "number"}, {"lambda", "number"}}}}}};
}

// The marked points over the solutions: the Pareto set, the grid best and
// refined optimum per objective, and the reference.
Json design_space_marked(const Json& results) {
  Json values = Json::array();
  for (const Json& d : results.at("search").at("pareto"))
    values.push_back({{"set", "Pareto set"}, {"rank", 1}, {"label", "pareto"}, {"total_mass", d.at("total_mass")},
                      {"mass_ratio", d.at("mass_ratio")}, {"lambda", d.at("lambda")}});
  for (const Json* b : found_best(results)) {
    const std::string objective = b->at("objective").get<std::string>();
    if (b->contains("grid"))
      if (const Json* g = design_by_label(results, b->at("grid").at("label").get<std::string>()))
        values.push_back({{"set", "grid best"}, {"rank", 2}, {"label", g->at("label")}, {"total_mass", g->at("total_mass")},
                          {"mass_ratio", g->at("mass_ratio")}, {"lambda", g->at("lambda")}});
    if (const Json* d = design_by_label(results, b->at("label").get<std::string>()))
      values.push_back({{"set", "answer (" + objective + ")"}, {"rank", 3}, {"label", d->at("label")},
                        {"total_mass", d->at("total_mass")}, {"mass_ratio", d->at("mass_ratio")},
                        {"lambda", d->at("lambda")}});
  }
  const Json& limb = results.at("reference_limb");
  const double shank = link_mass(limb.at("shank"));
  if (shank > 0.0)
    values.push_back({{"set", "reference"}, {"rank", 4}, {"label", "reference"}, {"total_mass", limb_mass(limb)},
                      {"mass_ratio", link_mass(limb.at("thigh")) / shank}, {"lambda", 1.0}});
  return values;
}

ReportFigure design_space_figure(const Json& results, bool lambda) {
  std::string solutions;
  std::size_t shown = 0;
  const Json solution_data = design_space_solutions(results, solutions, shown);
  Json domain = {solutions, "Pareto set", "grid best"}, colours = {"#c8c8c8", "#000000", "#666666"},
       shapes = {"circle", "square", "diamond"}, sizes = {30, 60, 120};
  std::size_t i = 0;
  for (const Json* b : found_best(results)) {
    domain.push_back("answer (" + b->at("objective").get<std::string>() + ")");
    colours.push_back(design_style(i).colour);
    shapes.push_back(i % 2 == 0 ? "triangle-up" : "triangle-down");
    sizes.push_back(240);
    ++i;
  }
  domain.push_back("reference");
  colours.push_back(kReferenceColour);
  shapes.push_back("cross");
  sizes.push_back(280);
  Json x = lambda ? axis("total_mass", "total mass [kg]") : axis("mass_ratio", "thigh/shank mass ratio M1/M2 [-]");
  Json y = lambda ? axis("lambda", "lambda [-]") : axis("total_mass", "total mass [kg]");
  x["scale"] = {{"zero", false}};
  y["scale"] = {{"zero", false}};
  // One legend, its scales' domains naming every set, the solutions too.
  Json marked = {
      {"x", x},
      {"y", y},
      {"color", {{"field", "set"}, {"type", "nominal"}, {"title", ""}, {"scale", {{"domain", domain}, {"range", colours}}}}},
      {"shape", {{"field", "set"}, {"type", "nominal"}, {"scale", {{"domain", domain}, {"range", shapes}}}}},
      // An ordinal scale: each set its own size (a point scale would spread them).
      {"size", {{"field", "set"}, {"type", "ordinal"}, {"sort", domain}, {"legend", nullptr},
                {"scale", {{"type", "ordinal"}, {"domain", domain}, {"range", sizes}}}}}};
  // The answers and the reference drawn last, over the Pareto set.
  marked["order"] = {{"field", "rank"}, {"type", "quantitative"}, {"sort", "ascending"}};
  marked["tooltip"] = Json::array({{{"field", "label"}}, {{"field", "total_mass"}, {"title", "total mass [kg]"}},
                                   {{"field", "mass_ratio"}, {"title", "M1/M2"}}, {{"field", "lambda"}}});
  ReportFigure f;
  f.name = lambda ? "lambda" : "design_space";
  const std::uint64_t solutions_count = results.at("search").value("solutions", std::uint64_t{0});
  f.title = lambda ? "Similar match: lambda against total mass"
                   : "The design space: total mass against thigh/shank mass ratio";
  if (shown < solutions_count)
    f.title += " (" + std::to_string(shown) + " of the " + std::to_string(solutions_count) +
               " solutions: every k-th of the run's deterministic sample, search.sample in results.json)";
  // Thousands of points draw on a canvas: as SVG each is a DOM element.
  f.renderer = shown > kReportMaxSvgPoints ? "canvas" : "svg";
  f.spec = {{"$schema", "https://vega.github.io/schema/vega-lite/v6.json"},
            {"width", 560},
            {"height", 340},
            // The solutions with the legend's first entry's look as constants:
            // no scale to run per point.
            {"layer", Json::array({{{"data", solution_data},
                                    {"mark", {{"type", "circle"}, {"color", colours[0]}, {"size", sizes[0]},
                                              {"opacity", 0.9}}},
                                    {"encoding", {{"x", x}, {"y", y}}}},
                                   {{"data", {{"values", design_space_marked(results)}}},
                                    {"mark", {{"type", "point"}, {"filled", true}, {"opacity", 0.9}}},
                                    {"encoding", marked}}})}};
  return f;
}

// ---------------------------------------------------------------- drawings

// One leg hanging straight, to scale: links as lines, point masses as discs
// and segments as bars (area by mass), each link's centre of mass marked.
struct Drawing {
  std::string title, subtitle;
  const Json* limb;
  std::vector<std::string> free_names[2];  // the last masses of each link are the free ones
};

constexpr double kPixelsPerMetre = 300.0;

// A segment's cone (results.json's "cone" beside a segment made from one),
// or nullptr.
const Json* cone_of(const Json& segment) {
  const auto it = segment.find("cone");
  return it != segment.end() && it->is_object() ? &*it : nullptr;
}

std::string leg_svg(const Drawing& d, double max_mass, double leg_length) {
  // Cones are drawn with their real radii: the labels keep clear of the widest.
  double widest = 0.0;
  for (const char* link : {"thigh", "shank"})
    if (d.limb->at(link).contains("segments"))
      for (const Json& seg : d.limb->at(link).at("segments"))
        if (const Json* c = cone_of(seg))
          widest = std::max({widest, number(*c, "radius_proximal"), number(*c, "radius_distal")});
  const double clear = widest * kPixelsPerMetre;
  const double width = 250.0 + 2.0 * clear, top = 24.0, height = top + leg_length * kPixelsPerMetre + 52.0;
  const double cx = width / 2;
  // Labels, moved apart after the parts are drawn: masses on the left,
  // segments on the right.
  struct Label {
    bool right;
    double y;
    std::string text;
  };
  std::vector<Label> labels;
  // Disc area proportional to mass, the heaviest part 14 px in radius.
  auto radius = [&](double m) { return max_mass > 0.0 ? 14.0 * std::sqrt(std::max(m, 0.0) / max_mass) : 0.0; };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"leg\" data-px-per-m=\"" << kPixelsPerMetre << "\" width=\""
    << width << "\" height=\"" << height << "\" viewBox=\"0 0 " << width << ' ' << height
    << "\" role=\"img\"><title>" << escape(d.title + ", " + d.subtitle) << "</title>";
  double y0 = top;
  const char* links[] = {"thigh", "shank"};
  for (int li = 0; li < 2; ++li) {
    const Json& link = d.limb->at(links[li]);
    const double length = number(link, "length");
    const double y1 = y0 + length * kPixelsPerMetre;
    o << "<line class=\"link\" x1=\"" << cx << "\" y1=\"" << y0 << "\" x2=\"" << cx << "\" y2=\"" << y1
      << "\" stroke=\"#333\" stroke-width=\"3\"/>";
    o << "<circle class=\"joint\" cx=\"" << cx << "\" cy=\"" << y0 << "\" r=\"4\" fill=\"#fff\" stroke=\"#000\"/>";
    double m = 0.0, s = 0.0;
    if (link.contains("segments"))
      for (const Json& seg : link.at("segments")) {
        const double mass = number(seg, "mass"), com = number(seg, "com");
        const bool residual = seg.value("role", std::string()) == "residual_limb";
        if (const Json* c = cone_of(seg)) {
          // A trapezoid to scale: the cone's length along the link, its radii across.
          const double a = y0 + number(*c, "start") * kPixelsPerMetre;
          const double b = a + number(*c, "length") * kPixelsPerMetre;
          const double rp = number(*c, "radius_proximal") * kPixelsPerMetre;
          const double rd = number(*c, "radius_distal") * kPixelsPerMetre;
          o << "<polygon class=\"cone\" points=\"" << cx - rp << ',' << a << ' ' << cx + rp << ',' << a << ' '
            << cx + rd << ',' << b << ' ' << cx - rd << ',' << b << "\" fill=\""
            << (residual ? "url(#hatch)" : "#d0d0d0") << "\" stroke=\"#000\" opacity=\"0.85\"><title>cone "
            << num(mass) << " kg, radius " << num(number(*c, "radius_proximal")) << " m to "
            << num(number(*c, "radius_distal")) << " m over " << num(number(*c, "length")) << " m from "
            << num(number(*c, "start")) << " m, centre of mass at " << num(com) << " m</title></polygon>";
          labels.push_back({true, y0 + com * kPixelsPerMetre + 4, num(mass) + " kg" + (residual ? " (residual)" : "")});
          m += mass;
          s += mass * com;
          continue;
        }
        const double inertia = seg.contains("inertia_com")
                                   ? number(seg, "inertia_com")
                                   : number(seg, "inertia_proximal") - mass * com * com;
        // A uniform rod of the same mass and inertia: length sqrt(12 I / m).
        const double rod = mass > 0.0 ? std::sqrt(std::max(12.0 * inertia / mass, 0.0)) : 0.0;
        const double a = std::max(0.0, com - rod / 2), b = std::min(length, com + rod / 2);
        const double w = std::max(2.0 * radius(mass) * 0.6, 3.0);
        o << "<rect class=\"segment\" x=\"" << cx - w / 2 << "\" y=\"" << y0 + a * kPixelsPerMetre << "\" width=\""
          << w << "\" height=\"" << std::max((b - a) * kPixelsPerMetre, 2.0) << "\" fill=\""
          << (residual ? "url(#hatch)" : "#b0b0b0") << "\" stroke=\"#000\" opacity=\"0.85\"><title>segment "
          << num(mass) << " kg, centre of mass at " << num(com) << " m</title></rect>";
        labels.push_back({true, y0 + com * kPixelsPerMetre + 4, num(mass) + " kg" + (residual ? " (residual)" : "")});
        m += mass;
        s += mass * com;
      }
    const Json& masses = link.contains("masses") ? link.at("masses") : Json::array();
    const std::size_t free_from = masses.size() - std::min(masses.size(), d.free_names[li].size());
    for (std::size_t i = 0; i < masses.size(); ++i) {
      const double mass = number(masses[i], "mass"), pos = number(masses[i], "position");
      const bool free = i >= free_from;
      const bool residual = masses[i].value("role", std::string()) == "residual_limb";
      const std::string name = free ? d.free_names[li][i - free_from] + " " : "";
      const double y = y0 + pos * kPixelsPerMetre;
      o << "<circle class=\"mass\" cx=\"" << cx << "\" cy=\"" << y << "\" r=\"" << std::max(radius(mass), 1.5)
        << "\" fill=\"" << (free ? "#000" : residual ? "url(#hatch)" : "#fff") << "\" stroke=\"#000\"><title>"
        << escape(name) << num(mass) << " kg at " << num(pos) << " m" << (free ? "" : " (fixed)")
        << "</title></circle>";
      labels.push_back({false, y + 4, name + num(mass) + " kg"});
      m += mass;
      s += mass * pos;
    }
    if (m > 0.0) {
      // The link's centre of mass: a crossed circle.
      const double y = y0 + s / m * kPixelsPerMetre;
      o << "<g class=\"com\"><circle cx=\"" << cx << "\" cy=\"" << y << "\" r=\"5\" fill=\"#fff\" stroke=\"#c00\""
        << " stroke-width=\"1.5\"/><path d=\"M" << cx - 5 << ' ' << y << "h10M" << cx << ' ' << y - 5
        << "v10\" stroke=\"#c00\" stroke-width=\"1.5\"/><title>" << links[li] << " centre of mass at "
        << num(s / m) << " m, " << num(m) << " kg</title></g>";
    }
    y0 = y1;
  }
  o << "<circle cx=\"" << cx << "\" cy=\"" << y0 << "\" r=\"3\" fill=\"#000\"/>";
  std::stable_sort(labels.begin(), labels.end(), [](const Label& a, const Label& b) { return a.y < b.y; });
  double next[2] = {0.0, 0.0};  // the first free baseline per side
  for (const Label& l : labels) {
    const double y = std::max(l.y, next[l.right]);
    next[l.right] = y + 11.0;
    o << "<text x=\"" << (l.right ? cx + std::max(12.0, clear + 4) : cx - std::max(16.0, clear + 4)) << "\" y=\"" << y << "\" font-size=\"10\" text-anchor=\""
      << (l.right ? "start" : "end") << "\">" << escape(l.text) << "</text>";
  }
  o << "<text x=\"" << cx << "\" y=\"" << height - 22 << "\" font-size=\"11\" font-weight=\"bold\" "
    << "text-anchor=\"middle\">" << escape(d.title) << "</text><text x=\"" << cx << "\" y=\"" << height - 8
    << "\" font-size=\"11\" text-anchor=\"middle\">" << escape(d.subtitle) << "</text></svg>";
  return o.str();
}

std::string drawings_html(const Json& results) {
  std::vector<Drawing> drawings;
  drawings.push_back({"reference", num(limb_mass(results.at("reference_limb"))) + " kg",
                      &results.at("reference_limb"),
                      {}});
  const Json& design = results.at("job").at("design");
  for (const Json* b : found_best(results)) {
    const Json* d = design_by_label(results, b->at("label").get<std::string>());
    if (d == nullptr) continue;
    Drawing dr{objective_phrase(b->at("objective").get<std::string>()),
               num(number(*d, "total_mass")) + " kg, " + b->at("label").get<std::string>(),
               &d->at("limb"),
               {}};
    int li = 0;
    for (const char* link : {"thigh", "shank"}) {
      for (const Json& fm : design.at(link).at("free")) dr.free_names[li].push_back(fm.value("name", std::string()));
      ++li;
    }
    drawings.push_back(std::move(dr));
  }
  double max_mass = 0.0, leg = 0.0;
  for (const Drawing& d : drawings) {
    double l = 0.0;
    for (const char* link : {"thigh", "shank"}) {
      const Json& j = d.limb->at(link);
      l += number(j, "length");
      for (const char* kind : {"masses", "segments"})
        if (j.contains(kind))
          for (const Json& p : j.at(kind)) max_mass = std::max(max_mass, number(p, "mass"));
    }
    leg = std::max(leg, l);
  }
  std::string out =
      "<svg width=\"0\" height=\"0\" style=\"position:absolute\"><defs><pattern id=\"hatch\" width=\"4\" "
      "height=\"4\" patternUnits=\"userSpaceOnUse\" patternTransform=\"rotate(45)\"><rect width=\"4\" height=\"4\" "
      "fill=\"#fff\"/><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"4\" stroke=\"#000\" stroke-width=\"1.5\"/></pattern>"
      "</defs></svg><div class=\"legs\">";
  for (const Drawing& d : drawings) out += "<figure>" + leg_svg(d, max_mass, leg) + "</figure>";
  out += "</div><p class=\"note\">To scale (" + num(kPixelsPerMetre / 100.0) +
         " px per cm), hip at the top. Disc and bar areas are proportional to mass: black discs are the "
         "design's free masses, white discs fixed parts, grey bars rigid segments (the length of a uniform rod "
         "with the segment's inertia); light grey trapezoids are parts given as truncated cones, drawn where "
         "they sit with their real radii; hatched the residual limb; the crossed red circles mark each link's "
         "centre of mass.</p>";
  return out;
}

// ---------------------------------------------------------------- tables

std::string cell(double x) {
  return "<td data-v=\"" + format_number(x) + "\">" + num(x) + "</td>";
}
std::string cell(const Json& j) {
  if (j.is_number()) return cell(j.get<double>());
  if (j.is_boolean()) return std::string("<td>") + (j.get<bool>() ? "yes" : "no") + "</td>";
  if (j.is_null()) return "<td></td>";
  return "<td>" + escape(j.is_string() ? j.get<std::string>() : j.dump()) + "</td>";
}

// A sortable table that shows kReportPageRows rows at a time: the first
// page's rows are in the HTML, every row's cells (HTML, the first page's
// too) in `tables[id]` of the page's data, from which the page's script
// builds the page shown and sorts. A browser then parses and lays out 25
// rows, not 500 (half a second of a 1e5-solution report's time).
std::string table_html(const std::string& id, const std::string& header, const std::vector<std::string>& rows,
                       Json& tables) {
  std::string o = "<table class=\"sortable\" id=\"" + id + "\"><thead><tr>" + header + "</tr></thead><tbody>";
  for (std::size_t r = 0; r < std::min(rows.size(), kReportPageRows); ++r) o += "<tr>" + rows[r] + "</tr>";
  tables[id] = rows;
  return o + "</tbody></table>";
}

std::vector<std::string> variable_names(const Json& results) {
  std::vector<std::string> names;
  const Json& design = results.at("job").at("design");
  for (const char* link : {"thigh", "shank"})
    for (const Json& fm : design.at(link).at("free")) {
      const std::string n = fm.value("name", std::string());
      names.push_back(n);
      names.push_back(n.size() > 1 && n[0] == 'm' ? "l" + n.substr(1)
                                                 : n + (fm.contains("offset") ? "_offset" : "_position"));
    }
  return names;
}

constexpr const char* kCoefficients[] = {"a", "b", "d", "e", "f", "h", "k", "s"};

// The coefficients the run's match level constrains (model/coefficients.hpp);
// every one for a level this build does not know.
std::vector<std::size_t> matched_coefficients(const Json& results) {
  const std::string level = results.at("search").value("level", std::string());
  std::vector<std::size_t> out;
  for (MatchLevel l : {MatchLevel::kinematic, MatchLevel::full, MatchLevel::similar})
    if (to_string(l) == level) {
      for (std::size_t i = 0; i < kCoefficientCount; ++i)
        if (constrains(l, i)) out.push_back(i);
      return out;
    }
  for (std::size_t i = 0; i < kCoefficientCount; ++i) out.push_back(i);
  return out;
}

std::string designs_table(const Json& results, Json& tables) {
  const std::vector<std::string> vars = variable_names(results);
  std::string o = "<th>label</th><th>origin</th>";
  for (const auto& v : vars) o += "<th>" + escape(v) + "</th>";
  o += "<th>total mass [kg]</th><th>prosthesis mass [kg]</th><th>M1/M2</th><th>lambda</th>";
  for (const char* c : kCoefficients) o += std::string("<th>") + c + "</th>";
  // Every matched coefficient's relative residual (against lambda x the
  // reference's for similar), the largest of them after.
  const std::vector<std::size_t> matched = matched_coefficients(results);
  for (std::size_t i : matched) o += std::string("<th>residual ") + kCoefficients[i] + "</th>";
  o += "<th>max residual</th><th>solver</th><th>status</th><th>iterations</th><th>verified</th>"
       "<th>max angle diff [rad]</th><th>max force diff [N]</th><th>event time diff [s]</th>";
  const std::string header = std::move(o);
  const Json& designs = results.at("designs");
  const std::size_t rows = std::min(designs.size(), kReportMaxTableRows);
  std::vector<std::string> cells;
  for (std::size_t r = 0; r < rows; ++r) {
    const Json& d = designs[r];
    o = cell(d.at("label")) + cell(d.at("origin"));
    for (const auto& v : vars) o += cell(d.at("variables").value(v, Json()));
    o += cell(d.at("total_mass")) + cell(d.value("prosthesis_mass", Json())) + cell(d.at("mass_ratio")) +
         cell(d.at("lambda"));
    for (const char* c : kCoefficients) o += cell(d.at("coefficients").value(c, Json()));
    for (std::size_t i : matched) o += cell(d.value("residuals", Json::object()).value(kCoefficients[i], Json()));
    o += cell(d.at("max_residual"));
    if (d.contains("solver"))
      o += cell(d["solver"].at("solver")) + cell(d["solver"].at("status")) + cell(d["solver"].at("iterations"));
    else
      o += "<td></td><td></td><td></td>";
    if (d.contains("verification")) {
      double angle = 0.0, force = 0.0, time = 0.0;
      for (const Json& s : d["verification"].at("scenarios")) {
        angle = std::max({angle, number(s, "max_hip_angle_difference"), number(s, "max_knee_angle_difference")});
        force = std::max({force, number(s, "max_hip_force_difference"), number(s, "max_knee_force_difference")});
        time = std::max(time, number(s, "max_event_time_difference"));
      }
      o += cell(d["verification"].at("verified")) + cell(angle) + cell(force) + cell(time);
    } else {
      o += "<td></td><td></td><td></td><td></td>";
    }
    cells.push_back(std::move(o));
  }
  o = table_html("designs-table", header, cells, tables);
  if (rows < designs.size())
    o += "<p class=\"note\">The first " + std::to_string(rows) + " of " + std::to_string(designs.size()) +
         " designs; results.json and designs.csv hold them all.</p>";
  return o;
}

bool near(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}); }

bool same_design(const Json& a, const Json& b, const std::vector<std::string>& vars) {
  for (const auto& v : vars)
    if (!near(number(a.at("variables"), v.c_str()), number(b.at("variables"), v.c_str()))) return false;
  return true;
}

// The Pareto set by total mass, designs equal to 1e-9 shown once (with how
// many there were).
std::string pareto_table(const Json& results, Json& tables) {
  const std::vector<std::string> vars = variable_names(results);
  const Json& pareto = results.at("search").at("pareto");
  std::vector<std::pair<const Json*, std::size_t>> rows;
  for (const Json& d : pareto) {
    bool merged = false;
    // Equal designs have equal total masses, so they are neighbours by mass.
    for (auto it = rows.rbegin(); it != rows.rend() && near(number(*it->first, "total_mass"), number(d, "total_mass"));
         ++it)
      if (same_design(*it->first, d, vars)) {
        ++it->second;
        merged = true;
        break;
      }
    if (!merged) rows.push_back({&d, 1});
  }
  std::string header = "<th>#</th>";
  for (const auto& v : vars) header += "<th>" + escape(v) + "</th>";
  header += "<th>total mass [kg]</th><th>M1/M2</th><th>lambda</th><th>max residual</th><th>copies</th>";
  const std::size_t shown = std::min(rows.size(), kReportMaxTableRows);
  std::vector<std::string> cells;
  for (std::size_t r = 0; r < shown; ++r) {
    const Json& d = *rows[r].first;
    std::string c = cell(double(r));
    for (const auto& v : vars) c += cell(d.at("variables").value(v, Json()));
    c += cell(d.at("total_mass")) + cell(d.at("mass_ratio")) + cell(d.at("lambda")) + cell(d.at("max_residual")) +
         cell(double(rows[r].second));
    cells.push_back(std::move(c));
  }
  std::string o = table_html("pareto-table", header, cells, tables) + "<p class=\"note\">" + std::to_string(rows.size()) + " distinct of " +
       std::to_string(pareto.size()) + " reported Pareto designs (" +
       std::to_string(results.at("search").value("pareto_count", std::uint64_t{0})) +
       " non-dominated in all); designs equal to 1e-9 are shown once." +
       (shown < rows.size() ? " The first " + std::to_string(shown) + " are listed." : std::string()) + "</p>";
  return o;
}

// ---------------------------------------------------------------- page

constexpr const char* kStyle = R"css(
body{font-family:system-ui,sans-serif;margin:1.5em auto;max-width:1200px;padding:0 1em;color:#111}
h1{font-size:1.5em}h2{border-bottom:1px solid #aaa;margin-top:2em}
.legs{display:flex;flex-wrap:wrap;gap:1em}.legs figure{margin:0;border:1px solid #ddd}
.note{color:#444;font-size:.9em}
table{border-collapse:collapse;font-size:.8em;margin:.5em 0}
th,td{border:1px solid #ccc;padding:2px 5px;text-align:right}td:first-child,th:first-child{text-align:left}
th{background:#eee;cursor:pointer;position:sticky;top:0}
.tablewrap{max-height:40em;overflow:auto}.pager{font-size:.85em;margin:.2em 0 1em}.pager button{margin-right:.5em}
#tables{content-visibility:auto;contain-intrinsic-size:auto 1400px}
.figure{margin:1em 0}
dl.summary dt{font-weight:bold;float:left;clear:left;width:11em}dl.summary dd{margin-left:12em}
)css";

// Records script errors before anything else runs: the browser test reads
// data-errors and data-rendered off the <html> element.
constexpr const char* kErrorCatcher = R"js(
window.limbmatchErrors = [];
function limbmatchError(m) {
  window.limbmatchErrors.push(String(m));
  document.documentElement.setAttribute('data-errors', String(window.limbmatchErrors.length));
  document.documentElement.setAttribute('data-error-text', window.limbmatchErrors.join(' | '));
}
window.addEventListener('error', function (e) { limbmatchError(e.message); });
window.addEventListener('unhandledrejection', function (e) { limbmatchError(e.reason); });
(function () { var err = console.error; console.error = function () { limbmatchError(Array.prototype.join.call(arguments, ' ')); err.apply(console, arguments); }; })();
)js";

// Draws the plots one after another in the page's order (each shows as
// soon as it has drawn): each plot's Vega-Lite spec compiled to Vega and run
// in a Vega View of its own. Makes the tables sortable (click a header;
// again to reverse) and pages them. The page keeps how long it took
// (performance.now(), from navigation start): on <html>, data-render-ms
// once the plots in the window have drawn (what a reader waits for: the
// next plot's place lies below the window's bottom edge once those before
// it are drawn), data-all-ms and data-rendered (their number) once every
// plot has, and in data-timing the moments the scripts had run and the
// data was read, the plots that were in view, and each plot's own
// milliseconds.
constexpr const char* kMain = R"js(
(function () {
  var html = document.documentElement, timing = {scripts_ms: performance.now()};
  var data = JSON.parse(document.getElementById('limbmatch-data').textContent);
  timing.data_ms = performance.now();
  timing.figures_ms = {};
  window.limbmatchViews = [];
  function draw(f) {
    var start = performance.now();
    var view = new vega.View(vega.parse(vegaLite.compile(f.spec).spec),
                             {renderer: f.renderer, container: '#fig-' + f.name, hover: true});
    return view.runAsync().then(function () {
      window.limbmatchViews.push({name: f.name, view: view});
      timing.figures_ms[f.name] = Math.round(performance.now() - start);
    });
  }
  // With the first k plots drawn: is every later one below the window?
  var marked = false;
  function markInView(k) {
    if (marked) return;
    var next = data.figures[k];
    if (next && document.getElementById('fig-' + next.name).getBoundingClientRect().top < window.innerHeight) return;
    marked = true;
    timing.in_view = data.figures.slice(0, k).map(function (f) { return f.name; });
    html.setAttribute('data-render-ms', String(Math.round(performance.now())));
  }
  markInView(0);
  data.figures.reduce(function (previous, f, i) {
    return previous.then(function () { return draw(f); }).then(function () { markInView(i + 1); });
  }, Promise.resolve()).then(function () {
    html.setAttribute('data-all-ms', String(Math.round(performance.now())));
    html.setAttribute('data-timing', JSON.stringify(timing));
    html.setAttribute('data-rendered', String(data.figures.length));
  }, function (e) {
    limbmatchError(e);
    html.setAttribute('data-rendered', 'failed');
  });
  document.querySelectorAll('table.sortable').forEach(function (table) {
    // Every row's cells, as HTML (data.tables); the page shown is built from them.
    var body = table.tBodies[0], size = data.page_rows, page = 0, all = data.tables[table.id], keys = null;
    var pager = document.createElement('div');
    pager.className = 'pager';
    table.parentNode.parentNode.insertBefore(pager, table.parentNode.nextSibling);
    // keep: the rows shown are already the page's (the HTML's first page).
    function show(p, keep) {
      var n = all.length, pages = Math.max(1, Math.ceil(n / size));
      page = Math.min(Math.max(p, 0), pages - 1);
      if (!keep)
        body.innerHTML = all.slice(page * size, (page + 1) * size).map(function (r) { return '<tr>' + r + '</tr>'; }).join('');
      pager.innerHTML = '';
      if (pages === 1) return;
      [['first', 0], ['previous', page - 1], ['next', page + 1], ['last', pages - 1]].forEach(function (b) {
        var button = document.createElement('button');
        button.textContent = b[0];
        button.disabled = b[1] === page || b[1] < 0 || b[1] >= pages;
        button.addEventListener('click', function () { show(b[1]); });
        pager.appendChild(button);
      });
      pager.appendChild(document.createTextNode('rows ' + (page * size + 1) + '-' + Math.min(n, (page + 1) * size) + ' of ' + n));
    }
    if (all.length > size) show(0, true);
    table.querySelectorAll('th').forEach(function (th, col) {
      th.addEventListener('click', function () {
        // Every row's sort keys, read once, at the first click.
        if (keys === null) {
          var t = document.createElement('tbody');
          t.innerHTML = all.map(function (r) { return '<tr>' + r + '</tr>'; }).join('');
          keys = Array.prototype.map.call(t.rows, function (r, i) {
            return {html: all[i], cells: Array.prototype.map.call(r.cells, function (c) {
              return c.hasAttribute('data-v') ? parseFloat(c.getAttribute('data-v')) : c.textContent; })};
          });
        }
        var dir = th.getAttribute('data-dir') === 'up' ? -1 : 1;
        th.setAttribute('data-dir', dir === 1 ? 'up' : 'down');
        keys.sort(function (a, b) { var x = a.cells[col], y = b.cells[col]; return (x < y ? -1 : x > y ? 1 : 0) * dir; });
        all = keys.map(function (k) { return k.html; });
        show(0);
      });
    });
  });
})();
)js";

// A script's text inside <script>: "</script" can not end it early.
std::string inline_script(const std::string& js) {
  std::string out;
  out.reserve(js.size() + 32);
  out += "<script>";
  std::size_t from = 0;
  for (std::size_t at; (at = js.find("</script", from)) != std::string::npos; from = at + 2)
    out.append(js, from, at - from).append("<\\/");
  out.append(js, from, std::string::npos);
  return out + "</script>\n";
}

// What the summary shows, as data for the tests and for readers' scripts.
Json summary_data(const Json& results) {
  const Json& search = results.at("search");
  Json best = Json::array();
  for (const Json* b : found_best(results)) {
    const Json* d = design_by_label(results, b->at("label").get<std::string>());
    Json e = {{"objective", b->at("objective")},
              {"label", b->at("label")},
              {"origin", b->at("origin")},
              {"total_mass", b->at("total_mass")},
              {"prosthesis_mass", b->at("prosthesis_mass")}};
    if (b->contains("saving")) e["saving"] = b->at("saving");
    if (b->contains("verified")) e["verified"] = b->at("verified");
    e["scenarios"] = d && d->contains("verification") ? d->at("verification").at("scenarios").size() : 0;
    best.push_back(std::move(e));
  }
  return {{"run_id", results.value("run_id", std::string())},
          {"match", results.at("job").at("match")},
          {"reference_mass", limb_mass(results.at("reference_limb"))},
          {"points", search.at("points")},
          {"solutions", search.at("solutions")},
          {"degenerate", search.value("degenerate", Json(0))},
          {"pareto_count", search.value("pareto_count", Json(0))},
          {"best", best}};
}

std::string summary_html(const Json& results) {
  const Json& search = results.at("search");
  const Json& job = results.at("job");
  std::string o = "<dl class=\"summary\">";
  if (job.contains("description"))
    o += "<dt>job</dt><dd>" + escape(job["description"].get<std::string>()) + "</dd>";
  o += "<dt>reference</dt><dd id=\"summary-reference\">" + escape(reference_text(results)) + "</dd>";
  o += "<dt>match level</dt><dd id=\"summary-match\">" + escape(match_text(job.at("match"))) + "</dd>";
  o += "<dt>design space</dt><dd id=\"summary-space\">" + design_space_html(job.at("design")) + "</dd>";
  o += "<dt>points tested</dt><dd id=\"summary-points\">" +
       std::to_string(search.at("points").get<std::uint64_t>()) + " (" + escape(search.value("method", std::string())) +
       ")</dd>";
  o += "<dt>solutions</dt><dd id=\"summary-solutions\">" + std::to_string(search.at("solutions").get<std::uint64_t>()) +
       " (" + std::to_string(search.value("pareto_count", std::uint64_t{0})) + " non-dominated, " +
       std::to_string(search.value("degenerate", std::uint64_t{0})) + " degenerate tuples skipped)</dd>";
  // Why there is no design, when there is none (results.json's no_solution).
  if (results.contains("no_solution"))
    o += "<dt>no solution</dt><dd id=\"summary-no-solution\">" +
         escape(results["no_solution"].at("message").get<std::string>()) + "</dd>";
  o += "</dl>";
  o += "<h3>The answer per objective</h3><ul id=\"summary-best\">";
  for (const Json& b : results.at("best")) {
    const std::string objective = b.at("objective").get<std::string>();
    o += "<li data-objective=\"" + escape(objective) + "\"><b>" + escape(objective_phrase(objective)) + "</b>: ";
    if (!b.value("found", false)) {
      o += "no design matches</li>";
      continue;
    }
    const Json* d = design_by_label(results, b.at("label").get<std::string>());
    o += num(b.at("total_mass").get<double>()) + " kg";
    if (b.contains("saving"))
      o += ", " + change_text(-b["saving"].at("percent").get<double>()) + " % total mass";
    o += ", " + verification_text(d) + "; prosthesis " + num(b.at("prosthesis_mass").get<double>()) + " kg; " +
         escape(b.at("label").get<std::string>());
    if (b.value("origin", std::string()) == "refine" && d && d->contains("solver"))
      o += " (refined by " + escape(d->at("solver").value("solver", std::string())) + ")";
    if (b.contains("grid") && b["grid"].value("label", std::string()) != b.at("label").get<std::string>())
      o += "; the grid's best: " + num(b["grid"].at("total_mass").get<double>()) + " kg";
    o += "</li>";
  }
  o += "</ul>";
  if (results.contains("notes"))
    for (const Json& n : results["notes"]) o += "<p class=\"note\">" + escape(n.is_string() ? n.get<std::string>() : n.dump()) + "</p>";
  return o;
}

}  // namespace

std::string report_cell(const Json& value) { return cell(value); }

std::string report_table(const std::string& id, const std::string& header, const std::vector<std::string>& rows,
                         Json& tables) {
  return table_html(id, header, rows, tables);
}

std::vector<ReportFigure> report_figures(const Json& results, const std::vector<ReportTrajectory>& trajectories) {
  std::vector<ReportFigure> figures;
  for (std::size_t k = 0; k < scenario_count(results); ++k) {
    const bool any = std::any_of(trajectories.begin(), trajectories.end(),
                                 [&](const ReportTrajectory& t) { return t.scenario == k; });
    if (any) figures.push_back(trajectory_figure(results, trajectories, k));
  }
  if (std::any_of(trajectories.begin(), trajectories.end(),
                  [](const ReportTrajectory& t) { return t.scenario == 0 && t.design == "reference"; }))
    figures.push_back(swing_figure(results, trajectories));
  figures.push_back(design_space_figure(results, false));
  const Json& match = results.at("job").at("match");
  if (match.is_object() && match.value("level", std::string()) == "similar")
    figures.push_back(design_space_figure(results, true));
  if (auto f = nearest_figure(results)) figures.push_back(std::move(*f));
  return figures;
}

std::string report_html(const Json& results, const std::vector<ReportTrajectory>& trajectories) {
  std::vector<ReportFigure> figures = report_figures(results, trajectories);
  const std::string source = results.value("source", std::string());
  std::string o;
  o.reserve(1 << 20);
  o += "<!DOCTYPE html>\n<html lang=\"en\" data-errors=\"0\">\n<head>\n<meta charset=\"utf-8\">\n";
  o += "<title>limbmatch report: " + escape(source.empty() ? results.value("run_id", std::string()) : source) +
       "</title>\n<style>" + std::string(kStyle) + "</style>\n";
  o += inline_script(kErrorCatcher);
  o += inline_script(report_scripts::vega());
  o += inline_script(report_scripts::vega_lite());
  o += "</head>\n<body>\n<h1>limbmatch report</h1>\n<p class=\"note\">" + escape(source) + " &middot; run " +
       escape(results.value("run_id", std::string())) + " &middot; limbmatch " +
       escape(results.value("limbmatch_version", std::string())) + "</p>\n";
  o += "<section id=\"summary\"><h2>Summary</h2>" + summary_html(results) + "</section>\n";
  o += "<section id=\"drawings\"><h2>Drawings</h2>" + drawings_html(results) + "</section>\n";
  o += "<section id=\"plots\"><h2>Plots</h2>";
  if (trajectories.empty())
    o += "<p class=\"note\">No trajectories: the run verified nothing or wrote no trajectory files.</p>";
  for (const ReportFigure& f : figures)
    o += "<div class=\"figure\"><h3>" + escape(f.title) + "</h3><div class=\"plot\" id=\"fig-" + f.name +
         "\"></div></div>";
  Json tables = Json::object();
  o += "</section>\n<section id=\"tables\"><h2>Tables</h2><p class=\"note\">Click a column's header to sort by "
       "it; " + std::to_string(kReportPageRows) + " rows a page, the tables at most " +
       std::to_string(kReportMaxTableRows) + " rows (results.json and designs.csv hold every design).</p><h3>Designs</h3><div class=\"tablewrap\">" +
       designs_table(results, tables) + "</div><h3>Pareto set</h3><div class=\"tablewrap\">" +
       pareto_table(results, tables) + "</div></section>\n";
  o += nearest_section_html(results, tables);
  Json data = {{"summary", summary_data(results)},
               {"page_rows", kReportPageRows},
               {"tables", std::move(tables)},
               {"figures", Json::array()}};
  for (ReportFigure& f : figures)
    data["figures"].push_back(
        {{"name", f.name}, {"title", f.title}, {"renderer", f.renderer}, {"spec", std::move(f.spec)}});
  o += "<script type=\"application/json\" id=\"limbmatch-data\">" + script_json(data) + "</script>\n";
  o += inline_script(kMain);
  o += "</body>\n</html>\n";
  return o;
}

std::vector<ReportTrajectory> read_report_trajectories(const std::string& dir, const Json& results) {
  namespace fs = std::filesystem;
  std::vector<std::string> designs = {"reference"};
  for (const Json* b : found_best(results)) designs.push_back(b->at("objective").get<std::string>());
  std::vector<ReportTrajectory> out;
  for (std::size_t k = 0; k < scenario_count(results); ++k)
    for (const std::string& design : designs) {
      const fs::path path = fs::path(dir) / ("trajectory_" + design + "_scenario" + std::to_string(k) + ".csv");
      std::ifstream in(path, std::ios::binary);
      if (!in) continue;
      try {
        out.push_back({design, k, read_samples_csv(in)});
      } catch (const std::runtime_error& e) {
        throw InputError(path.string(), {{"", e.what()}});
      }
    }
  return out;
}

}  // namespace limbmatch
