#include "app/cli/inputs.h"

#include "core/common/npy.h"
#include "core/features/dataset.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace fs::cli {

void print_warnings(const std::vector<std::string>& warnings) {
    for (const std::string& w : warnings) std::fprintf(stderr, "flowstyle-cli: warning: %s\n", w.c_str());
}

Result<CanonicalMotion> load_clip(const std::string& path, Clip* keep) {
    Clip read;
    auto motion = load_canonical(path, &read);
    print_warnings(read.warnings);
    if (keep) *keep = std::move(read);
    return motion;
}

Result<Codes> read_codes(const std::string& path, int min_rows) {
    auto a = read_npy(path);
    if (!a) return a.error();
    if (a->type != NpyType::F32 && a->type != NpyType::F64)
        return file_error(path, "codes must be float32 (or float64), this file holds integers");
    if (a->shape.size() != 2) {
        std::string s = "(";
        for (size_t i = 0; i < a->shape.size(); ++i) s += (i ? ", " : "") + std::to_string(a->shape[i]);
        if (a->shape.size() == 1) s += ",";
        return file_error(path, "codes must be a 2-D array (codes, dim), this one has shape " + s + ")");
    }
    if (a->shape[0] < min_rows)
        return file_error(path, "needs at least " + std::to_string(min_rows) + " codes (rows), has " + std::to_string(a->shape[0]));
    if (a->shape[1] < 1) return file_error(path, "codes have no columns");
    if (a->shape[0] > (1 << 24) || a->shape[1] > (1 << 16)) return file_error(path, "codes array is too large");
    Codes c;
    c.rows = static_cast<int>(a->shape[0]);
    c.dim = static_cast<int>(a->shape[1]);
    c.values = a->to_f32();
    for (size_t i = 0; i < c.values.size(); ++i)
        if (!std::isfinite(c.values[i]))
            return file_error(path, "code " + std::to_string(i / static_cast<size_t>(c.dim)) + " holds a non-finite value in column " +
                                        std::to_string(i % static_cast<size_t>(c.dim)));
    return c;
}

}  // namespace fs::cli
