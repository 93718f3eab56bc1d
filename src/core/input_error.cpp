#include "limbmatch/core/input_error.hpp"

namespace limbmatch {

namespace {

// The line that stands for the problems past kMaxReportedProblems.
std::string more_line(std::size_t total) {
  return "... and " + std::to_string(total - kMaxReportedProblems) + " more problems (" +
         std::to_string(total) + " in all)";
}

std::string report(const std::string& source, const std::vector<InputProblem>& problems) {
  std::string text;
  const std::string prefix = source.empty() ? "" : source + ": ";
  for (std::size_t i = 0; i < problems.size() && i < kMaxReportedProblems; ++i) {
    const InputProblem& p = problems[i];
    if (!text.empty()) text += '\n';
    text += prefix;
    text += p.path.empty() ? p.reason : p.path + ": " + p.reason;
  }
  if (problems.size() > kMaxReportedProblems) text += '\n' + prefix + more_line(problems.size());
  return text;
}

}  // namespace

InputError::InputError(std::string source, std::vector<InputProblem> problems)
    : std::runtime_error(report(source, problems)),
      source_(std::move(source)),
      problems_(std::move(problems)) {}

std::string join_path(std::string_view path, std::string_view key) {
  std::string p(path);
  if (!path.empty() && !key.empty() && key.front() != '[') p += '.';
  p += key;
  return p;
}

std::string index_path(std::string_view path, std::size_t i) {
  return std::string(path) + "[" + std::to_string(i) + "]";
}

void add_problem(std::vector<InputProblem>& out, std::string reason, std::string_view path) {
  if (!reason.empty()) out.push_back({std::string(path), std::move(reason)});
}

void add_problem(std::vector<InputProblem>& out, std::string reason, std::string_view array,
                 std::size_t i, std::string_view key) {
  if (!reason.empty()) out.push_back({join_path(index_path(array, i), key), std::move(reason)});
}

void append_problems(std::vector<InputProblem>& out, std::string_view prefix,
                     const std::vector<InputProblem>& problems) {
  for (const auto& p : problems) out.push_back({join_path(prefix, p.path), p.reason});
}

void throw_if_any(const std::string& source, const std::vector<InputProblem>& problems) {
  if (!problems.empty()) throw InputError(source, problems);
}

std::string problems_text(const std::vector<InputProblem>& problems) {
  std::string text;
  for (std::size_t i = 0; i < problems.size() && i < kMaxReportedProblems; ++i) {
    const InputProblem& p = problems[i];
    if (!text.empty()) text += "; ";
    text += p.path.empty() ? p.reason : p.path + ": " + p.reason;
  }
  if (problems.size() > kMaxReportedProblems) text += "; " + more_line(problems.size());
  return text;
}

}  // namespace limbmatch
