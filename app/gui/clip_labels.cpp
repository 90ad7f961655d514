#include "app/gui/clip_labels.h"

#include <algorithm>
#include <cctype>
#include <vector>

namespace fs::gui {

namespace {

bool all_of(const std::string& s, int (*pred)(int)) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [pred](char c) { return pred(static_cast<unsigned char>(c)) != 0; });
}

int is_word(int c) { return std::islower(c) || c == '-'; }

}  // namespace

ClipLabels parse_clip_labels(const std::string& file_name) {
    std::string stem = file_name.substr(file_name.find_last_of("/\\") == std::string::npos ? 0 : file_name.find_last_of("/\\") + 1);
    if (stem.size() > 4) {
        std::string ext = stem.substr(stem.size() - 4);
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (ext == ".bvh") stem.resize(stem.size() - 4);
    }
    std::vector<std::string> parts;
    for (size_t start = 0;;) {
        const size_t us = stem.find('_', start);
        parts.push_back(stem.substr(start, us == std::string::npos ? std::string::npos : us - start));
        if (us == std::string::npos) break;
        start = us + 1;
    }
    ClipLabels out;
    if (parts.size() != 4 || parts[0].rfind("dataset-", 0) != 0 || !all_of(parts[0].substr(8), std::isdigit) ||
        !all_of(parts[1], is_word) || parts[1].front() == '-' || parts[1].back() == '-' || !all_of(parts[2], std::islower) ||
        !all_of(parts[3], std::isdigit))
        return out;
    out.content = parts[1];
    out.style = parts[2];
    return out;
}

}  // namespace fs::gui
