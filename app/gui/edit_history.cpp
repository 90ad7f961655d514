#include "app/gui/edit_history.h"

#include <algorithm>

namespace fs::gui {

EditHistory::EditHistory(Choices initial, size_t max_entries) : states_{std::move(initial)}, max_(std::max<size_t>(max_entries, 2)) {}

void EditHistory::reset(const Choices& c) {
    states_.assign(1, c);
    pos_ = 0;
}

bool EditHistory::commit(const Choices& c) {
    if (c == states_[pos_]) return false;
    states_.resize(pos_ + 1);
    states_.push_back(c);
    if (states_.size() > max_) states_.erase(states_.begin(), states_.begin() + static_cast<ptrdiff_t>(states_.size() - max_));
    pos_ = states_.size() - 1;
    return true;
}

const Choices& EditHistory::undo() {
    if (pos_ > 0) --pos_;
    return states_[pos_];
}

const Choices& EditHistory::redo() {
    if (pos_ + 1 < states_.size()) ++pos_;
    return states_[pos_];
}

}  // namespace fs::gui
