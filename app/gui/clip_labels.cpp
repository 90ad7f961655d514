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

// Lower-case words joined by single hyphens: "walk", "walk-turn-left", "not-confident".
bool hyphenated(const std::string& s) {
    return all_of(s, is_word) && s.front() != '-' && s.back() != '-' && s.find("--") == std::string::npos;
}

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
        !hyphenated(parts[1]) || !hyphenated(parts[2]) ||
        !all_of(parts[3], std::isdigit))
        return out;
    out.content = parts[1];
    out.style = parts[2];
    return out;
}

}  // namespace fs::gui
