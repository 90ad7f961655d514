// Helpers shared by the flow tests: random tensors and random coupling heads (a fresh
// model's heads are zero, so every coupling would be the identity).
#pragma once

#include "core/flow/basic_flow_model.h"

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace fs::flow::test {

template <class T>
std::vector<T> randn(std::mt19937_64& g, size_t n, double s = 1) {
    std::normal_distribution<double> d(0, s);
    std::vector<T> v(n);
    for (auto& x : v) x = T(d(g));
    return v;
}

// Head weights ~ N(0, s^2), then parameters_changed().
template <class T>
void randomize_heads(BasicFlowModel<T>& m, uint64_t seed, double s = 0.05) {
    std::mt19937_64 g(seed);
    std::normal_distribution<double> d(0, s);
    for (auto* p : m.parameters())
        if (p->name.find("head.") != std::string::npos)
            for (auto& v : p->value) v = T(d(g));
    m.parameters_changed();
}

}  // namespace fs::flow::test
