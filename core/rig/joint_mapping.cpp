// Automatic joint mapping: names say what a joint is, topology says which one to take.
//
// 1. Every joint name is split into lower-case tokens (namespace "mixamorig:" dropped,
//    separators and camelCase split: "LHipJoint" -> l hip joint), the side taken out
//    (l/r/left/right as a token or glued to a body word: "lfemur") and the rest matched
//    against a synonym table (thigh/upleg/upperleg, shin/calf/leg/knee, ...).
// 2. Hips is the deepest hips-like joint above both legs (so Bandai's floor-level
//    joint_Root is skipped); limbs are chains of named parts under it, each part searched
//    below the previous one, with weak names (a sided "hip", a "shoulder" with no upper
//    arm below) used only when no strong one exists, and an unnamed single child taken
//    when the chain just continues.
// 3. The spine is the path from Hips to Neck (or Head): Spine is its first joint clear of
//    the hips, Chest the joint the arms branch from (else the last one before the neck).
//    A rig whose head or neck has another name has them found by place: the head is the
//    top of the chain going on up from the arms' branch, the neck the lowest joint between
//    that branch and the head.
#include "core/rig/joint_mapping.h"

#include "core/common/atomic_file.h"
#include "core/motion/forward_kinematics.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <set>

namespace fs {

namespace {

enum class Part {
    None, End, Finger, Helper, Hips, RootLike, Spine, Neck, Head,
    Clavicle, Shoulder, UpperArm, ForeArm, Hand,
    HipLink, UpperLeg, LowerLeg, Foot, Toes,
};

enum Side { kNoSide = 0, kLeft = 1, kRight = 2 };

struct NameInfo {
    Part part = Part::None;
    Side side = kNoSide;
    bool mixamo = false;
};

// Lower-case tokens of a name: separators split, camelCase splits ("LThumb" -> l thumb,
// "Spine1" -> spine 1), a namespace before ':' or '|' is dropped.
std::vector<std::string> tokenize(const std::string& raw, bool& had_mixamo) {
    std::string name = raw;
    std::string lower_raw;
    for (char c : raw) lower_raw += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    had_mixamo = lower_raw.find("mixamorig") != std::string::npos;
    size_t cut = name.find_last_of(":|");
    if (cut != std::string::npos && cut + 1 < name.size()) name = name.substr(cut + 1);

    std::vector<std::string> tokens;
    std::string cur;
    auto flush = [&] {
        if (!cur.empty()) tokens.push_back(cur);
        cur.clear();
    };
    for (size_t i = 0; i < name.size(); ++i) {
        const auto c = static_cast<unsigned char>(name[i]);
        if (!std::isalnum(c)) { flush(); continue; }
        if (!cur.empty()) {
            const auto prev = static_cast<unsigned char>(name[i - 1]);
            const bool next_lower = i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1]));
            if (std::isupper(c) && (std::islower(prev) || std::isdigit(prev))) flush();
            else if (std::isupper(c) && std::isupper(prev) && next_lower) flush();   // "LThumb"
            else if (std::isdigit(c) != std::isdigit(prev)) flush();                  // "Spine1"
        }
        cur += static_cast<char>(std::tolower(c));
    }
    flush();
    return tokens;
}

struct Synonym { const char* word; Part part; };

// Matched against the side-free tokens joined without separators (digits dropped).
constexpr Synonym kSynonyms[] = {
    {"hips", Part::Hips}, {"hip", Part::Hips}, {"pelvis", Part::Hips}, {"cog", Part::Hips},
    {"root", Part::RootLike}, {"reference", Part::RootLike},
    {"spine", Part::Spine}, {"lowerback", Part::Spine}, {"upperback", Part::Spine}, {"back", Part::Spine},
    {"chest", Part::Spine}, {"upperchest", Part::Spine}, {"torso", Part::Spine}, {"abdomen", Part::Spine},
    {"thorax", Part::Spine}, {"waist", Part::Spine}, {"spinelower", Part::Spine}, {"spineupper", Part::Spine},
    {"spinemid", Part::Spine}, {"spinemiddle", Part::Spine}, {"spinebase", Part::Spine},
    {"neck", Part::Neck}, {"head", Part::Head},
    {"clavicle", Part::Clavicle}, {"collar", Part::Clavicle}, {"collarbone", Part::Clavicle},
    {"shoulder", Part::Shoulder},
    {"arm", Part::UpperArm}, {"upperarm", Part::UpperArm}, {"uparm", Part::UpperArm}, {"humerus", Part::UpperArm},
    {"shldr", Part::UpperArm},   // Poser and DAZ: lCollar, lShldr, lForeArm
    {"forearm", Part::ForeArm}, {"lowerarm", Part::ForeArm}, {"elbow", Part::ForeArm}, {"radius", Part::ForeArm},
    {"hand", Part::Hand}, {"wrist", Part::Hand},
    {"upleg", Part::UpperLeg}, {"upperleg", Part::UpperLeg}, {"thigh", Part::UpperLeg}, {"femur", Part::UpperLeg},
    {"leg", Part::LowerLeg}, {"lowerleg", Part::LowerLeg}, {"lowleg", Part::LowerLeg}, {"shin", Part::LowerLeg},
    {"calf", Part::LowerLeg}, {"knee", Part::LowerLeg}, {"tibia", Part::LowerLeg},
    {"foot", Part::Foot}, {"ankle", Part::Foot},
    {"toe", Part::Toes}, {"toes", Part::Toes}, {"toebase", Part::Toes}, {"ball", Part::Toes}, {"foottoe", Part::Toes},
};

constexpr const char* kFingerWords[] = {"thumb", "index", "middle", "ring", "pinky", "pinkie", "little", "finger", "fingers", "carpal"};
constexpr const char* kHelperWords[] = {"twist", "roll", "helper", "prop", "weapon", "ik", "pole", "target", "ctrl", "control"};
constexpr const char* kEndWords[] = {"end", "nub", "top", "tip", "site"};
// "bend": DAZ Genesis 3 and 8 split a limb bone into lShldrBend (the joint) and lShldrTwist (a helper).
constexpr const char* kNoiseWords[] = {"joint", "jnt", "bone", "bn", "def", "deform", "mixamorig", "bip", "biped", "character", "skel", "sk", "b", "bend"};
// A torso part split in two (DAZ: abdomenLower, chestUpper, neckLower): the part itself.
constexpr const char* kTorsoModifiers[] = {"lower", "upper", "mid", "middle"};

bool in(const std::string& w, const auto& list) {
    for (const char* x : list)
        if (w == x) return true;
    return false;
}

Part lookup(const std::string& word) {
    for (const auto& s : kSynonyms)
        if (word == s.word) return s.part;
    return Part::None;
}

NameInfo classify(const std::string& raw) {
    NameInfo info;
    std::vector<std::string> tokens = tokenize(raw, info.mixamo);
    // Side: a token of its own, or an l/r glued to a body word ("lfemur", "rhand").
    std::vector<std::string> body;
    for (const auto& t : tokens) {
        if (t == "l" || t == "left") { info.side = kLeft; continue; }
        if (t == "r" || t == "right") { info.side = kRight; continue; }
        if (t.size() > 4 && t.rfind("left", 0) == 0 && lookup(t.substr(4)) != Part::None) { info.side = kLeft; body.push_back(t.substr(4)); continue; }
        if (t.size() > 5 && t.rfind("right", 0) == 0 && lookup(t.substr(5)) != Part::None) { info.side = kRight; body.push_back(t.substr(5)); continue; }
        if (t.size() > 2 && (t[0] == 'l' || t[0] == 'r') && lookup(t) == Part::None &&
            (lookup(t.substr(1)) != Part::None || in(t.substr(1), kFingerWords))) {
            info.side = t[0] == 'l' ? kLeft : kRight;
            body.push_back(t.substr(1));
            continue;
        }
        body.push_back(t);
    }
    std::string joined;
    bool end = false, finger = false, helper = false;
    for (size_t i = 0; i < body.size(); ++i) {
        const std::string& t = body[i];
        if (std::isdigit(static_cast<unsigned char>(t[0]))) continue;
        if (in(t, kNoiseWords) && body.size() > 1) continue;
        if (in(t, kEndWords) && i > 0) { end = true; continue; }
        if (in(t, kFingerWords)) finger = true;
        if (in(t, kHelperWords)) helper = true;
        joined += t;
    }
    if (end) info.part = Part::End;
    else if (finger) info.part = Part::Finger;
    else if (helper) info.part = Part::Helper;
    else {
        info.part = lookup(joined);
        // "LeftHip" is a hip link (CMU) or an upper leg (Kinect): decided by topology.
        if (info.part == Part::Hips && info.side != kNoSide) info.part = Part::HipLink;
        if (info.part == Part::None) {
            for (const char* w : kTorsoModifiers) {
                const std::string mod = w;
                if (joined.size() <= mod.size() || joined.compare(joined.size() - mod.size(), mod.size(), mod) != 0) continue;
                const Part stem = lookup(joined.substr(0, joined.size() - mod.size()));
                if (stem == Part::Spine || stem == Part::Neck || stem == Part::Head) info.part = stem;
            }
        }
        if (info.part == Part::None) {
            // Compound names ending in a known part ("HandIndex" caught above; "LeftFootToe"...).
            for (const auto& s : kSynonyms) {
                const std::string w = s.word;
                if (w.size() >= 3 && joined.size() > w.size() && joined.compare(joined.size() - w.size(), w.size(), w) == 0) {
                    info.part = s.part;
                    if (info.part == Part::Hips && info.side != kNoSide) info.part = Part::HipLink;
                    break;
                }
            }
        }
    }
    return info;
}

struct Rig {
    const Skeleton& sk;
    std::vector<NameInfo> info;
    std::vector<int> depth;
    std::vector<Eigen::Vector3d> rest;   // rest world positions from offsets only

    explicit Rig(const Skeleton& s) : sk(s), rest(rest_positions(s)) {
        const size_t n = sk.joints.size();
        info.resize(n);
        depth.assign(n, 0);
        for (size_t i = 0; i < n; ++i) {
            const Joint& j = sk.joints[i];
            info[i] = classify(j.name);
            if (j.is_end_site) info[i].part = Part::End;
            if (j.parent >= 0) depth[i] = depth[static_cast<size_t>(j.parent)] + 1;
        }
    }
    int parent(int j) const { return sk.joints[static_cast<size_t>(j)].parent; }
    bool is_ancestor(int a, int d) const {   // a == d counts
        for (int x = d; x >= 0; x = parent(x))
            if (x == a) return true;
        return false;
    }
    Part part(int j) const { return info[static_cast<size_t>(j)].part; }
    Side side(int j) const { return info[static_cast<size_t>(j)].side; }
    int num() const { return static_cast<int>(sk.joints.size()); }

    // Shallowest joint of `p` on `side` below `under` (a strict descendant when strict).
    int find_below(int under, Part p, Side s, bool strict = true) const {
        int best = -1;
        for (int j = 0; j < num(); ++j) {
            if (part(j) != p || side(j) != s) continue;
            if (under >= 0 && (!is_ancestor(under, j) || (strict && j == under))) continue;
            if (best < 0 || depth[static_cast<size_t>(j)] < depth[static_cast<size_t>(best)]) best = j;
        }
        return best;
    }
    // The one child continuing a chain (ignoring End Sites, fingers, helpers), or -1.
    int chain_child(int j) const {
        int found = -1;
        for (int c : sk.children(j)) {
            const Part p = part(c);
            if (p == Part::End || p == Part::Finger || p == Part::Helper) continue;
            if (found >= 0) return -1;
            found = c;
        }
        return found;
    }
    int lca(int a, int b) const {
        for (int x = a; x >= 0; x = parent(x))
            if (is_ancestor(x, b)) return x;
        return -1;
    }
};

struct Limb { int root_link = -1, upper = -1, lower = -1, end = -1, tip = -1; };

// Leg on one side: [hip link], upper leg, lower leg, foot, toes.
Limb find_leg(const Rig& rig, Side s) {
    Limb l;
    l.upper = rig.find_below(-1, Part::UpperLeg, s);
    const int link = rig.find_below(-1, Part::HipLink, s);
    if (l.upper < 0) l.upper = link;
    else if (link >= 0 && rig.is_ancestor(link, l.upper) && link != l.upper) l.root_link = link;
    if (l.upper < 0) return l;
    l.lower = rig.find_below(l.upper, Part::LowerLeg, s);
    if (l.lower < 0) l.lower = rig.chain_child(l.upper);
    if (l.lower < 0) return l;
    l.end = rig.find_below(l.lower, Part::Foot, s);
    if (l.end < 0) l.end = rig.chain_child(l.lower);
    if (l.end < 0) return l;
    l.tip = rig.find_below(l.end, Part::Toes, s);
    if (l.tip < 0) {
        const int c = rig.chain_child(l.end);
        if (c >= 0 && rig.part(c) == Part::None) l.tip = c;
    }
    return l;
}

// Arm on one side: clavicle, upper arm, forearm, hand.
Limb find_arm(const Rig& rig, Side s) {
    Limb a;
    int clav = rig.find_below(-1, Part::Clavicle, s);
    const int shoulder = rig.find_below(-1, Part::Shoulder, s);
    a.upper = rig.find_below(-1, Part::UpperArm, s);
    if (clav < 0 && shoulder >= 0 && (a.upper < 0 || (rig.is_ancestor(shoulder, a.upper) && shoulder != a.upper))) clav = shoulder;
    if (a.upper < 0 && shoulder >= 0 && shoulder != clav) a.upper = shoulder;
    if (a.upper < 0 && clav >= 0) {
        // "Shoulder" that is really the upper arm (Kinect-style: shoulder, elbow, wrist)...
        const int fore = rig.find_below(clav, Part::ForeArm, s);
        if (fore >= 0 && rig.parent(fore) == clav && rig.part(clav) == Part::Shoulder) { a.upper = clav; clav = -1; }
        else a.upper = rig.chain_child(clav);   // ...or an unnamed joint after the clavicle
    }
    a.root_link = clav;
    if (a.upper < 0) return a;
    a.lower = rig.find_below(a.upper, Part::ForeArm, s);
    if (a.lower < 0) a.lower = rig.chain_child(a.upper);
    if (a.lower < 0) return a;
    a.end = rig.find_below(a.lower, Part::Hand, s);
    if (a.end < 0) {
        // Helpers (twist bones) may sit between forearm and hand; the chain child is the hand.
        int c = rig.chain_child(a.lower);
        if (c >= 0 && rig.part(c) == Part::None) a.end = c;
    }
    return a;
}

std::string family(const Skeleton& sk, const Rig& rig) {
    std::set<std::string> names;
    bool mixamo = false;
    for (size_t i = 0; i < sk.joints.size(); ++i) {
        if (sk.joints[i].is_end_site) continue;
        std::string n = sk.joints[i].name;
        mixamo = mixamo || rig.info[i].mixamo;
        size_t cut = n.find_last_of(":|");
        if (cut != std::string::npos) n = n.substr(cut + 1);
        if (n.rfind("Character", 0) == 0 && n.find('_') != std::string::npos) n = n.substr(n.find('_') + 1);   // HIK "Character1_Hips"
        names.insert(n);
    }
    auto has = [&](const char* n) { return names.count(n) > 0; };
    if (has("joint_Root") || (has("Shoulder_L") && has("UpperArm_L") && has("LowerArm_L") && has("UpperLeg_L") && has("Chest")))
        return "bandai";
    if (mixamo) return "mixamo";
    if (has("LHipJoint") && has("RHipJoint") && has("LowerBack")) return "cmu31";
    if (has("LeftUpLeg") && has("LeftForeArm") && has("Neck1") && !has("Neck") && !has("LHipJoint")) return "cmu21";
    if (has("Hips") && has("LeftUpLeg") && has("LeftForeArm") && has("Spine") && has("Neck")) return "hik";
    if (has("hip") && has("lShldrBend") && has("lThighBend") && has("abdomenLower")) return "daz";     // Genesis 3 and 8
    if (has("hip") && has("lShldr") && has("lThigh") && has("abdomen")) return "poser";               // Poser, DAZ Genesis 1-2
    if (has("pelvis") && has("spine_01") && has("thigh_l") && has("calf_l")) return "unreal";          // UE4 and UE5 mannequins
    if (has("DEF-spine") && has("DEF-thigh.L")) return "rigify";                                       // Blender's Rigify, deform bones
    if (has("CC_Base_Hip") && has("CC_Base_L_Thigh")) return "character_creator";                      // Reallusion CC3/CC4, iClone
    if (has("Pelvis") && has("L5") && has("T8")) return "xsens";                                       // Xsens MVN
    if (has("Bip01 Pelvis") || has("Bip001 Pelvis")) return "max_biped";                              // 3ds Max Biped
    return "";
}

}  // namespace

bool canonical_joint_required(int j) {
    switch (j) {
        case kSpine: case kChest: case kNeck:
        case kShoulderL: case kShoulderR: case kToesL: case kToesR:
            return false;
        default:
            return true;
    }
}

int canonical_joint_index(const std::string& name) {
    for (int j = 0; j < kCanonicalJoints; ++j)
        if (name == kCanonicalJointNames[static_cast<size_t>(j)]) return j;
    return -1;
}

Result<MappingOverride> read_mapping_file(const std::string& path) {
    auto text = read_file(path);
    if (!text) return text.error();
    nlohmann::json doc = nlohmann::json::parse(*text, nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded()) return file_error(path, "not valid JSON (expected an object mapping canonical joint names to source joint names)");
    if (doc.is_object() && doc.contains("mapping")) doc = doc["mapping"];
    if (!doc.is_object()) return file_error(path, "expected a JSON object {\"Hips\": \"source joint\", ...}");
    MappingOverride out;
    for (auto it = doc.begin(); it != doc.end(); ++it) {
        if (canonical_joint_index(it.key()) < 0)
            return file_error(path, "unknown canonical joint '" + it.key() + "' (expected one of Hips, Spine, Chest, Neck, Head, Shoulder_L, UpperArm_L, LowerArm_L, Hand_L, ..., Toes_R)");
        if (it->is_null()) out[it.key()] = "";
        else if (it->is_string()) out[it.key()] = it->get<std::string>();
        else return file_error(path, "value of '" + it.key() + "' must be a joint name (string) or null");
    }
    return out;
}

Result<JointMapping> map_joints(const Skeleton& sk, const MappingOverride* override_map) {
    JointMapping m;
    m.source.fill(-1);
    const Rig rig(sk);
    auto set = [&](int c, int j) { m.source[static_cast<size_t>(c)] = j; };

    const Limb leg_l = find_leg(rig, kLeft), leg_r = find_leg(rig, kRight);
    const Limb arm_l = find_arm(rig, kLeft), arm_r = find_arm(rig, kRight);

    // Hips: the deepest hips-like joint above both legs and the head; else where they meet.
    // (DAZ hangs the legs from a pelvis below the hip, and the spine from the hip itself.)
    int hips = -1;
    int legs_meet = (leg_l.upper >= 0 && leg_r.upper >= 0) ? rig.lca(leg_l.upper, leg_r.upper)
                    : leg_l.upper >= 0 ? rig.parent(leg_l.upper)
                    : leg_r.upper >= 0 ? rig.parent(leg_r.upper) : -1;
    if (const int head_any = rig.find_below(-1, Part::Head, kNoSide); legs_meet >= 0 && head_any >= 0) {
        const int meet = rig.lca(legs_meet, head_any);
        if (meet >= 0) legs_meet = meet;
    }
    for (Part want : {Part::Hips, Part::RootLike}) {
        for (int j = 0; j < rig.num(); ++j) {
            if (rig.part(j) != want || rig.side(j) != kNoSide) continue;
            if (legs_meet >= 0 && !rig.is_ancestor(j, legs_meet)) continue;
            if (hips < 0 || rig.depth[static_cast<size_t>(j)] > rig.depth[static_cast<size_t>(hips)]) hips = j;
        }
        if (hips >= 0) break;
    }
    if (hips < 0) hips = legs_meet;
    if (hips < 0) {   // no legs, no names: the first real joint
        for (int j = 0; j < rig.num() && hips < 0; ++j)
            if (!sk.joints[static_cast<size_t>(j)].is_end_site) hips = j;
    }
    set(kHips, hips);

    auto below_hips = [&](int j) { return j >= 0 && hips >= 0 && rig.is_ancestor(hips, j) && j != hips ? j : -1; };
    set(kUpperLegL, below_hips(leg_l.upper)); set(kLowerLegL, below_hips(leg_l.lower));
    set(kFootL, below_hips(leg_l.end));       set(kToesL, below_hips(leg_l.tip));
    set(kUpperLegR, below_hips(leg_r.upper)); set(kLowerLegR, below_hips(leg_r.lower));
    set(kFootR, below_hips(leg_r.end));       set(kToesR, below_hips(leg_r.tip));
    set(kShoulderL, below_hips(arm_l.root_link)); set(kUpperArmL, below_hips(arm_l.upper));
    set(kLowerArmL, below_hips(arm_l.lower));     set(kHandL, below_hips(arm_l.end));
    set(kShoulderR, below_hips(arm_r.root_link)); set(kUpperArmR, below_hips(arm_r.upper));
    set(kLowerArmR, below_hips(arm_r.lower));     set(kHandR, below_hips(arm_r.end));

    // Spine chain: Hips -> ... -> Neck -> ... -> Head.
    // Where the arms branch (their common ancestor): the Chest if it is on the spine's path.
    const int arm_root_l = arm_l.root_link >= 0 ? arm_l.root_link : arm_l.upper;
    const int arm_root_r = arm_r.root_link >= 0 ? arm_r.root_link : arm_r.upper;
    int arm_branch = -1;
    if (arm_root_l >= 0 && arm_root_r >= 0) arm_branch = rig.lca(arm_root_l, arm_root_r);
    else if (arm_root_l >= 0) arm_branch = rig.parent(arm_root_l);
    else if (arm_root_r >= 0) arm_branch = rig.parent(arm_root_r);
    int head = below_hips(rig.find_below(hips, Part::Head, kNoSide));
    if (head < 0 && below_hips(arm_branch) >= 0) {
        // None named so (Rigify: DEF-spine.004 to .006): the top of the chain that goes on
        // up from where the arms branch, the branch reaching farthest from the hips.
        double reach = 0;
        for (int c : sk.children(arm_branch)) {
            const Part p = rig.part(c);
            if (p == Part::End || p == Part::Finger || p == Part::Helper || rig.is_ancestor(c, arm_root_l) || rig.is_ancestor(c, arm_root_r))
                continue;
            int top = c;
            for (int next = rig.chain_child(top); next >= 0; next = rig.chain_child(top)) top = next;
            const double d = (rig.rest[static_cast<size_t>(top)] - rig.rest[static_cast<size_t>(hips)]).norm();
            if (d > reach) reach = d, head = top;
        }
        if (head >= 0) m.notes.push_back("Head: " + sk.joints[static_cast<size_t>(head)].name + ", the top of the chain above the arms");
    }
    set(kHead, head);
    int neck = -1;
    if (head >= 0) {
        for (int x = rig.parent(head); x >= 0 && x != hips; x = rig.parent(x))
            if (rig.part(x) == Part::Neck) neck = x;   // keeps the lowest neck joint
        if (neck < 0) {
            // None named so: the lowest joint between the arms' branch and the head is the
            // neck, whatever its name says (Character Creator's CC_Base_NeckTwist01 is its only neck).
            int lowest = -1, x = rig.parent(head);
            for (; x >= 0 && x != hips && x != arm_branch; x = rig.parent(x)) lowest = x;
            if (x == arm_branch && lowest >= 0) {
                neck = lowest;
                m.notes.push_back("Neck: " + sk.joints[static_cast<size_t>(neck)].name + ", the lowest joint between the arms and the head");
            }
        }
    } else {
        neck = below_hips(rig.find_below(hips, Part::Neck, kNoSide));
    }
    set(kNeck, neck);
    const int top = neck >= 0 ? neck : head;
    std::vector<int> path;   // strictly between hips and top, bottom first
    if (top >= 0) {
        for (int x = rig.parent(top); x >= 0 && x != hips; x = rig.parent(x)) path.push_back(x);
        std::reverse(path.begin(), path.end());
    }
    int chest = -1, spine = -1;
    if (std::find(path.begin(), path.end(), arm_branch) != path.end()) chest = arm_branch;
    else if (!path.empty()) chest = path.back();
    // Spine: the first path joint clear of the hips (CMU's LowerBack sits on the hips).
    if (top >= 0) {
        const double span = (rig.rest[static_cast<size_t>(top)] - rig.rest[static_cast<size_t>(hips)]).norm();
        for (int x : path) {
            if (x == chest) break;
            if ((rig.rest[static_cast<size_t>(x)] - rig.rest[static_cast<size_t>(hips)]).norm() > 0.05 * span) { spine = x; break; }
        }
    }
    if (spine < 0 && path.size() >= 2 && path.front() != chest) spine = path.front();
    set(kSpine, spine);
    set(kChest, chest);

    m.rig = family(sk, rig);

    if (override_map) {
        for (const auto& [canon, src] : *override_map) {
            const int c = canonical_joint_index(canon);
            if (c < 0) return make_error("mapping override: unknown canonical joint '" + canon + "'");
            if (src.empty()) { set(c, -1); m.notes.push_back(canon + ": marked absent by the mapping file"); continue; }
            const int j = sk.find(src);
            if (j < 0 || sk.joints[static_cast<size_t>(j)].is_end_site)
                return make_error("mapping override: " + canon + " -> '" + src + "': the rig has no joint named '" + src + "'");
            set(c, j);
            m.notes.push_back(canon + " -> " + src + " (mapping file)");
        }
        m.rig = "custom";
    }

    std::vector<bool> used(sk.joints.size(), false);
    for (int c = 0; c < kCanonicalJoints; ++c) {
        const int j = m.source[static_cast<size_t>(c)];
        const std::string cname = kCanonicalJointNames[static_cast<size_t>(c)];
        if (j >= 0) { used[static_cast<size_t>(j)] = true; continue; }
        m.missing.push_back(cname);
        if (canonical_joint_required(c)) m.required_missing.push_back(cname);
        else m.synthesized.push_back(cname);
    }
    for (size_t i = 0; i < sk.joints.size(); ++i)
        if (!used[i] && !sk.joints[i].is_end_site) m.unmapped.push_back(sk.joints[i].name);
    for (const auto& s : m.synthesized) {
        const int c = canonical_joint_index(s);
        m.notes.push_back(s + ": no source joint; " + (c == kToesL || c == kToesR           ? "placed ahead of the foot"
                                                    : c == kShoulderL || c == kShoulderR ? "placed along a Bandai clavicle from the upper arm"
                                                                                         : "interpolated along its chain"));
    }
    if (m.rig.empty()) m.rig = m.usable() ? "custom" : "unknown";
    return m;
}

}  // namespace fs
