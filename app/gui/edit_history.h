// EditHistory: undo and redo over Choices snapshots (Ctrl+Z / Ctrl+Y, Edit menu, the
// script's undo / redo). Snapshots, not commands: a Choices is small, and restoring one
// is the same code path as making the choice. A continuous edit (dragging the map cursor
// or a slider) commits once, on release, so one undo takes back the whole drag.
#pragma once

#include "app/gui/choices.h"

#include <cstddef>
#include <vector>

namespace fs::gui {

class EditHistory {
public:
    explicit EditHistory(Choices initial = {}, size_t max_entries = 256);

    // Starts over at `c` (no undo past it): the start-up choices.
    void reset(const Choices& c);
    // Records `c` as the newest state when it differs from the current one; drops the redo
    // branch. Returns whether an entry was added. The oldest entries go beyond max_entries.
    bool commit(const Choices& c);
    bool can_undo() const { return pos_ > 0; }
    bool can_redo() const { return pos_ + 1 < states_.size(); }
    // Step back / forward; the state to restore. Unchanged (the current one) at either end.
    const Choices& undo();
    const Choices& redo();
    const Choices& current() const { return states_[pos_]; }
    size_t size() const { return states_.size(); }

private:
    std::vector<Choices> states_;
    size_t pos_ = 0;
    size_t max_;
};

}  // namespace fs::gui
