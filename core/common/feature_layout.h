// The canonical feature layout every room shares: what the features produce, the flow
// models and the style code reads. One definition of each width.
//   pose x_t: 21 joints' root-relative positions, 63 numbers (the flow's coupling splits
//             them into a' = the first 31 and a'' = the last 32);
//   control c_t: the root's forward, sideways and angular velocity, 3 numbers;
//   context: the frames of pose history each predicted frame is conditioned on (tau).
//            A model's own is FlowConfig::context (FlowModel::context()); these are the
//            value every named configuration starts from (the paper's) and its range.
#pragma once

namespace fs {

constexpr int kPoseDim = 63;
constexpr int kControlDim = 3;
constexpr int kDefaultContextFrames = 10;
constexpr int kMaxContextFrames = 120;   // 4 s at 30 fps

}  // namespace fs
