// Skeleton: the joint hierarchy of one BVH file, exactly as the file describes it.
//
// Owns joint names, parents, rest offsets and channel layouts. Joints are stored in file
// order, so a parent always comes before its children (FK is one forward pass, no
// recursion). End Sites are kept as joints with is_end_site = true and no channels, so a
// file writes back as it was read.
//
// Units are the file's (centimetres for Bandai, whatever the exporter used elsewhere);
// axes are the file's. Normalising to metres / Y up happens in core/rig, not here.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace fs {

enum class ChannelType : uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

const char* channel_name(ChannelType c);   // "Xposition", ...
inline bool is_position(ChannelType c) { return c <= ChannelType::Zposition; }
inline int channel_axis(ChannelType c) { return static_cast<int>(c) % 3; }   // 0 = X, 1 = Y, 2 = Z

struct Joint {
    std::string name;                   // End Sites: "<parent name>_End" (BVH gives them no name)
    int parent = -1;                    // index into Skeleton::joints; -1 for a root
    Eigen::Vector3d offset{0, 0, 0};    // rest translation from the parent, file units, parent frame
    std::vector<ChannelType> channels;  // in file order; rotations compose in this order
    int first_channel = 0;              // column of channels[0] in a Motion frame
    bool is_end_site = false;
};

struct Skeleton {
    std::vector<Joint> joints;          // file order, parents first
    int num_channels = 0;               // sum of joints[i].channels.size()

    int find(const std::string& name) const;   // index or -1
    std::vector<int> children(int joint) const;
    int num_joints_without_end_sites() const;
};

}  // namespace fs
