#include "train/loss_log.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/file_io.h"
#include "io/png.h"
#include "io/plot.h"

namespace mofa {
namespace {

// Files written before the gpos, gvel and contact terms have 7 per side:
// rot traj vel acc joint foot total.
constexpr int kOldTerms = 7;
int old_term(int i) { return i < kOldTerms - 1 ? i : kLossTerms - 1; }

}  // namespace

std::string loss_csv_header() {
  std::string h = "step,samples,wall_s,lr";
  for (const char* t : kLossTermNames) h += std::string(",train_") + t;
  for (const char* t : kLossTermNames) h += std::string(",val_") + t;
  return h;
}

std::string loss_csv_line(const LossRow& row) {
  std::ostringstream s;
  s.precision(8);
  s << row.step << ',' << row.samples << ',' << row.wall_s << ',' << row.lr;
  for (int i = 0; i < kLossTerms; ++i) s << ',' << row.train.at(i);
  for (int i = 0; i < kLossTerms; ++i) {
    s << ',';
    if (row.has_val) s << row.val.at(i);
  }
  return s.str();
}

bool parse_loss_csv_line(const std::string& line, LossRow* row) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (line.size() && line.back() == ',') cells.push_back("");
  const bool old = cells.size() == 4 + 2 * kOldTerms;
  const int n = old ? kOldTerms : kLossTerms;
  if (!old && cells.size() != 4 + 2 * kLossTerms) return false;
  auto slot = [&](int i) { return old ? old_term(i) : i; };
  auto number = [](const std::string& c, double* out) {
    char* end = nullptr;
    *out = std::strtod(c.c_str(), &end);
    return !c.empty() && *end == '\0';
  };
  LossRow r;
  double step, samples;
  if (!number(cells[0], &step) || !number(cells[1], &samples) || !number(cells[2], &r.wall_s) ||
      !number(cells[3], &r.lr)) {
    return false;
  }
  r.step = static_cast<int64_t>(step);
  r.samples = static_cast<int64_t>(samples);
  for (int i = 0; i < n; ++i) {
    if (!number(cells[4 + i], &r.train.at(slot(i)))) return false;
  }
  r.has_val = !cells[4 + n].empty();
  for (int i = 0; i < n && r.has_val; ++i) {
    if (!number(cells[4 + n + i], &r.val.at(slot(i)))) return false;
  }
  *row = r;
  return true;
}

bool LossLog::open(const std::string& path, int64_t keep_until, std::string* error) {
  path_ = path;
  rows_.clear();
  if (keep_until >= 0) {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
      LossRow r;
      if (parse_loss_csv_line(line, &r) && r.step <= keep_until) rows_.push_back(r);
    }
  }
  return rewrite(error);
}

bool LossLog::append(const LossRow& row, std::string* error) {
  // A write cut short (a full disk) is cut back off: the file keeps exactly its rows.
  if (!append_file(path_, loss_csv_line(row) + "\n", error)) return false;
  rows_.push_back(row);
  return true;
}

bool LossLog::rewrite(std::string* error) {
  std::string text = loss_csv_header() + "\n";
  for (const LossRow& r : rows_) text += loss_csv_line(r) + "\n";
  return write_file_atomic(path_, text, error);
}

bool write_loss_plot(const std::string& path, const std::vector<LossRow>& rows, std::string* error) {
  PlotSeries train{"train", {31, 119, 180}, {}, {}};
  PlotSeries val{"val", {230, 85, 13}, {}, {}};
  for (const LossRow& r : rows) {
    train.x.push_back(static_cast<double>(r.step));
    train.y.push_back(r.train.total);
    if (r.has_val) {
      val.x.push_back(static_cast<double>(r.step));
      val.y.push_back(r.val.total);
    }
  }
  PlotOptions options;
  const std::vector<uint8_t> rgb = render_line_plot({train, val}, options);
  return write_png_rgb(path, options.width, options.height, rgb, error);
}

}  // namespace mofa
