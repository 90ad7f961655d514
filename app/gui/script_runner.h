// ScriptRunner: runs a parsed script (script.h) against the editor, through the same
// AppState calls as the mouse and keyboard, a few commands per frame so the UI keeps
// drawing. Commands that depend on background work wait for it (frames keep running):
//   load      until the library has read and embedded the clip (a file the reader refuses
//             is reported, shown in the error modal, and the script carries on: that is
//             the app's answer to a bad file, not a failed command)
//   style / content   until the clip is loaded; a refused clip fails the command
//   map / slider      until the library's map and PCA are fitted
//   wait / export     until every load and the synthesis are done (export then writes)
//   frame / screenshot   one frame (the screenshot is taken after it is drawn)
// Each command prints one line on stdout, "FILE:LINE: COMMAND: ok ...". The first failure
// prints "FILE:LINE: COMMAND: REASON" on stderr and ends the app with exit code 1. A
// command waits at most `timeout_s` (then it fails). The end of the script quits.
#pragma once

#include "app/gui/app_state.h"
#include "app/gui/script.h"

#include <chrono>
#include <string>
#include <vector>

namespace fs::gui {

class ScriptRunner {
public:
    ScriptRunner(std::string file, std::vector<ScriptCommand> commands, double timeout_s = 300.0);

    // Once per frame, after the loads and synthesis were polled.
    void step(AppState& app);
    bool finished() const { return finished_; }
    int exit_code() const { return exit_code_; }

    // The screenshot command asks the frame loop for a capture of the window at this
    // path; the loop takes it after drawing and reports with capture_done().
    const std::string& capture_request() const { return capture_; }
    void capture_done(const Status& st, int width, int height);

private:
    bool ready(const AppState& app, const ScriptCommand& c);   // its wait is over
    void run(AppState& app, const ScriptCommand& c);
    void ok(const ScriptCommand& c, const std::string& what);
    void fail(AppState& app, const ScriptCommand& c, const std::string& why);

    std::string file_;
    std::vector<ScriptCommand> commands_;
    double timeout_s_;
    size_t next_ = 0;
    bool started_ = false;                       // the current command's wait began
    std::chrono::steady_clock::time_point since_;
    bool issued_ = false;                        // the current command acted, waits for its outcome
    int frames_waited_ = 0;
    std::string capture_;
    bool finished_ = false;
    int exit_code_ = 0;
};

}  // namespace fs::gui
