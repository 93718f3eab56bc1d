// `limbmatch report DIR [--figures OUT]`: rebuilds DIR/report.html from
// DIR/results.json and the trajectory CSVs, without rerunning; with
// --figures also each plot's Vega-Lite spec and, where node is installed,
// its SVG (rendered by the Vega scripts the program carries).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "limbmatch/app/report.hpp"
#include "limbmatch/core/input_error.hpp"
#include "limbmatch/io/json_input.hpp"
#include "limbmatch/io/output_files.hpp"

namespace limbmatch::cli {

namespace {

namespace fs = std::filesystem;

// Renders OUT/NAME.vl.json to OUT/NAME.svg for each name: Vega and Vega-Lite
// evaluated as in a page (their bundles define globals), no canvas needed.
constexpr const char* kRenderScript = R"js(
const fs = require('fs'), path = require('path'), vm = require('vm');
const [scripts, out, ...names] = process.argv.slice(2);
for (const f of ['vega.min.js', 'vega-lite.min.js'])
  vm.runInThisContext(fs.readFileSync(path.join(scripts, f), 'utf8'), {filename: f});
(async () => {
  for (const name of names) {
    const spec = JSON.parse(fs.readFileSync(path.join(out, name + '.vl.json'), 'utf8'));
    const view = new vega.View(vega.parse(vegaLite.compile(spec).spec), {renderer: 'none'});
    fs.writeFileSync(path.join(out, name + '.svg'), await view.toSVG());
    view.finalize();
  }
})().catch((e) => { console.error(e && e.stack ? e.stack : String(e)); process.exit(1); });
)js";

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

bool have_node() { return std::system("command -v node >/dev/null 2>&1") == 0; }

// Runs node on the figures' specs in `out`; returns "" or why not.
std::string render_svgs(const std::string& out, const std::vector<ReportFigure>& figures) {
  if (!have_node()) return "node is not installed: the specs are written, not their SVGs";
  std::string tmp = (fs::temp_directory_path() / "limbmatch-figures-XXXXXX").string();
  if (::mkdtemp(tmp.data()) == nullptr) return "cannot make a temporary directory for the renderer";
  write_file_atomically(tmp + "/vega.min.js", report_scripts::vega());
  write_file_atomically(tmp + "/vega-lite.min.js", report_scripts::vega_lite());
  write_file_atomically(tmp + "/render.js", kRenderScript);
  std::string cmd = "node " + shell_quote(tmp + "/render.js") + " " + shell_quote(tmp) + " " + shell_quote(out);
  for (const ReportFigure& f : figures) cmd += " " + shell_quote(f.name);
  cmd += " 1>&2 </dev/null";
  const int status = std::system(cmd.c_str());
  std::error_code ec;
  fs::remove_all(tmp, ec);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "node failed to render the figures (see stderr)";
  return "";
}

}  // namespace

void add_report(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "report", "rebuild DIR/report.html from a run's results (results.json, trajectory CSVs)");
  auto dir = std::make_shared<std::string>();
  auto figures_dir = std::make_shared<std::string>();
  cmd->add_option("DIR", *dir, "a results directory (limbmatch run --out DIR)")->required();
  cmd->add_option("--figures", *figures_dir,
                  "also write each plot's Vega-Lite spec (NAME.vl.json) and, with node installed, its "
                  "SVG (NAME.svg) into this directory");
  cmd->footer(help_footer("limbmatch report out/ --figures out/figures",
                          "DIR/results.json and DIR/trajectory_*.csv as limbmatch run wrote them",
                          "0 success; 1 a file could not be written or rendered; 2 DIR holds no readable "
                          "results document"));
  cmd->callback([&action, dir, figures_dir] {
    action = [dir, figures_dir]() -> int {
      const std::string results_path = (fs::path(*dir) / "results.json").string();
      const Json results = load_json_file(results_path, kMaxResultsBytes);
      std::string html;
      std::vector<ReportFigure> figures;
      try {
        const auto trajectories = read_report_trajectories(*dir, results);
        html = report_html(results, trajectories);
        if (!figures_dir->empty()) figures = report_figures(results, trajectories);
      } catch (const Json::exception& e) {
        throw InputError(results_path, {{"", std::string("is not a results document of this limbmatch: ") + e.what()}});
      }
      const std::string report_path = (fs::path(*dir) / kReportName).string();
      replace_in_output_set(*dir, kReportName, html);
      Json out = {{"report", report_path}, {"bytes", html.size()}};
      if (!figures_dir->empty()) {
        fs::create_directories(*figures_dir);
        Json list = Json::array();
        for (const ReportFigure& f : figures) {
          const std::string spec = (fs::path(*figures_dir) / (f.name + ".vl.json")).string();
          write_file_atomically(spec, f.spec.dump(1) + "\n");
          list.push_back({{"name", f.name}, {"title", f.title}, {"spec", spec}});
        }
        const std::string why_not = render_svgs(*figures_dir, figures);
        for (Json& f : list)
          if (why_not.empty()) f["svg"] = (fs::path(*figures_dir) / (f["name"].get<std::string>() + ".svg")).string();
        out["figures"] = list;
        if (!why_not.empty()) out["svg_note"] = why_not;
        std::cout << out.dump(2) << '\n';
        return why_not.empty() || why_not.rfind("node is not installed", 0) == 0 ? 0 : 1;
      }
      std::cout << out.dump(2) << '\n';
      return 0;
    };
  });
}

}  // namespace limbmatch::cli
