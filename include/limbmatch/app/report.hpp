// report.html: a run's answer at a glance, one self-contained page that opens
// from disk with no network. A summary, SVG drawings of the reference leg and
// each objective's answer to scale, Vega-Lite plots (the trajectories, the
// swing, the design space; Vega's scripts inlined) and sortable tables.
//
// Everything in it comes from the results document (results.json) and the
// answers' trajectories, so `limbmatch report DIR` rebuilds the same page
// from a results directory as a run writes from memory.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "limbmatch/io/json_input.hpp"
#include "limbmatch/sim/simulate.hpp"

namespace limbmatch {

inline constexpr const char* kReportName = "report.html";

// Down-sampling limits (by stride, so deterministic) that keep a report
// small and quick to draw whatever the run's size: solutions in the
// design-space plot, points per trajectory curve (200 for a plot 340 px
// wide, a curve's last sample always kept: a browser's time grows with the
// points, 1000 of them cost a 1e5-solution report a second of CPU), rows
// per table.
inline constexpr std::size_t kReportMaxSolutionPoints = 4000;
inline constexpr std::size_t kReportMaxCurvePoints = 200;
inline constexpr std::size_t kReportMaxTableRows = 500;
// Rows a table shows at a time (the page pages through the rest).
inline constexpr std::size_t kReportPageRows = 25;
// A scatter plot of more points than this draws on a canvas, not as SVG
// (one DOM element per point).
inline constexpr std::size_t kReportMaxSvgPoints = 1000;

// One swing the report plots: the reference's or an objective's answer's, in
// one verify scenario (the file trajectory_<design>_scenario<k>.csv).
struct ReportTrajectory {
  std::string design;  // "reference" or the objective's name
  std::size_t scenario = 0;
  std::vector<Sample> samples;
};

// A plot: its name (an HTML id and a file name) and its Vega-Lite spec with
// the data inline.
struct ReportFigure {
  std::string name;
  std::string title;
  Json spec;
  std::string renderer = "svg";  // how the page draws it: "svg" or "canvas"
};

// The plots of a run: per verify scenario the angles and joint forces
// against time; the stroboscopic swing of the reference and the lightest
// answer; the design space; for a similar match, lambda against total mass.
std::vector<ReportFigure> report_figures(const Json& results,
                                         const std::vector<ReportTrajectory>& trajectories);

// The page.
std::string report_html(const Json& results, const std::vector<ReportTrajectory>& trajectories);

// The trajectories of a results directory that the report plots: the
// reference's and each found objective's, per scenario of results.json's
// job. A missing file is left out (a run without trajectories); one that
// does not read throws InputError naming it.
std::vector<ReportTrajectory> read_report_trajectories(const std::string& dir, const Json& results);

// The scripts inlined into the page (generated from report/node_modules at
// build time, cmake/embed_scripts.cmake).
namespace report_scripts {
const std::string& vega();
const std::string& vega_lite();
}  // namespace report_scripts

}  // namespace limbmatch
