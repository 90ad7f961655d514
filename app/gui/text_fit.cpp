#include "app/gui/text_fit.h"

#include <vector>

namespace fs::gui {

std::string fit_to_width(const std::string& text, float width, const std::function<float(const std::string&)>& measure) {
    if (measure(text) <= width) return text;
    std::vector<size_t> starts;   // byte offset of each code point, then the end
    for (size_t i = 0; i < text.size(); ++i)
        if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) starts.push_back(i);
    const size_t n = starts.size();
    starts.push_back(text.size());
    auto cut = [&](size_t kept) { return text.substr(0, starts[(kept + 1) / 2]) + "..." + text.substr(starts[n - kept / 2]); };
    // A cut's width grows with what it keeps, so the most that fits is found by bisection:
    // the library list cuts every visible cell on every frame. cut(lo) fits, cut(hi) not.
    size_t lo = 0, hi = n;
    if (measure(cut(0)) > width) return "...";
    while (hi - lo > 1) {
        const size_t mid = lo + (hi - lo) / 2;
        (measure(cut(mid)) <= width ? lo : hi) = mid;
    }
    return cut(lo);
}

}  // namespace fs::gui
