// The run's loss history: DIR/losses.csv, one row per validation interval
// (step, samples, wall time, lr, the mean train loss terms since the last
// row, the validation terms), and DIR/losses.png drawn from it (train and
// validation totals against the step on a log scale).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "train/losses.h"

namespace mofa {

struct LossRow {
  int64_t step = 0, samples = 0;
  double wall_s = 0.0, lr = 0.0;
  LossValues train, val;
  bool has_val = false;  // no validation clips: the val columns are empty
};

std::string loss_csv_header();
std::string loss_csv_line(const LossRow& row);
// False for a line that is not one of ours (the header, say).
bool parse_loss_csv_line(const std::string& line, LossRow* row);

class LossLog {
 public:
  // Starts `path` afresh, or (keep_until >= 0, a resumed run) keeps the
  // rows up to that step and drops any the killed run wrote after its last
  // checkpoint, so the history has no duplicates.
  bool open(const std::string& path, int64_t keep_until, std::string* error);
  bool append(const LossRow& row, std::string* error);
  const std::vector<LossRow>& rows() const { return rows_; }

 private:
  bool rewrite(std::string* error);
  std::string path_;
  std::vector<LossRow> rows_;
};

// Renders the train and val totals of `rows` to a PNG.
bool write_loss_plot(const std::string& path, const std::vector<LossRow>& rows, std::string* error);

}  // namespace mofa
