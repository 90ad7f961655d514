#include "core/train/csv_log.h"

#include "core/common/atomic_file.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace fs::train {

static std::string num(double v, const char* fmt) {
    if (!std::isfinite(v)) return "";
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

std::string format_row(const CsvRow& r) {
    return std::to_string(r.step) + "," + num(r.epoch, "%.4f") + "," + num(r.elapsed_s, "%.2f") + "," +
           num(r.train_nll_per_dim, "%.6f") + "," + num(r.test_nll_per_dim, "%.6f") + "," + num(r.lr, "%.6g") + "," +
           num(r.grad_norm, "%.6g") + "," + num(r.samples_per_s, "%.1f");
}

Status CsvLog::load_existing(int64_t max_step) {
    lines_.clear();
    if (path_.empty() || !std::filesystem::exists(path_)) return ok_status();
    auto text = read_file(path_);
    if (!text) return text.error();
    std::istringstream in(*text);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (n == 1) {
            if (line != kHeader) return Error{path_, 1, 0, "not a flowstyle training log (unexpected header)"};
            continue;
        }
        if (line.empty()) continue;
        char* end = nullptr;
        long long step = std::strtoll(line.c_str(), &end, 10);
        if (end == line.c_str() || *end != ',') return Error{path_, n, 1, "expected a step number"};
        if (step <= max_step) lines_.push_back(line);
    }
    return ok_status();
}

Status CsvLog::append(const CsvRow& row) {
    if (path_.empty()) return ok_status();
    lines_.push_back(format_row(row));
    std::string all = std::string(kHeader) + "\n";
    for (const auto& l : lines_) all += l + "\n";
    return write_file_atomic(path_, all);
}

}  // namespace fs::train
