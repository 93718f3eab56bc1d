// limbmatch._limbmatch: the library for Python (python/limbmatch/ wraps it).
// Every input is the dict a JSON file would hold, converted to JSON
// (json_convert.hpp) and read by the io layer's parsers, so a dict is
// checked exactly as the command line checks the file; every document
// returned is the one the command line prints, as Python values. Calls that
// may run long release the GIL and stop on Ctrl-C (interruptible.hpp).
#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "interruptible.hpp"
#include "json_convert.hpp"
#include "limbmatch/app/results.hpp"
#include "limbmatch/app/run.hpp"
#include "limbmatch/app/validation.hpp"
#include "limbmatch/core/threads.hpp"
#include "limbmatch/core/version.hpp"
#include "limbmatch/io/coefficients_json.hpp"
#include "limbmatch/io/job.hpp"
#include "limbmatch/io/limb_json.hpp"
#include "limbmatch/io/scenario_json.hpp"
#include "limbmatch/io/simulation_json.hpp"
#include "limbmatch/sim/simulate.hpp"

namespace py = pybind11;

namespace limbmatch::python {

namespace {

// ---- inputs ---------------------------------------------------------------

Limb read_limb(py::handle limb) {
  return parse_limb_document(to_json(limb, "limb", ""), "limb");
}

DynamicsPath read_path(const std::string& path, const std::string& source) {
  if (path == "bodies") return DynamicsPath::bodies;
  if (path == "coefficients") return DynamicsPath::coefficients;
  throw InputError(source, {{"path", "must be bodies or coefficients; got " + path}});
}

// None = the job's search.threads; otherwise 0 = all cores, N = N threads.
std::optional<int> read_threads(const std::optional<long long>& threads,
                                const std::string& source) {
  if (!threads) return std::nullopt;
  if (*threads < 0 || *threads > 1'000'000)
    throw InputError(source, {{"threads", "must be a whole number >= 0 (0 = all cores); got " +
                                              std::to_string(*threads)}});
  return static_cast<int>(*threads);
}

Job read_job(py::handle job) { return parse_job(to_json(job, "job", ""), "job"); }

// A document written to a stream by the io layer, as Python values.
template <class Write>
py::object written_document(Write&& write) {
  std::ostringstream os;
  write(os);
  return to_python(Json::parse(os.str()));
}

// ---- simulation results -----------------------------------------------------

using Samples = std::span<const Sample>;

// The samples of a batch's swings, in blocks of 8 MiB that each worker fills
// in turn, backed by transparent huge pages where the kernel gives them: a
// batch of thousands of swings then takes a few page faults rather than
// eight a swing, which the kernel would take one at a time (its page tables
// are shared by the workers). Lives as long as any result of the batch.
class SampleStore {
 public:
  struct Cursor {
    Sample* next = nullptr;
    std::size_t left = 0;  // samples
  };
  SampleStore() = default;
  SampleStore(const SampleStore&) = delete;
  SampleStore& operator=(const SampleStore&) = delete;
  ~SampleStore() {
    for (void* block : blocks_) std::free(block);
  }

  // Copies `samples` into the worker's block (a new one when it is full).
  Samples keep(const std::vector<Sample>& samples, Cursor& cursor) {
    const std::size_t n = samples.size();
    if (n > cursor.left) {
      constexpr std::size_t huge_page = std::size_t{2} << 20;
      const std::size_t rounded = (n * sizeof(Sample) + huge_page - 1) / huge_page * huge_page;
      const std::size_t bytes = std::max(std::size_t{8} << 20, rounded);
      void* block = std::aligned_alloc(huge_page, bytes);
      if (block == nullptr) throw std::bad_alloc();
      ::madvise(block, bytes, MADV_HUGEPAGE);  // a hint: without it, small pages
      {
        std::lock_guard<std::mutex> lock(mutex_);
        blocks_.push_back(block);
      }
      cursor = {static_cast<Sample*>(block), bytes / sizeof(Sample)};
    }
    Sample* out = cursor.next;
    std::uninitialized_copy(samples.begin(), samples.end(), out);  // trivially destructible
    cursor.next += n;
    cursor.left -= n;
    return {out, n};
  }

 private:
  static_assert(std::is_trivially_destructible_v<Sample>);
  std::mutex mutex_;
  std::vector<void*> blocks_;
};

// One simulated swing as Python sees it: the C++ result, shared and never
// changed, and the Python views of it made on first use.
struct Simulation {
  std::shared_ptr<const SimResult> result;  // a batch's: its samples are in `store`
  std::shared_ptr<const SampleStore> store;
  Samples samples_held;                     // in result->samples or in store
  std::shared_ptr<const Scenario> scenario;
  DynamicsPath path = DynamicsPath::bodies;
  py::object samples, events;  // caches (None until asked for)
};

template <class Get>
py::array_t<double> column(Samples samples, Get get) {
  py::array_t<double> a(static_cast<py::ssize_t>(samples.size()));
  double* p = a.mutable_data();
  for (const Sample& s : samples) *p++ = get(s);
  return a;
}

template <class Get>
py::array_t<double> pair_column(Samples samples, Get get) {
  py::array_t<double> a({static_cast<py::ssize_t>(samples.size()), py::ssize_t{2}});
  double* p = a.mutable_data();
  for (const Sample& s : samples) {
    const Vec2 v = get(s);
    *p++ = v.x();
    *p++ = v.y();
  }
  return a;
}

py::array_t<bool> locked_column(Samples samples) {
  py::array_t<bool> a(static_cast<py::ssize_t>(samples.size()));
  bool* p = a.mutable_data();
  for (const Sample& s : samples) *p++ = s.locked;
  return a;
}

// The columns of one number per sample, common to the document and the CSV.
void add_scalar_columns(py::dict& d, Samples s) {
  d["t"] = column(s, [](const Sample& x) { return x.t; });
  d["hip"] = column(s, [](const Sample& x) { return x.state.theta1; });
  d["knee"] = column(s, [](const Sample& x) { return x.state.knee(); });
  d["shank"] = column(s, [](const Sample& x) { return x.state.phi; });
  d["hip_rate"] = column(s, [](const Sample& x) { return x.state.theta1_rate; });
  d["knee_rate"] = column(s, [](const Sample& x) { return x.state.knee_rate(); });
  d["shank_rate"] = column(s, [](const Sample& x) { return x.state.phi_rate; });
  d["hip_acc"] = column(s, [](const Sample& x) { return x.theta1_acc; });
  d["knee_acc"] = column(s, [](const Sample& x) { return x.knee_acc(); });
  d["shank_acc"] = column(s, [](const Sample& x) { return x.phi_acc; });
  d["energy"] = column(s, [](const Sample& x) { return x.energy; });
}

// The samples as the keys of the JSON document (sample_json), one array
// each: (n,) for numbers, (n, 2) for the vectors, bool for locked.
py::dict samples_dict(Samples s) {
  py::dict d;
  add_scalar_columns(d, s);
  d["hip_force"] = pair_column(s, [](const Sample& x) { return x.forces.hip; });
  d["knee_force"] = pair_column(s, [](const Sample& x) { return x.forces.knee; });
  d["hip_force_link"] = pair_column(s, [](const Sample& x) { return x.forces.hip_link; });
  d["knee_force_link"] = pair_column(s, [](const Sample& x) { return x.forces.knee_link; });
  d["foot"] = pair_column(s, [](const Sample& x) { return x.foot; });
  d["locked"] = locked_column(s);
  for (auto item : d) item.second.attr("flags").attr("writeable") = false;
  return d;
}

// The columns of the CSV (`limbmatch simulate --csv`), in its order.
py::object samples_frame(Samples s) {
  const py::module_ pandas = py::module_::import("pandas");
  py::dict d;
  add_scalar_columns(d, s);
  d["hip_force_x"] = column(s, [](const Sample& x) { return x.forces.hip.x(); });
  d["hip_force_y"] = column(s, [](const Sample& x) { return x.forces.hip.y(); });
  d["knee_force_x"] = column(s, [](const Sample& x) { return x.forces.knee.x(); });
  d["knee_force_y"] = column(s, [](const Sample& x) { return x.forces.knee.y(); });
  d["hip_force_radial"] = column(s, [](const Sample& x) { return x.forces.hip_link.x(); });
  d["hip_force_tangential"] = column(s, [](const Sample& x) { return x.forces.hip_link.y(); });
  d["knee_force_radial"] = column(s, [](const Sample& x) { return x.forces.knee_link.x(); });
  d["knee_force_tangential"] = column(s, [](const Sample& x) { return x.forces.knee_link.y(); });
  d["foot_x"] = column(s, [](const Sample& x) { return x.foot.x(); });
  d["foot_y"] = column(s, [](const Sample& x) { return x.foot.y(); });
  d["locked"] = locked_column(s);
  return pandas.attr("DataFrame")(d);
}

Simulation wrap(SimResult&& result, std::shared_ptr<const Scenario> scenario, DynamicsPath path,
                 std::shared_ptr<const SampleStore> store = nullptr, Samples in_store = {}) {
  Simulation out;
  out.result = std::make_shared<const SimResult>(std::move(result));
  out.store = std::move(store);
  out.samples_held = out.store ? in_store : Samples(out.result->samples);
  out.scenario = std::move(scenario);
  out.path = path;
  return out;
}

// ---- progress and results of design jobs ----------------------------------

// Hands the library's progress to a Python callable (from whichever thread
// reports it, taking the GIL). The first exception the callable raises stops
// the run (the token) and is raised to the caller.
struct ProgressRelay {
  py::object callback;
  Cancellation* token = nullptr;
  std::optional<py::error_already_set> error;

  std::function<void(const std::string&, double)> sink() {
    if (callback.is_none()) return {};
    return [this](const std::string& phase, double fraction) {
      py::gil_scoped_acquire gil;
      if (error) return;
      try {
        callback(phase, fraction);
      } catch (py::error_already_set& e) {
        error.emplace(std::move(e));
        token->request();
      }
    };
  }
};

void warn(const std::string& note) {
  if (!note.empty() && PyErr_WarnEx(PyExc_RuntimeWarning, note.c_str(), 2) != 0)
    throw py::error_already_set();
}

RunReport run_design_job(const Job& job, RunOptions options, py::object progress) {
  Cancellation token;
  ProgressRelay relay{std::move(progress), &token, std::nullopt};
  options.progress = relay.sink();
  options.cancel = &token;
  options.force_hint = "force=True";
  RunReport report = call_interruptible(token, [&] { return run_job(job, options); });
  if (relay.error) throw std::move(*relay.error);
  // Only the watcher requests the token, and then it raised already.
  if (report.cancelled) throw std::runtime_error("cancelled");
  warn(report.threads.note);
  return report;
}

// ---- the functions ----------------------------------------------------------

py::object coefficients_of(py::handle limb) {
  return to_python(coefficients_json(coefficients(read_limb(limb))));
}

py::object modes_of(py::handle limb, double gravity) {
  const Limb l = read_limb(limb);
  if (const std::string why = gravity_problem(gravity); !why.empty())
    throw InputError("modes", {{"gravity", why}});
  return to_python(modes_json(coefficients(l), gravity));
}

Simulation simulate_one(py::handle limb, py::handle scenario, const std::string& path) {
  const DynamicsPath dp = read_path(path, "simulate");
  std::vector<InputProblem> problems;
  Json doc = Json::object();
  doc["limb"] = to_json(limb, "limb", problems);
  doc["scenario"] = to_json(scenario, "scenario", problems);
  throw_if_any("simulate", problems);
  Diagnostics diag;
  SimulationFile input = parse_simulation(doc, diag);
  diag.throw_if_any("simulate");
  Cancellation token;
  SimResult result =
      call_here(token, [&] { return simulate(input.limb, input.scenario, dp, &token); });
  return wrap(std::move(result), std::make_shared<const Scenario>(std::move(input.scenario)),
              dp);
}

std::vector<Simulation> simulate_batch(py::handle limbs, py::handle scenarios, long long threads,
                                       const std::string& path) {
  const DynamicsPath dp = read_path(path, "simulate_many");
  std::vector<InputProblem> problems;
  if (threads < 0 || threads > 1'000'000)
    problems.push_back({"threads", "must be a whole number >= 0 (0 = all cores); got " +
                                       std::to_string(threads)});
  // The JSON of each input, converted while the GIL is held.
  std::vector<Json> limb_docs, scenario_docs;
  const bool shared = PyDict_Check(scenarios.ptr());
  auto as_list = [&](py::handle h, const char* name) -> std::optional<py::sequence> {
    if (PyDict_Check(h.ptr()) || PyUnicode_Check(h.ptr()) || !PySequence_Check(h.ptr())) {
      problems.push_back({name, std::string("must be a list (one per limb)") +
                                    (std::string(name) == "scenarios" ? " or one dict" : "") +
                                    "; got " + Py_TYPE(h.ptr())->tp_name});
      return std::nullopt;
    }
    return py::reinterpret_borrow<py::sequence>(h);
  };
  if (const auto list = as_list(limbs, "limbs"))
    for (std::size_t i = 0; i < list->size(); ++i)
      limb_docs.push_back(to_json((*list)[i], index_path("limbs", i), problems));
  if (shared) {
    scenario_docs.push_back(to_json(scenarios, "scenarios", problems));
  } else if (const auto list = as_list(scenarios, "scenarios")) {
    for (std::size_t i = 0; i < list->size(); ++i)
      scenario_docs.push_back(to_json((*list)[i], index_path("scenarios", i), problems));
    if (scenario_docs.size() != limb_docs.size())
      problems.push_back({"scenarios", "must be one dict, or a list of one per limb (" +
                                           std::to_string(limb_docs.size()) + "); got " +
                                           std::to_string(scenario_docs.size())});
  }
  throw_if_any("simulate_many", problems);

  const std::size_t n = limb_docs.size();
  Cancellation token;
  const auto store = std::make_shared<SampleStore>();
  auto results = call_interruptible(token, [&] {
    tbb::task_arena arena(resolve_threads(static_cast<int>(threads)).used);
    std::vector<Limb> limbs_read(n);
    std::vector<Scenario> scenarios_read(scenario_docs.size());
    std::vector<std::vector<InputProblem>> found(n + scenario_docs.size());
    std::vector<SimResult> out(n);
    std::vector<Samples> held(n);
    arena.execute([&] {
      // Read and checked in parallel, each input on its own, as parse_simulation does.
      tbb::parallel_for(std::size_t{0}, scenario_docs.size(), [&](std::size_t j) {
        Diagnostics diag;
        scenarios_read[j] = parse_scenario(
            scenario_docs[j], shared ? "scenarios" : index_path("scenarios", j), diag);
        found[n + j] = diag.problems();
      });
      tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
        if (cancelled(&token)) return;
        Diagnostics diag;
        limbs_read[i] = parse_limb(limb_docs[i], index_path("limbs", i), diag);
        const std::size_t j = shared ? 0 : i;
        if (diag.empty() && found[n + j].empty()) {
          check_foot_clearance(limbs_read[i], scenarios_read[j],
                               shared ? "scenarios" : index_path("scenarios", j), diag);
          if (shared && !diag.empty()) {
            // Which limb meets the shared scenario's surface.
            std::vector<InputProblem> named;
            for (const InputProblem& p : diag.problems())
              named.push_back({p.path, p.reason + " (limbs[" + std::to_string(i) + "])"});
            found[i] = std::move(named);
            return;
          }
        }
        found[i] = diag.problems();
      });
      std::vector<InputProblem> all;
      for (const auto& f : found) all.insert(all.end(), f.begin(), f.end());
      if (cancelled(&token)) return;
      throw_if_any("simulate_many", all);

      // The swings: one workspace and scratch result per worker; each
      // result is copied to its own slot at its size (simulate() reserves
      // room for max_events events), its samples into the store.
      struct Worker {
        SimWorkspace workspace;
        SimResult scratch;
        SampleStore::Cursor cursor;
      };
      tbb::enumerable_thread_specific<Worker> workers;
      tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
        if (cancelled(&token)) return;  // the rest are not started
        const Scenario& sc = scenarios_read[shared ? 0 : i];
        const SwingSystem system = swing_system(limbs_read[i], sc.gravity, dp);
        Worker& w = workers.local();
        simulate(system, sc, w.workspace, w.scratch, &token);
        held[i] = store->keep(w.scratch.samples, w.cursor);
        std::vector<Sample> samples = std::move(w.scratch.samples);
        out[i] = w.scratch;  // all but the samples
        w.scratch.samples = std::move(samples);
      });
    });
    std::vector<std::shared_ptr<const Scenario>> kept;
    for (Scenario& sc : scenarios_read)
      kept.push_back(std::make_shared<const Scenario>(std::move(sc)));
    return std::make_tuple(std::move(out), std::move(kept), std::move(held));
  });
  auto& [out, kept, held] = results;
  std::vector<Simulation> wrapped;
  wrapped.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    wrapped.push_back(wrap(std::move(out[i]), kept[shared ? 0 : i], dp, store, held[i]));
  return wrapped;
}

py::object search_job(py::handle job, std::optional<long long> threads, bool force,
                      py::object progress) {
  const Job j = read_job(job);
  RunOptions options;
  options.threads = read_threads(threads, "search");
  options.force = force;
  options.verify = false;
  const RunReport report = run_design_job(j, std::move(options), std::move(progress));
  return written_document([&](std::ostream& os) { write_search_json(os, j, report); });
}

py::object run_design(py::handle job, py::object out, std::optional<long long> threads,
                      bool force, py::object progress) {
  const Job j = read_job(job);
  RunOptions options;
  options.threads = read_threads(threads, "run");
  options.force = force;
  if (!out.is_none())
    options.output_dir = py::module_::import("os").attr("fspath")(out).cast<std::string>();
  const std::string options_dir = options.output_dir;
  const RunReport report = run_design_job(j, std::move(options), std::move(progress));
  // With files: results.json as written (its `finished` lists the phases
  // done before it was, as the command line's does).
  if (!options_dir.empty()) return to_python(load_json_file(options_dir + "/results.json"));
  return to_python(results_json(j, report));
}

py::object validate_job(py::handle job) {
  return to_python(validation_json(read_job(job), "force=True"));
}

// InputError(message) with .source and .problems [(path, reason), ...].
PyObject* g_input_error = nullptr;

void raise_input_error(const InputError& e) {
  py::list problems;
  for (const InputProblem& p : e.problems()) problems.append(py::make_tuple(p.path, p.reason));
  py::object error = py::reinterpret_borrow<py::object>(g_input_error)(e.what());
  error.attr("source") = e.source();
  error.attr("problems") = problems;
  PyErr_SetObject(g_input_error, error.ptr());
}

}  // namespace

}  // namespace limbmatch::python

PYBIND11_MODULE(_limbmatch, m) {
  using namespace limbmatch;
  using namespace limbmatch::python;
  m.doc() = "limbmatch's library: coefficients, modes, swings and design jobs (see limbmatch).";
  m.attr("__version__") = LIMBMATCH_VERSION;
  note_main_thread();

  g_input_error = PyErr_NewExceptionWithDoc(
      "limbmatch.InputError",
      "Bad input, as the command line reports it: every problem with the JSON path of the\n"
      "field (`thigh.masses[1].position`). Attributes: source (what was read: 'limb',\n"
      "'simulate', 'job', ...) and problems, a list of (path, reason) tuples.",
      PyExc_ValueError, nullptr);
  m.attr("InputError") = py::handle(g_input_error);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      raise_input_error(e);
    }
  });

  py::class_<Simulation>(m, "SimulationResult",
                         "One simulated swing: status, counts, the resolved scenario, the "
                         "samples as numpy arrays and the events.")
      .def_property_readonly(
          "status", [](const Simulation& s) { return std::string(to_string(s.result->status)); },
          "How the swing ended: completed, first_contact, event_count, event_cap, "
          "resting_contact, step_failure, step_budget, invalid_initial_state or cancelled.")
      .def_property_readonly(
          "message", [](const Simulation& s) { return s.result->message; },
          "Why it ended, in words ('' when it completed).")
      .def_property_readonly(
          "path", [](const Simulation& s) { return std::string(to_string(s.path)); },
          "The dynamics path: bodies or coefficients.")
      .def_property_readonly(
          "end_time", [](const Simulation& s) { return s.result->end_time; },
          "Where the simulation stopped [s].")
      .def_property_readonly(
          "steps", [](const Simulation& s) { return s.result->steps; },
          "Accepted integration steps.")
      .def_property_readonly(
          "rhs_evaluations", [](const Simulation& s) { return s.result->rhs_evaluations; },
          "Right-hand-side evaluations.")
      .def_property_readonly(
          "scenario", [](const Simulation& s) { return to_python(scenario_to_json(*s.scenario)); },
          "The scenario as run, every default filled in (a dict).")
      .def_property_readonly(
          "samples",
          [](Simulation& s) {
            if (!s.samples) s.samples = samples_dict(s.samples_held);
            return s.samples;
          },
          "The samples as read-only numpy arrays, keyed as in the JSON document: t, hip, "
          "knee, shank, their _rate and _acc, energy (n,); hip_force, knee_force, "
          "hip_force_link, knee_force_link, foot (n, 2); locked (n,) bool.")
      .def_property_readonly(
          "events",
          [](Simulation& s) {
            if (!s.events) {
              py::list events;
              for (const Event& e : s.result->events) events.append(to_python(event_json(e)));
              s.events = events;
            }
            return s.events;
          },
          "The events (knee_lock, knee_unlock, contact) as dicts, as in the JSON document.")
      .def(
          "to_dict",
          [](const Simulation& s) {
            std::optional<SimResult> whole;  // a batch's result with its samples
            if (s.store) {
              whole.emplace(*s.result);
              whole->samples.assign(s.samples_held.begin(), s.samples_held.end());
            }
            return written_document([&](std::ostream& os) {
              write_simulation_json(os, whole ? *whole : *s.result, *s.scenario, s.path, -1);
            });
          },
          "The whole result as the document `limbmatch simulate` prints (a dict).")
      .def(
          "to_pandas", [](const Simulation& s) { return samples_frame(s.samples_held); },
          "The samples as a pandas.DataFrame with the columns of `limbmatch simulate --csv` "
          "(needs pandas).")
      .def("__len__", [](const Simulation& s) { return s.samples_held.size(); },
           "The number of samples.")
      .def("__repr__", [](const Simulation& s) {
        return "<limbmatch.SimulationResult status=" + std::string(to_string(s.result->status)) +
               " samples=" + std::to_string(s.samples_held.size()) +
               " events=" + std::to_string(s.result->events.size()) + ">";
      });

  m.def("coefficients", &coefficients_of, py::arg("limb"),
        "A limb's coefficients {a, b, d, e, f, h, k, s} (SI units), as `limbmatch coeffs`.\n\n"
        "limb: a limb object ({'thigh': {...}, 'shank': {...}}) or a design job (its "
        "reference limb).\nRaises InputError naming every problem by JSON path.");
  m.def("modes", &modes_of, py::arg("limb"), py::arg("gravity") = 9.81,
        "The limb's small-oscillation normal modes (knee free) and the straight leg's, as "
        "`limbmatch modes`.\n\ngravity: [m/s^2], finite and > 0.\nRaises InputError.");
  m.def("simulate", &simulate_one, py::arg("limb"), py::arg("scenario"),
        py::arg("path") = "bodies",
        "Simulates one hybrid swing (knee lock, foot contacts), as `limbmatch simulate` does "
        "for {'limb': limb, 'scenario': scenario}.\n\npath: 'bodies' (default) or "
        "'coefficients'. Returns a SimulationResult. Raises InputError (paths 'limb...', "
        "'scenario...'). Runs on the calling thread with the GIL released; SIGINT (Ctrl-C) "
        "stops it and raises what Python's handler raises (KeyboardInterrupt), or, under a "
        "handler that does not raise, returns the swing so far with status 'cancelled'.");
  m.def("simulate_many", &simulate_batch, py::arg("limbs"), py::arg("scenarios"),
        py::arg("threads") = 0, py::arg("path") = "bodies",
        "Simulates a batch of swings in parallel with the GIL released: limbs a list of limb "
        "objects, scenarios one scenario dict for all or a list of one per limb. threads: 0 = "
        "all cores. Returns a list of SimulationResult, each identical to simulate() of its "
        "pair whatever the thread count. Raises InputError (paths 'limbs[i]...', "
        "'scenarios[i]...'); Ctrl-C raises KeyboardInterrupt.");
  m.def("search", &search_job, py::arg("job"), py::arg("threads") = py::none(),
        py::arg("force") = false, py::arg("progress") = py::none(),
        "Searches a design job's design space and refines, as `limbmatch search`: returns "
        "its summary document (a dict).\n\nthreads: None = the job's search.threads, 0 = all "
        "cores. force: search even a grid larger than search.max_points. progress: "
        "callable(phase, fraction), called from worker threads. Raises InputError; Ctrl-C "
        "raises KeyboardInterrupt.");
  m.def("run", &run_design, py::arg("job"), py::arg("out") = py::none(),
        py::arg("threads") = py::none(), py::arg("force") = false,
        py::arg("progress") = py::none(),
        "Runs a design job end to end (search, refine, verify), as `limbmatch run`: returns "
        "the results.json document (a dict); out: a directory to write the results files "
        "to as well (None: write nothing).\n\nthreads, force, progress as for search(). "
        "Raises InputError; Ctrl-C raises KeyboardInterrupt (nothing written).");
  m.def("validate", &validate_job, py::arg("job"),
        "Checks a design job and returns the grid size it would test, as `limbmatch "
        "validate`. Raises InputError.");
}
