// The `nearest` level's part of report.html (report.cpp calls these): the
// deviation-against-budget front as a plot and a table, from results.json's
// `nearest` section. Internal to the app layer.
#pragma once

#include <optional>
#include <string>

#include "limbmatch/app/report.hpp"

namespace limbmatch {

// The front's plot: max hip and knee angle difference [deg] against the
// budget [kg], the lightest similar design's budget marked. None without a
// `nearest` section.
std::optional<ReportFigure> nearest_figure(const Json& results);

// A <section> with the front's table (budget, masses, angle and event-time
// differences, how each was found); "" without a `nearest` section.
std::string nearest_section_html(const Json& results);

}  // namespace limbmatch
