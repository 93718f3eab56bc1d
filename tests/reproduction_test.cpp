// docs/reproduction.md against the code: the generator is re-run (its fast
// subset: every table, without the two slowest interpretation searches) into a
// temporary directory, and every number of the committed document is
// compared with the freshly computed value.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace limbmatch::test {
namespace {

// One number of the document: its printed text, its marker kind (v = value
// to the printed digits, lt = an upper bound, skip = not computed by the
// generator run that wrote it) and its name.
struct Marker {
  std::string text;
  std::string kind;
  std::string name;
};

std::vector<Marker> markers(const std::string& doc) {
  static const std::regex re(R"(([-+]?[0-9][0-9.]*(?:e[-+]?[0-9]+)?%?|\(skipped\))<!--(v|lt|skip):([A-Za-z0-9_.]+)-->)");
  std::vector<Marker> out;
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back({(*it)[1].str(), (*it)[2].str(), (*it)[3].str()});
  return out;
}

struct Fresh {
  std::map<std::string, double> values;
  std::set<std::string> skipped;
  std::string doc;
};

// Runs the generator once for the whole test program (about 5 s).
const Fresh& fresh() {
  static const Fresh f = [] {
    const std::string out = ::testing::TempDir() + "reproduction_" + std::to_string(::getpid());
    std::filesystem::create_directories(out);
    const std::string cmd = "/usr/bin/python3 " + source_path("docs/reproduction/reproduce.py") +
                            " --limbmatch " + LIMBMATCH_CLI + " --count " + LIMBMATCH_REPRODUCE_COUNT +
                            " --out " + out + " --fast --no-plots >" + out + "/log 2>&1";
    Fresh r;
    if (std::system(cmd.c_str()) != 0) {
      ADD_FAILURE() << "generator failed:\n" << read_file(out + "/log");
      return r;
    }
    const auto j = nlohmann::json::parse(read_file(out + "/reproduction/values.json"));
    for (const auto& [k, v] : j.at("values").items()) r.values[k] = v.get<double>();
    for (const auto& s : j.at("skipped")) r.skipped.insert(s.get<std::string>());
    r.doc = read_file(out + "/reproduction.md");
    std::filesystem::remove_all(out);
    return r;
  }();
  return f;
}

// Mismatches between a document's numbers and the fresh values, one line each.
std::vector<std::string> mismatches(const std::string& doc, const Fresh& f) {
  std::vector<std::string> bad;
  for (const Marker& m : markers(doc)) {
    if (f.skipped.count(m.name) || m.kind == "skip") continue;
    const auto it = f.values.find(m.name);
    if (it == f.values.end()) {
      bad.push_back(m.name + ": not computed by the generator");
      continue;
    }
    std::string t = m.text;
    double scale = 1.0;
    if (!t.empty() && t.back() == '%') {
      t.pop_back();
      scale = 100.0;
    }
    const double printed = std::stod(t);
    const double value = it->second * scale;
    if (m.kind == "lt") {
      if (!(value < printed)) bad.push_back(m.name + ": " + std::to_string(value) + " not below " + m.text);
      continue;
    }
    // Printed to d decimals: it must be the value rounded there. Half a unit of
    // the last digit, plus 1e-12 relative for values that sit on a rounding tie.
    const auto dot = t.find('.');
    const int decimals = dot == std::string::npos ? 0 : static_cast<int>(t.size() - dot - 1);
    const double tol = 0.5 * std::pow(10.0, -decimals) * (1 + 1e-9) + 1e-12 * std::abs(value);
    if (!(std::abs(printed - value) <= tol))
      bad.push_back(m.name + ": document says " + m.text + ", code gives " + std::to_string(value));
  }
  return bad;
}

TEST(Reproduction, EveryNumberOfTheDocumentMatchesTheCode) {
  const Fresh& f = fresh();
  ASSERT_FALSE(f.values.empty());
  const std::string doc = read_file(source_path("docs/reproduction.md"));
  const auto ms = markers(doc);
  // The document carries a few hundred numbers; far fewer means the markers broke.
  ASSERT_GT(ms.size(), 300u);
  EXPECT_EQ(doc.find("{{"), std::string::npos) << "an unfilled placeholder";
  for (const auto& line : mismatches(doc, f)) ADD_FAILURE() << line;
}

TEST(Reproduction, DocumentAndTemplateNameTheSameNumbers) {
  const Fresh& f = fresh();
  ASSERT_FALSE(f.doc.empty());
  std::vector<std::string> committed, regenerated;
  for (const auto& m : markers(read_file(source_path("docs/reproduction.md")))) committed.push_back(m.name);
  for (const auto& m : markers(f.doc)) regenerated.push_back(m.name);
  EXPECT_EQ(committed, regenerated) << "docs/reproduction.md is stale: regenerate it";
  // The fast subset skips only the two slowest kinematic searches.
  EXPECT_LE(f.skipped.size(), 4u);
}

TEST(Reproduction, AChangedNumberIsCaught) {
  const Fresh& f = fresh();
  ASSERT_FALSE(f.values.empty());
  std::string doc = read_file(source_path("docs/reproduction.md"));
  for (const std::string name : {"p1.omega1", "p2.int.shipped.kinematic.solutions", "p2.ref.min_mass"}) {
    const std::string tag = "<!--v:" + name + "-->";
    const auto at = doc.find(tag);
    ASSERT_NE(at, std::string::npos) << name;
    // Bump the last printed digit (9 -> 8, otherwise +1).
    char& last = doc[at - 1];
    const char original = last;
    last = original == '9' ? '8' : static_cast<char>(original + 1);
    const auto bad = mismatches(doc, f);
    bool found = false;
    for (const auto& line : bad) found = found || line.rfind(name + ":", 0) == 0;
    EXPECT_TRUE(found) << name;
    last = original;
  }
  // A bound the value exceeds is caught too.
  std::string tight = doc;
  const std::string lt = "<!--lt:p1.fig3.energy_drift-->";
  const auto at = tight.find(lt);
  ASSERT_NE(at, std::string::npos);
  const auto start = tight.rfind(' ', at) + 1;
  tight.replace(start, at - start, "1e-15");
  EXPECT_FALSE(mismatches(tight, f).empty());
}

}  // namespace
}  // namespace limbmatch::test
