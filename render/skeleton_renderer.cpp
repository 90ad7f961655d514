#include "render/skeleton_renderer.h"

#include <algorithm>
#include <cmath>

namespace fs::render {

namespace {

constexpr const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
// Per instance (one bone or one joint): model matrix, normal matrix columns, colour.
layout(location = 2) in mat4 a_model;
layout(location = 6) in vec4 a_normal0;
layout(location = 7) in vec4 a_normal1;
layout(location = 8) in vec4 a_normal2;
layout(location = 9) in vec4 a_color;
uniform mat4 u_view_proj;
uniform int u_shadow;
uniform vec3 u_light_dir;
out vec3 v_world;
out vec3 v_normal;
flat out vec3 v_color;
void main() {
    vec4 world = a_model * vec4(a_position, 1.0);
    if (u_shadow != 0) {
        // Project along the light onto the floor, lifted a hair to win against the grid.
        vec3 l = normalize(u_light_dir);
        world.xyz -= l * (max(world.y, 0.0) / max(l.y, 0.05));
        world.y = 0.002;
    }
    v_world = world.xyz;
    v_normal = mat3(a_normal0.xyz, a_normal1.xyz, a_normal2.xyz) * a_normal;
    v_color = a_color.rgb;
    gl_Position = u_view_proj * world;
}
)";

constexpr const char* kFragment = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
flat in vec3 v_color;
uniform int u_shadow;
uniform float u_alpha;
uniform vec3 u_eye;
uniform vec3 u_light_dir;
out vec4 o_color;
void main() {
    if (u_shadow != 0) {
        o_color = vec4(0.02, 0.02, 0.03, u_alpha);
        return;
    }
    vec3 n = normalize(v_normal);
    vec3 l = normalize(u_light_dir);
    vec3 v = normalize(u_eye - v_world);
    float diffuse = max(dot(n, l), 0.0);
    vec3 hemi = mix(vec3(0.20, 0.19, 0.18), vec3(0.52, 0.56, 0.64), 0.5 + 0.5 * n.y);
    vec3 h = normalize(l + v);
    float spec = pow(max(dot(n, h), 0.0), 40.0) * 0.30;
    float rim = pow(1.0 - max(dot(n, v), 0.0), 3.0) * 0.22;
    vec3 c = v_color * (0.55 * hemi + 0.70 * diffuse) + vec3(spec) + rim * vec3(0.55, 0.65, 0.85);
    o_color = vec4(c, u_alpha);
}
)";

bool finite(const glm::vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// Maps the unit cylinder (radius 1, y in [0, 1]) onto the segment a -> b with radius r.
glm::mat4 bone_matrix(const glm::vec3& a, const glm::vec3& b, float r, float length) {
    const glm::vec3 y = (b - a) / length;
    const glm::vec3 helper = std::abs(y.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 x = glm::normalize(glm::cross(helper, y));
    const glm::vec3 z = glm::cross(x, y);
    glm::mat4 m(1.0f);
    m[0] = glm::vec4(x * r, 0.0f);
    m[1] = glm::vec4(y * length, 0.0f);
    m[2] = glm::vec4(z * r, 0.0f);
    m[3] = glm::vec4(a, 1.0f);
    return m;
}

}  // namespace

Result<SkeletonRenderer> SkeletonRenderer::create() {
    auto program = ShaderProgram::build("skeleton shader", kVertex, kFragment);
    if (!program) return program.error();
    SkeletonRenderer r;
    r.program_ = std::move(program).value();
    // Few triangles: a CPU rasteriser pays for each (a 12 px joint needs no more), and the
    // head-sized joints get the fine sphere, where its outline shows.
    r.sphere_.upload(make_sphere(6, 10));
    r.big_sphere_.upload(make_sphere(12, 20));
    r.cylinder_.upload(make_cylinder(12));
    for (Mesh* m : {&r.sphere_, &r.big_sphere_, &r.cylinder_}) m->enable_instances(kInstanceFloats / 4);
    return r;
}

void SkeletonRenderer::build_instances(const SkeletonPose& pose, const SkeletonStyle& style) const {
    bones_.clear();
    joints_.clear();
    big_joints_.clear();
    auto push = [](std::vector<float>& out, const glm::mat4& m, const glm::mat3& nm, const glm::vec3& color) {
        for (int c = 0; c < 4; ++c) out.insert(out.end(), {m[c][0], m[c][1], m[c][2], m[c][3]});
        for (int c = 0; c < 3; ++c) out.insert(out.end(), {nm[c][0], nm[c][1], nm[c][2], 0.0f});
        out.insert(out.end(), {color.r, color.g, color.b, 1.0f});
    };
    const size_t n = std::min({pose.positions.size(), pose.parents.size(), pose.colors.size()});
    for (size_t i = 0; i < n; ++i) {
        const glm::vec3& p = pose.positions[i];
        if (!finite(p)) continue;
        const glm::vec3 color = pose.colors[i];
        const float jr = i < pose.joint_radii.size() ? pose.joint_radii[i] : style.joint_radius;

        const int parent = pose.parents[i];
        float bone_r = style.bone_radius;
        if (parent >= 0 && static_cast<size_t>(parent) < n && finite(pose.positions[static_cast<size_t>(parent)])) {
            const glm::vec3& a = pose.positions[static_cast<size_t>(parent)];
            const float length = glm::length(p - a);
            if (length > 1e-4f) {
                // Short bones (fingers, toes) get thinner so hands do not turn into blobs.
                bone_r = std::min(style.bone_radius, 0.28f * length);
                const glm::mat4 m = bone_matrix(a, p, bone_r, length);
                // The bone matrix is orthogonal up to per-axis scale: its inverse-transpose
                // is the same axes divided by the scales.
                glm::mat3 nm(m);
                nm[0] /= bone_r * bone_r;
                nm[1] /= length * length;
                nm[2] /= bone_r * bone_r;
                push(bones_, m, nm, color);
            }
        }
        if (jr > 0.0f) {
            const float r = std::max(jr, parent >= 0 ? bone_r * 1.15f : jr);
            glm::mat4 m(1.0f);
            m[0][0] = m[1][1] = m[2][2] = r;
            m[3] = glm::vec4(p, 1.0f);
            push(r >= kBigJointRadius ? big_joints_ : joints_, m, glm::mat3(1.0f), color);
        }
    }
    // Once for both passes.
    cylinder_.upload_instances(bones_.data(), count(bones_));
    sphere_.upload_instances(joints_.data(), count(joints_));
    big_sphere_.upload_instances(big_joints_.data(), count(big_joints_));
}

void SkeletonRenderer::draw_pass(Pass pass) const {
    program_.set("u_shadow", pass == Pass::Shadow ? 1 : 0);
    cylinder_.draw_instanced(count(bones_));
    sphere_.draw_instanced(count(joints_));
    big_sphere_.draw_instanced(count(big_joints_));
}

void SkeletonRenderer::draw(const SkeletonPose& pose, const CameraMatrices& camera, const SkeletonStyle& style) const {
    build_instances(pose, style);
    program_.use();
    program_.set("u_view_proj", camera.projection * camera.view);
    program_.set("u_eye", camera.eye);
    program_.set("u_light_dir", style.light_dir);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);

    if (style.shadow) {
        glDisable(GL_DEPTH_TEST);
        glDepthMask(GL_FALSE);
        glEnable(GL_BLEND);
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        glEnable(GL_STENCIL_TEST);
        glStencilFunc(GL_EQUAL, 0, 0xFF);
        glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
        // Flattened geometry folds over itself: both windings must cast.
        glDisable(GL_CULL_FACE);
        program_.set("u_alpha", style.shadow_alpha * style.opacity);
        draw_pass(Pass::Shadow);
        glDisable(GL_STENCIL_TEST);
        glEnable(GL_CULL_FACE);
    }

    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    const bool ghost = style.opacity < 1.0f;
    glDepthMask(ghost ? GL_FALSE : GL_TRUE);
    if (ghost) {
        glEnable(GL_BLEND);
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    } else {
        glDisable(GL_BLEND);
    }
    program_.set("u_alpha", style.opacity);
    draw_pass(Pass::Lit);

    glDepthMask(GL_TRUE);
    glDisable(GL_CULL_FACE);
    glDisable(GL_DEPTH_TEST);
    glUseProgram(0);
}

}  // namespace fs::render
