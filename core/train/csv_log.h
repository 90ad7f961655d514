// The training curve as CSV:
//   step,epoch,elapsed_s,train_nll_per_dim,test_nll_per_dim,lr,grad_norm,samples_per_s
// One row every few seconds and at every held-out evaluation (test_nll_per_dim empty when
// not measured at that row). The whole file is rewritten atomically on each row, so a
// reader (or a crash) never sees a torn line; on --resume rows after the checkpoint's
// step are dropped, so the curve stays the curve of one run.
#pragma once

#include "core/common/error.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace fs::train {

struct CsvRow {
    int64_t step = 0;
    double epoch = 0;
    double elapsed_s = 0;
    double train_nll_per_dim = std::numeric_limits<double>::quiet_NaN();
    double test_nll_per_dim = std::numeric_limits<double>::quiet_NaN();
    double lr = 0;
    double grad_norm = std::numeric_limits<double>::quiet_NaN();
    double samples_per_s = std::numeric_limits<double>::quiet_NaN();
};

class CsvLog {
public:
    static constexpr const char* kHeader =
        "step,epoch,elapsed_s,train_nll_per_dim,test_nll_per_dim,lr,grad_norm,samples_per_s";

    CsvLog() = default;
    explicit CsvLog(std::string path) : path_(std::move(path)) {}

    // Keeps the rows of an existing file with step <= max_step (resume); a missing file
    // is fine, a file with another header is an error.
    Status load_existing(int64_t max_step);
    Status append(const CsvRow& row);
    const std::vector<std::string>& lines() const { return lines_; }
    bool enabled() const { return !path_.empty(); }

private:
    std::string path_;
    std::vector<std::string> lines_;   // without the header
};

std::string format_row(const CsvRow& row);

}  // namespace fs::train
