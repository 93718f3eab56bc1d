#include "report_nearest.hpp"


namespace limbmatch {

namespace {

double at(const Json& j, const char* key) {
  return j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : 0.0;
}

}  // namespace

std::optional<ReportFigure> nearest_figure(const Json& results) {
  if (!results.contains("nearest")) return std::nullopt;
  const Json& n = results.at("nearest");
  const std::string kind = n.value("budget_kind", std::string("total_mass"));
  Json values = Json::array();
  for (const Json& f : n.at("front")) {
    if (!f.value("found", false)) continue;
    const Json& d = f.at("deviation_bodies");
    for (auto [name, key] : {std::pair{"hip", "max_hip_angle_deg"}, std::pair{"knee", "max_knee_angle_deg"}})
      values.push_back({{"budget", f.at("budget")}, {"angle", name}, {"deviation", at(d, key)},
                        {"event_ms", at(d, "max_event_time_ms")}, {"similar", f.value("similar", false)}});
  }
  Json layers = Json::array();
  layers.push_back(
      {{"mark", {{"type", "line"}, {"point", {{"filled", true}, {"size", 40}}}, {"strokeWidth", 2}}},
       {"encoding",
        {{"x", {{"field", "budget"}, {"type", "quantitative"}, {"title", kind + " budget [kg]"},
                {"scale", {{"zero", false}}}}},
         {"y", {{"field", "deviation"}, {"type", "quantitative"},
                {"title", "max angle difference from the healthy swing [deg]"}}},
         {"color", {{"field", "angle"}, {"type", "nominal"}, {"title", ""}}},
         {"tooltip", {{{"field", "budget"}}, {{"field", "angle"}}, {{"field", "deviation"}},
                      {{"field", "event_ms"}, {"title", "max event-time difference [ms]"}}}}}}});
  if (n.contains("similar_budget") && n.at("similar_budget").is_number())
    layers.push_back({{"data", {{"values", Json::array({Json{{"similar", n.at("similar_budget")}}})}}},
                      {"mark", {{"type", "rule"}, {"color", "#777777"}, {"strokeDash", {4, 3}}}},
                      {"encoding", {{"x", {{"field", "similar"}, {"type", "quantitative"}}}}}});
  ReportFigure f;
  f.name = "nearest";
  f.title = "Nearest under a mass budget: deviation from the healthy swing (dashed: the lightest similar design)";
  f.spec = {{"$schema", "https://vega.github.io/schema/vega-lite/v6.json"},
            {"width", 560},
            {"height", 340},
            {"data", {{"values", values}}},
            {"layer", layers}};
  return f;
}

std::string nearest_section_html(const Json& results, Json& tables) {
  if (!results.contains("nearest")) return {};
  const Json& n = results.at("nearest");
  std::string o = "<section id=\"nearest\"><h2>Nearest under a mass budget</h2><p class=\"note\">Per budget (" +
                  n.value("budget_kind", std::string()) + ", measure " + n.value("measure", std::string()) +
                  ") the design whose swing departs least from the healthy leg's, simulated from its own "
                  "bodies. Above the lightest similar design the departure is zero.</p>";
  const std::string header =
      "<th>budget [kg]</th><th>label</th><th>total mass [kg]</th><th>prosthesis mass [kg]</th><th>similar</th>"
      "<th>max hip [deg]</th><th>max knee [deg]</th><th>rms hip [deg]</th><th>rms knee [deg]</th>"
      "<th>events [ms]</th><th>surrogate [rad]</th><th>deviation [rad]</th><th>evaluations</th>";
  std::vector<std::string> rows;
  for (const Json& f : n.at("front")) {
    const auto value = [&](const Json& j, const char* key) { return report_cell(j.value(key, Json())); };
    std::string r = value(f, "budget");
    if (!f.value("found", false)) {
      r += "<td>no design</td>";
      for (int i = 0; i < 11; ++i) r += "<td></td>";
      rows.push_back(std::move(r));
      continue;
    }
    const Json& d = f.at("deviation_bodies");
    r += value(f, "label") + value(f, "total_mass") + value(f, "prosthesis_mass") + value(f, "similar") +
         value(d, "max_hip_angle_deg") + value(d, "max_knee_angle_deg") + value(d, "rms_hip_angle_deg") +
         value(d, "rms_knee_angle_deg") + value(d, "max_event_time_ms") + value(f, "surrogate") + value(d, "value") +
         value(f, "evaluations");
    rows.push_back(std::move(r));
  }
  return o + "<div class=\"tablewrap\">" + report_table("nearest-table", header, rows, tables) + "</div></section>\n";
}

}  // namespace limbmatch
