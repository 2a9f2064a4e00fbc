#include "runs_csv.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

#include "isim/base/errors.hpp"

namespace isim::campaign {

namespace {

std::string CsvQuote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += "\"\"";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out + "\"";
}

// Whether a kept row's field reads back as CsvRow wrote it, so that the summary and the videos
// (std::stoi, std::stod) can read it: run indices are checked by the caller; the whole-number
// columns are digits; termination and message are text; every other column (metrics, varied
// values) is a number that strtod reads to its end, or empty where the run measured none.
bool FieldAsWritten(const std::string& column, const std::string& v) {
  if (column == "termination" || column == "message") return true;
  if (column == "cell") return !v.empty() && v.size() <= 9 && v.find_first_not_of("0123456789") == std::string::npos;
  if (column == "hit") return v == "0" || v == "1";
  if (column == "seed" || column == "detection_dropouts")
    return v.size() <= 20 && v.find_first_not_of("0123456789") == std::string::npos &&
           (!v.empty() || column == "detection_dropouts");
  if (v.empty()) return true;
  if (std::isspace(static_cast<unsigned char>(v[0]))) return false;  // strtod would skip it
  char* end = nullptr;
  errno = 0;
  std::strtod(v.c_str(), &end);
  return end == v.c_str() + v.size() && errno != ERANGE;
}

}  // namespace

std::vector<std::string> CsvSplit(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  bool q = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (q) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') cur += '"', ++i;
      else if (c == '"') q = false;
      else cur += c;
    } else if (c == '"') {
      q = true;
    } else if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}

std::string CsvHeader(const CampaignSpec& c) {
  std::string h = "run,cell,seed,termination,hit,miss_distance_m,miss_minus_radii_m,"
                  "time_to_closest_s,speed_at_closest_mps,impact_h_m,impact_v_m,image_error_at_closest,"
                  "convergence_time_s,steady_image_error,lyapunov_violation_fraction,"
                  "peak_lateral_accel_mps2,detection_dropouts,t_end_s,max_tilt_deg";
  for (const auto& d : c.vary) h += "," + d.path;
  return h + ",message\n";
}

std::string CsvRow(const RunRecord& r) {
  const auto Num = ExactNumber;
  std::string row = std::to_string(r.spec.index) + "," + std::to_string(r.spec.cell) + "," +
                    std::to_string(r.spec.seed) + "," + sim::TerminationName(r.termination) + "," +
                    (r.intercept.hit ? "1" : "0") + ",";
  const bool m = r.intercept.measured;
  row += (m ? Num(r.intercept.miss_distance_m) : "") + ",";
  row += (m ? Num(r.intercept.miss_distance_m - r.intercept.hit_radius_m) : "") + ",";
  row += (m ? Num(r.intercept.time_to_closest_s) : "") + ",";
  row += (m ? Num(r.intercept.speed_at_closest_mps) : "") + ",";
  auto opt = [&](double v) { return (m && std::isfinite(v) ? Num(v) : std::string()) + ","; };
  row += opt(r.intercept.impact_h_m) + opt(r.intercept.impact_v_m);
  row += opt(r.intercept.image_error_at_closest) + opt(r.intercept.convergence_time_s);
  row += opt(r.intercept.steady_image_error) + opt(r.intercept.lyapunov_violation_fraction);
  row += opt(r.intercept.peak_lateral_accel_mps2);
  row += (m ? std::to_string(r.intercept.detection_dropouts) : "") + ",";
  row += Num(r.t_end_s) + "," + Num(r.max_tilt_deg);
  for (double v : r.spec.values) row += "," + Num(v);
  return row + "," + CsvQuote(r.message) + "\n";
}

std::size_t RunsTable::Column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw InputError(path + ": no column '" + name + "'");
  return static_cast<std::size_t>(it - columns.begin());
}

RunsTable ReadRunsCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read (run the campaign first)");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw InputError(path + ": read error");
  return ParseRunsCsv(text, path);
}

RunsTable ParseRunsCsv(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  RunsTable t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ": empty");
  t.columns = CsvSplit(line);
  while (std::getline(in, line)) {
    auto f = CsvSplit(line);
    if (f.size() == t.columns.size()) t.rows.push_back(std::move(f));
  }
  return t;
}

ResumeRows ParseResumeRows(const std::string& text, const std::string& header, int total, const std::string& path) {
  std::istringstream f(text);
  std::string line;
  if (!std::getline(f, line) || line + "\n" != header)
    throw InputError(path + ": its columns differ from this scenario's; cannot resume");
  const std::vector<std::string> names = CsvSplit(line);
  const std::size_t columns = names.size();
  ResumeRows r;
  r.done.assign(static_cast<std::size_t>(std::max(total, 0)), 0);
  r.kept = header;
  while (std::getline(f, line)) {
    if (f.eof()) break;  // no newline: a row cut by the interruption, redone
    const auto fields = CsvSplit(line);
    if (fields.size() != columns) break;  // a damaged row: it and the rest are redone
    const std::string& first = fields[0];
    if (first.empty() || first.size() > 9 || first.find_first_not_of("0123456789") != std::string::npos) break;
    const int idx = std::stoi(first);
    if (idx >= total || r.done[static_cast<std::size_t>(idx)]) break;
    bool as_written = true;  // a garbled number is damage too (the summary would throw on it)
    for (std::size_t i = 1; i < columns && as_written; ++i) as_written = FieldAsWritten(names[i], fields[i]);
    if (!as_written) break;
    r.done[static_cast<std::size_t>(idx)] = 1;
    r.kept += line + "\n";
  }
  return r;
}

}  // namespace isim::campaign
