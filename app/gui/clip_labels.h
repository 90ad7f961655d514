// Style and content labels of a clip, from its file name where it follows the Bandai
// Namco dataset's pattern "dataset-<N>_<content>_<style>_<take>.bvh": content and style
// are lower-case words joined by hyphens ("walk-turn-left", "not-confident"), take is digits. Other names give
// empty labels: the Library shows them unlabelled and the map colours them grey.
#pragma once

#include <string>

namespace fs::gui {

struct ClipLabels {
    std::string style;     // "elderly", or empty
    std::string content;   // "walk-turn-left", or empty
    bool labelled() const { return !style.empty(); }
};

// `file_name`: a bare name or a path; the folder and a ".bvh" extension (any case) are ignored.
ClipLabels parse_clip_labels(const std::string& file_name);

}  // namespace fs::gui
