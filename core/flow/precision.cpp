#include "core/flow/precision.h"

namespace fs::flow {

const char* precision_name(Precision p) { return p == Precision::bf16 ? "bf16" : "fp32"; }

std::optional<Precision> parse_precision(const std::string& s) {
    if (s == "fp32") return Precision::fp32;
    if (s == "bf16") return Precision::bf16;
    return std::nullopt;
}

}  // namespace fs::flow
