#include "core/motion/skeleton.h"

namespace fs {

const char* channel_name(ChannelType c) {
    switch (c) {
        case ChannelType::Xposition: return "Xposition";
        case ChannelType::Yposition: return "Yposition";
        case ChannelType::Zposition: return "Zposition";
        case ChannelType::Xrotation: return "Xrotation";
        case ChannelType::Yrotation: return "Yrotation";
        case ChannelType::Zrotation: return "Zrotation";
    }
    return "?";
}

int Skeleton::find(const std::string& name) const {
    for (size_t i = 0; i < joints.size(); ++i)
        if (joints[i].name == name) return static_cast<int>(i);
    return -1;
}

std::vector<int> Skeleton::children(int joint) const {
    std::vector<int> out;
    for (size_t i = 0; i < joints.size(); ++i)
        if (joints[i].parent == joint) out.push_back(static_cast<int>(i));
    return out;
}

int Skeleton::num_joints_without_end_sites() const {
    int n = 0;
    for (const auto& j : joints) n += j.is_end_site ? 0 : 1;
    return n;
}

}  // namespace fs
