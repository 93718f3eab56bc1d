// The `nearest` level's part of report.html (report.cpp calls these): the
// deviation-against-budget front as a plot and a table, from results.json's
// `nearest` section. Internal to the app layer.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "limbmatch/app/report.hpp"

namespace limbmatch {

// The front's plot: max hip and knee angle difference [deg] against the
// budget [kg], the lightest similar design's budget marked. None without a
// `nearest` section.
std::optional<ReportFigure> nearest_figure(const Json& results);

// A <section> with the front's table (budget, masses, angle and event-time
// differences, how each was found), paged and sortable like the page's other
// tables (its rows go to `tables`); "" without a `nearest` section.
std::string nearest_section_html(const Json& results, Json& tables);

// report.cpp's table pieces, shared: a value's <td> (numbers carry their
// exact value for sorting; null is an empty cell) and a table that shows
// kReportPageRows rows at a time, its rows' cells in `tables[id]`.
std::string report_cell(const Json& value);
std::string report_table(const std::string& id, const std::string& header, const std::vector<std::string>& rows,
                         Json& tables);

}  // namespace limbmatch
