// Bad input, as every layer reports it: a list of problems, each at the path
// of the offending field (`thigh.masses[1].position`, `initial.knee`), named
// as the JSON keys are, with a reason that gives the rule and the value found.
// The library's validate() functions return problems relative to the object
// they check; whoever holds the object's place in a document (the JSON layer)
// or the API call (search, simulate, ...) puts its own prefix in front.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace limbmatch {

struct InputProblem {
  std::string path;    // field path, "" for the object itself
  std::string reason;  // what is wrong, with the value found
};

// A report lists at most this many problems, then how many more there are
// (a document of 100,000 unknown keys gets 51 lines, not 100,000).
inline constexpr std::size_t kMaxReportedProblems = 50;

// Bad input: carries every problem found. what() is a printable report, one
// "source: path: reason" line per problem (the first kMaxReportedProblems). The source is a file name, the
// short name of the API that refused its arguments ("search"), or empty.
class InputError : public std::runtime_error {
 public:
  InputError(std::string source, std::vector<InputProblem> problems);
  const std::string& source() const { return source_; }
  const std::vector<InputProblem>& problems() const { return problems_; }

 private:
  std::string source_;
  std::vector<InputProblem> problems_;
};

// Path helpers: join_path("thigh", "masses") = "thigh.masses",
// join_path("objectives", "[1].closest") = "objectives[1].closest",
// join_path(p, "") = join_path("", p) = p; index_path(p, 1) = "p[1]".
std::string join_path(std::string_view path, std::string_view key);
std::string index_path(std::string_view path, std::size_t i);

// Appends {path, reason} unless `reason` is empty (a rule that holds); the
// path is built only then, so a check that passes allocates nothing.
void add_problem(std::vector<InputProblem>& out, std::string reason, std::string_view path);
// The same at `array[i].key` (`key` may be empty: the element itself).
void add_problem(std::vector<InputProblem>& out, std::string reason, std::string_view array,
                 std::size_t i, std::string_view key);

// Appends `problems` to `out`, each path under `prefix`.
void append_problems(std::vector<InputProblem>& out, std::string_view prefix,
                     const std::vector<InputProblem>& problems);

// Throws InputError(source, problems) unless there are none.
void throw_if_any(const std::string& source, const std::vector<InputProblem>& problems);

// The problems as one line, "path: reason; path: reason" (for a status
// message), the first kMaxReportedProblems of them.
std::string problems_text(const std::vector<InputProblem>& problems);

}  // namespace limbmatch
