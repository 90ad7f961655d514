// Command line of the editor:
//   flowstyle [--style FILE.bvh] [--content FILE.bvh] [--screenshot OUT.png] [--frames N]
//             [--size WxH] [--dump-state OUT.json] [--samples N] [--model M.fsm | --no-model]
//             [--zero-init] [--export OUT.bvh] [--compare] [--mapping MAP.json]
//             [--train-folder DIR --train-out M.fsm [--train-minutes M] [--train-steps N]]
//             [--script FILE] [--stats] [--check-panel-cache]
// The options are declared once on CLI11 (options.cpp): --help and each usage error come
// from there, in the wording flowstyle-cli uses. --screenshot runs N frames (default 30)
// once every requested clip has finished loading, saves the whole window to OUT.png and
// exits 0. --dump-state writes the UI state (clips, errors, timeline, synthesis) as JSON on
// exit, for tests. --model loads that model instead of the shipped one (assets/models);
// --export writes the synthesized result when it is ready (a screenshot run waits for
// synthesis). --compare starts with the Compare view on (content ghosted on the result, foot
// contacts marked). --mapping reads the content clip with a JSON joint mapping (as
// flowstyle-cli's --mapping). --train-folder starts training a new model on the Model tab (a
// screenshot run waits for it to finish). --script runs the commands of FILE (script.h) and
// exits with the script's status; --stats prints timing as one JSON line at exit (stats.h).
// --check-panel-cache compares every frame's window with a full redraw (panel_cache.h) and
// adds the counts to --stats, for tests.
#pragma once

#include "core/common/error.h"
#include "core/style/style_adaptation.h"

#include <string>
#include <vector>

namespace fs::gui {

struct Options {
    std::string style_path;
    std::string content_path;
    std::string screenshot_path;
    std::string dump_state_path;
    std::string model_path;
    std::string export_path;
    std::string mapping_path;
    std::string train_folder;
    std::string train_out;
    double train_minutes = 5;
    long long train_steps = 0;   // 0 = the minutes alone
    std::string script_path;
    bool stats = false;
    bool check_panel_cache = false;
    bool zero_init = false;
    int adapt_steps = style::kRecommendedAdaptSteps;   // --adapt-steps N (Choices::adapt_steps)
    bool no_model = false;
    bool compare = false;
    bool size_given = false;     // --size was given (else the saved window size is used)
    int frames = 30;
    int width = 1600;
    int height = 900;
    int samples = 0;             // 0 = chosen by the renderer (viewport.h, ViewSettings)
    std::string help;            // --help given: the text to print (from the parser's declarations)
};

Result<Options> parse_options(const std::vector<std::string>& args);

}  // namespace fs::gui
