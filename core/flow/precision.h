// The arithmetic of the flow's matrix products, a setting of the process (the CLI's
// --precision), never part of a model or stored in model files.
//
// fp32: the default, what the golden tests pin. bf16 (AVX512_BF16 CPUs only, isa.h:
// bf16_available()): the products' inputs rounded to bfloat16 (nearest even), float32
// accumulation; everything outside the products stays float32. Synthesis takes one
// (synthesis_options.h, FlowModel::set_synthesis), and so do the batched products of
// training and encoding (FlowModel::set_batched_precision).
#pragma once

#include <optional>
#include <string>

namespace fs::flow {

enum class Precision { fp32, bf16 };

// "fp32" | "bf16"; parse_precision gives nullopt for anything else.
const char* precision_name(Precision p);
std::optional<Precision> parse_precision(const std::string& s);

}  // namespace fs::flow
