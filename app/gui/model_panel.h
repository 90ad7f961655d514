// The Model tab of the left panel: the loaded model (configuration, parameters, training
// data and body, as `flowstyle-cli info` reads them from the model file), loading another
// one (path field, file dialog, recent models), and training a new one on a folder in the
// background (training_job.h): progress bar, live held-out NLL curve, cancel that keeps a
// resumable checkpoint, then "Use it".
#pragma once

#include "app/gui/file_dialog.h"
#include "app/gui/training_job.h"
#include "core/common/feature_layout.h"
#include "core/flow/model_file.h"

#include <array>
#include <optional>
#include <string>

namespace fs::gui {

struct AppState;

struct ModelPanel {
    FileDialog model_dialog, folder_dialog, out_dialog;
    TrainingJob training;
    std::array<char, 1024> train_folder{}, train_out{};
    int config = 0;             // index into the configurations offered (compact, baseline, wen2021)
    int context = kDefaultContextFrames;   // frames of context tau of a new model (a resumed one keeps its own)
    float minutes = 5.0f;       // training-step budget
    float eval_every = 0.25f;   // epochs between held-out evaluations
    long long max_steps = 0;    // > 0: a step budget as well (the command line's --train-steps)
    bool resume = false;
    std::string train_status;   // the last run's outcome or error
    bool train_ok = false;
    std::optional<TrainingOutcome> outcome;   // the last finished (or cancelled) run
    bool select_tab = false;    // bring the Model tab to the front next frame
    size_t shown_points = 0;    // curve points drawn last frame: a new curve or outcome scrolls to it
    bool scroll_to_end = false;
};

void draw_model_tab(AppState& app);
// The model file's own record: configuration, parameters, training (steps, time, held-out
// NLL, the data it was trained on) and the body clips are brought to.
void draw_model_table(const flow::LoadedModel& m, const std::string& path);
// Once per frame, whatever tab is shown: picks up a finished training run.
void poll_training(AppState& app);
// Starts training with the panel's fields.
void start_training(AppState& app);
// Fills the fields, shows the Model tab and starts (--train-folder); steps 0 = minutes only.
void start_training(AppState& app, const std::string& folder, const std::string& out, double minutes, long long steps);

}  // namespace fs::gui
