#include "render/skeleton_renderer.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace fs::render {

namespace {

// The bones' shading and the joints' share one lighting (a hemisphere ambient, a key
// light, a specular and a cool rim), given the world normal n and the direction v to the eye.
constexpr const char* kLighting = R"(
uniform vec3 u_light_dir;
uniform float u_alpha;
vec4 shade(vec3 n, vec3 v, vec3 color) {
    vec3 l = normalize(u_light_dir);
    float diffuse = max(dot(n, l), 0.0);
    vec3 hemi = mix(vec3(0.20, 0.19, 0.18), vec3(0.52, 0.56, 0.64), 0.5 + 0.5 * n.y);
    vec3 h = normalize(l + v);
    float spec = pow(max(dot(n, h), 0.0), 40.0) * 0.30;
    float rim = pow(1.0 - max(dot(n, v), 0.0), 3.0) * 0.22;
    vec3 c = color * (0.55 * hemi + 0.70 * diffuse) + vec3(spec) + rim * vec3(0.55, 0.65, 0.85);
    return vec4(c, u_alpha);
}
const vec3 kShadowColor = vec3(0.02, 0.02, 0.03);
)";

// Bones: the unit cylinder per instance, and its planar shadow.
constexpr const char* kBoneVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
// Per instance: model matrix, normal matrix columns, colour.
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

constexpr const char* kBoneFragment = R"(
in vec3 v_world;
in vec3 v_normal;
flat in vec3 v_color;
uniform int u_shadow;
uniform vec3 u_eye;
out vec4 o_color;
void main() {
    if (u_shadow != 0) {
        o_color = vec4(kShadowColor, u_alpha);
        return;
    }
    o_color = shade(normalize(v_normal), normalize(u_eye - v_world), v_color);
}
)";

// Joints: sphere impostors, a square per instance that the fragment shader turns into the
// exact sphere (ray intersection, normal and depth). Why: a CPU rasteriser pays per
// triangle, and tessellated joint spheres were 6 of every 7 triangles of a skeleton.
// In the shadow pass the square is laid on the floor around the sphere's shadow, an
// ellipse: semi-axis r across the light's horizontal direction, r sqrt(1 + |l.xz|^2 / l.y^2)
// along it (the sphere's projection along l onto y = 0, as the bones' shadow projects).
constexpr const char* kJointVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;   // square corner: x, y in {-1, 1}
layout(location = 2) in mat4 a_model;      // scale = the radius, translation = the centre
layout(location = 9) in vec4 a_color;
uniform mat4 u_view_proj, u_view, u_proj;
uniform int u_shadow;
uniform vec3 u_light_dir;
out vec3 v_ray;           // view space: the square's point, so a ray from the eye at 0
out vec2 v_corner;        // the square's own coordinates, in [-1, 1]^2
flat out vec3 v_centre;   // view space, metres
flat out float v_radius;
flat out vec3 v_color;
void main() {
    vec3 c = a_model[3].xyz;
    float r = a_model[0][0];
    v_corner = a_position.xy;
    v_radius = r;
    v_color = a_color.rgb;
    if (u_shadow != 0) {
        vec3 l = normalize(u_light_dir);
        float ly = max(l.y, 0.05);
        vec2 h = dot(l.xz, l.xz) > 1e-8 ? normalize(l.xz) : vec2(1.0, 0.0);
        vec2 g = c.xz - l.xz * (max(c.y, 0.0) / ly);
        float along = r * sqrt(1.0 + dot(l.xz, l.xz) / (ly * ly));
        vec2 q = g + h * (a_position.x * along) + vec2(-h.y, h.x) * (a_position.y * r);
        v_ray = vec3(0.0);
        v_centre = vec3(0.0);
        gl_Position = u_view_proj * vec4(q.x, 0.002, q.y, 1.0);
        return;
    }
    vec3 cv = (u_view * vec4(c, 1.0)).xyz;
    float d = max(length(cv), 1e-6);
    vec3 f = cv / d;   // from the eye towards the centre
    vec3 right = normalize(cross(f, abs(f.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0)));
    vec3 up = cross(right, f);
    // A square facing the eye at the sphere's near side covers its outline: the outline's
    // cone is (d - r) r / sqrt(d^2 - r^2) < r wide there.
    vec3 p = f * max(d - r, 0.0) + (a_position.x * right + a_position.y * up) * r;
    v_ray = p;
    v_centre = cv;
    gl_Position = u_proj * vec4(p, 1.0);
}
)";

constexpr const char* kJointFragment = R"(
in vec3 v_ray;
in vec2 v_corner;
flat in vec3 v_centre;
flat in float v_radius;
flat in vec3 v_color;
uniform int u_shadow;
uniform mat4 u_proj;
uniform mat3 u_view_to_world;
out vec4 o_color;
void main() {
    if (u_shadow != 0) {
        if (dot(v_corner, v_corner) > 1.0) discard;
        o_color = vec4(kShadowColor, u_alpha);
        return;
    }
    vec3 d = normalize(v_ray);
    float b = dot(d, v_centre);
    vec3 m = v_centre - b * d;   // the ray's closest approach to the centre
    float disc = v_radius * v_radius - dot(m, m);
    if (disc < 0.0) discard;
    vec3 hit = d * (b - sqrt(disc));
    vec4 clip = u_proj * vec4(hit, 1.0);
    gl_FragDepth = 0.5 + 0.5 * clip.z / clip.w;   // glDepthRange(0, 1)
    o_color = shade(u_view_to_world * ((hit - v_centre) / v_radius), -(u_view_to_world * d), v_color);
}
)";

// A fragment shader: the version line, the shared lighting, then its own body.
std::string fragment_source(const char* body) { return std::string("#version 330 core\n") + kLighting + body; }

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
    auto bones = ShaderProgram::build("skeleton bone shader", kBoneVertex, fragment_source(kBoneFragment));
    if (!bones) return bones.error();
    auto joints = ShaderProgram::build("skeleton joint shader", kJointVertex, fragment_source(kJointFragment));
    if (!joints) return joints.error();
    SkeletonRenderer r;
    r.bone_program_ = std::move(bones).value();
    r.joint_program_ = std::move(joints).value();
    // Few triangles: a CPU rasteriser pays for each.
    r.cylinder_.upload(make_cylinder(12));
    r.quad_.upload(make_quad());
    for (Mesh* m : {&r.cylinder_, &r.quad_}) m->enable_instances(kInstanceFloats / 4);
    return r;
}

void SkeletonRenderer::build_instances(const SkeletonPose& pose, const SkeletonStyle& style) const {
    bones_.clear();
    joints_.clear();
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
            push(joints_, m, glm::mat3(1.0f), color);
        }
    }
    // Once for both passes.
    cylinder_.upload_instances(bones_.data(), count(bones_));
    quad_.upload_instances(joints_.data(), count(joints_));
}

void SkeletonRenderer::draw_pass(Pass pass, float alpha) const {
    const int shadow = pass == Pass::Shadow ? 1 : 0;
    bone_program_.use();
    bone_program_.set("u_shadow", shadow);
    bone_program_.set("u_alpha", alpha);
    cylinder_.draw_instanced(count(bones_));
    // The impostor squares face the eye, or lie on the floor: no culling.
    GLboolean cull = glIsEnabled(GL_CULL_FACE);
    glDisable(GL_CULL_FACE);
    joint_program_.use();
    joint_program_.set("u_shadow", shadow);
    joint_program_.set("u_alpha", alpha);
    quad_.draw_instanced(count(joints_));
    if (cull) glEnable(GL_CULL_FACE);
}

void SkeletonRenderer::draw(const SkeletonPose& pose, const CameraMatrices& camera, const SkeletonStyle& style) const {
    build_instances(pose, style);
    const glm::mat4 view_proj = camera.projection * camera.view;
    for (const ShaderProgram* p : {&bone_program_, &joint_program_}) {
        p->use();
        p->set("u_view_proj", view_proj);
        p->set("u_light_dir", style.light_dir);
    }
    bone_program_.use();
    bone_program_.set("u_eye", camera.eye);
    joint_program_.use();
    joint_program_.set("u_view", camera.view);
    joint_program_.set("u_proj", camera.projection);
    // The view is a rigid motion: its rotation's inverse is its transpose.
    joint_program_.set("u_view_to_world", glm::transpose(glm::mat3(camera.view)));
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
        draw_pass(Pass::Shadow, style.shadow_alpha * style.opacity);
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
    draw_pass(Pass::Lit, style.opacity);

    glDepthMask(GL_TRUE);
    glDisable(GL_CULL_FACE);
    glDisable(GL_DEPTH_TEST);
    glUseProgram(0);
}

}  // namespace fs::render
