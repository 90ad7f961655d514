// SkeletonRenderer: draws one posed skeleton from world joint positions as shaded capsules
// (a cylinder per bone, a sphere impostor per joint) with a planar shadow on the floor y = 0.
//
// Input frame: metres, Y up, the internal frame of core/rig (to_canonical output or FK
// scaled by UnitsAxes). The renderer knows nothing about rigs: joint i's bone runs from
// parents[i] to i and takes joint i's colour; parents[i] = -1 draws no bone, a joint
// radius of 0 draws no sphere (how the app hides a floor-level root or End Sites).
// Expects the bound framebuffer to have depth and stencil (RenderTarget has both); the
// stencil keeps overlapping shadow parts from darkening twice, so clear it per frame.
#pragma once

#include "core/common/error.h"
#include "render/mesh.h"
#include "render/orbit_camera.h"
#include "render/shader_program.h"

#include <glm/glm.hpp>

#include <span>
#include <vector>

namespace fs::render {

struct SkeletonPose {
    std::span<const glm::vec3> positions;     // one per joint, metres, Y up
    std::span<const int> parents;             // same length; parent index < joint index, or -1
    std::span<const glm::vec3> colors;        // same length, RGB in [0, 1], display space
    std::span<const float> joint_radii;       // empty: every joint uses SkeletonStyle::joint_radius
};

struct SkeletonStyle {
    float bone_radius = 0.022f;               // metres; shrunk on short bones (fingers)
    float joint_radius = 0.032f;              // metres
    bool shadow = true;
    float shadow_alpha = 0.42f;
    glm::vec3 light_dir{0.30f, 1.0f, 0.22f};  // towards the key light; also casts the shadow
    float opacity = 1.0f;                     // < 1 draws a ghost (blended, no depth write)
};

class SkeletonRenderer {
public:
    static Result<SkeletonRenderer> create();

    // Joints with a non-finite position are skipped, with their bones.
    void draw(const SkeletonPose& pose, const CameraMatrices& camera, const SkeletonStyle& style = {}) const;

private:
    enum class Pass { Shadow, Lit };
    // Per instance: model matrix (4 vec4), normal matrix columns (3 vec4), colour (1 vec4).
    static constexpr int kInstanceFloats = 32;
    // One instance per bone and per joint sphere into bones_ and joints_, uploaded to their
    // meshes.
    void build_instances(const SkeletonPose& pose, const SkeletonStyle& style) const;
    static int count(const std::vector<float>& instances) { return static_cast<int>(instances.size() / kInstanceFloats); }
    // Two draw calls: all bones, all joints (a CPU rasteriser pays per call); alpha is the
    // pass's opacity.
    void draw_pass(Pass pass, float alpha) const;

    ShaderProgram bone_program_, joint_program_;
    Mesh cylinder_;
    Mesh quad_;                                    // the joints' impostor square
    mutable std::vector<float> bones_, joints_;   // scratch, kInstanceFloats per instance
};

}  // namespace fs::render
