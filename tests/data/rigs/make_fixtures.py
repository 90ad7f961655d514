#!/usr/bin/env python3
"""Writes the small rig fixtures of tests/rig (BVH files of rigs not in ../shared/data).

Each rig is described in centimetres, Y up, facing +Z, the character's left at +X, in a
T-pose; a short procedural walk (legs and arms swinging, root moving forward along the
facing direction) drives it. Variants change units (scale), up axis (Z-up files express
offsets, positions and rotation axes in Z-up coordinates), frame rate and channel order.
Run from anywhere: python3 make_fixtures.py  (deterministic; output next to this file).
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def J(name, offset, children=(), kind=None):
    return {"name": name, "offset": offset, "children": list(children), "kind": kind}


def leg(side, names, hip_link=None, toe_end=None, x=9.0):
    """names: (upper, lower, foot, toes or None)."""
    s = 1 if side == "L" else -1
    up, lo, ft, to = names
    chain = []
    if to:
        toes = J(to, [0, -3.0, 12.0], [J(toe_end, [0, 0, 6.0])] if toe_end else [], kind="toes" + side)
        chain = [toes]
    foot = J(ft, [0, -41.0, 0], chain, kind="foot" + side)
    lower = J(lo, [0, -42.0, 0], [foot], kind="knee" + side)
    upper = J(up, [s * x, -6.0, 0] if not hip_link else [s * 3.0, -4.0, 0], [lower], kind="hip" + side)
    if hip_link:
        return J(hip_link, [s * (x - 3.0), -2.0, 0], [upper], kind="link")
    return upper


def fingers(side, prefix_fmt, fingers_list, n=3):
    out = []
    s = 1 if side == "L" else -1
    for k, f in enumerate(fingers_list):
        node = None
        for i in range(n, 0, -1):
            kids = [node] if node else []
            node = J(prefix_fmt.format(f=f, i=i), [s * 3.0, 0, 0] if i > 1 else [s * 8.0, 0, 3.0 - 1.5 * k], kids, kind="finger")
        out.append(node)
    return out


def arm(side, names, hand_children=(), clavicle=True, chest_y=14.0):
    """names: (clavicle or None, upper, fore, hand)."""
    s = 1 if side == "L" else -1
    cl, up, fo, ha = names
    hand = J(ha, [s * 25.0, 0, 0], list(hand_children), kind="hand" + side)
    fore = J(fo, [s * 27.0, 0, 0], [hand], kind="elbow" + side)
    upper = J(up, [s * 12.0, 0, 0] if cl else [s * 17.0, chest_y, 0], [fore], kind="shoulder" + side)
    if cl:
        return J(cl, [s * 5.0, chest_y, 0], [upper], kind="clavicle")
    return upper


def spine_chain(names, top_children_at, arms, neck_head, head_end=None):
    """names: spine joints bottom to top (offsets share 45 cm); arms attach to names[top_children_at]."""
    seg = 45.0 / (len(names) + 1)
    head_kids = [J(head_end, [0, 12.0, 0])] if head_end else []
    neck_name, head_name = neck_head
    neck = J(neck_name, [0, seg if names else 45.0, 0], [J(head_name, [0, 10.0, 0], head_kids, kind="head")], kind="neck")
    node = None
    for i in range(len(names) - 1, -1, -1):
        kids = ([node] if node else [neck]) + (arms if i == top_children_at else [])
        node = J(names[i], [0, seg if i > 0 else 4.0, 0], kids, kind="spine")
    return node


def angles(kind, t, phase):
    """Local rotation (rx, ry, rz) degrees for a joint kind at time t (internal Y-up axes)."""
    w = 2 * math.pi * 1.0 * t
    if kind is None:
        return (0.0, 0.0, 0.0)
    side = 1 if kind.endswith("L") else -1
    ph = 0.0 if kind.endswith("L") else math.pi
    if kind.startswith("hip"):
        return (-25.0 * math.sin(w + ph), 0.0, 0.0)
    if kind.startswith("knee"):
        return (20.0 * (1 - math.cos(w + ph)), 0.0, 0.0)
    if kind.startswith("foot"):
        return (8.0 * math.sin(w + ph), 0.0, 0.0)
    if kind.startswith("shoulder"):
        return (20.0 * math.sin(w + ph + math.pi), 0.0, -side * 70.0)
    if kind.startswith("elbow"):
        return (0.0, side * (15.0 + 10.0 * math.sin(w + ph)), 0.0)
    if kind == "finger":
        return (0.0, 0.0, -side * 10.0 * (1 + math.sin(w + phase)))
    if kind == "spine":
        return (2.0, 3.0 * math.sin(w), 1.0 * math.sin(w))
    if kind == "head":
        return (-3.0, 5.0 * math.sin(w * 0.5), 0.0)
    return (0.0, 0.0, 0.0)


AXIS = {"X": 0, "Y": 1, "Z": 2}


def write(path, root, fps, frames, units=0.01, z_up=False, rot_order="ZXY", root_order=None, all_pos=False, hips_y=99.0):
    """units: metres per file unit (offsets are designed in cm)."""
    scale = 0.01 / units
    joints = []

    def to_file(v):
        x, y, z = v
        return [x, -z, y] if z_up else [x, y, z]

    def walk(node, depth, parent_end=False):
        joints.append((node, depth))
        for c in node["children"]:
            walk(c, depth + 1)

    walk(root, 0)
    lines = ["HIERARCHY"]
    channels = []   # per joint: list of channel names

    def emit(node, depth):
        ind = "\t" * depth
        kw = "ROOT" if depth == 0 else "JOINT"
        lines.append(f"{ind}{kw} {node['name']}")
        lines.append(f"{ind}{{")
        off = [scale * c for c in to_file(node["offset"])]
        lines.append(f"{ind}\tOFFSET " + " ".join(f"{c:.6f}" for c in off))
        order = (root_order or rot_order) if depth == 0 else rot_order
        rot = [a + "rotation" for a in order]
        ch = (["Xposition", "Yposition", "Zposition"] if depth == 0 or all_pos else []) + rot
        node["_channels"] = ch
        lines.append(f"{ind}\tCHANNELS {len(ch)} " + " ".join(ch))
        for c in node["children"]:
            emit(c, depth + 1)
        if not node["children"]:
            lines.append(f"{ind}\tEnd Site")
            lines.append(f"{ind}\t{{")
            lines.append(f"{ind}\t\tOFFSET " + " ".join(f"{scale * c:.6f}" for c in to_file([0, 3.0, 0] if node.get("kind") == "head" else [0, 0, 2.0])))
            lines.append(f"{ind}\t}}")
        lines.append(f"{ind}}}")

    emit(root, 0)
    lines.append("MOTION")
    lines.append(f"Frames: {frames}")
    lines.append(f"Frame Time: {1.0 / fps:.7f}")
    for f in range(frames):
        t = f / fps
        row = []
        for k, (node, depth) in enumerate(joints):
            order = node["_channels"]
            rx, ry, rz = angles(node.get("kind"), t, 0.3 * k)
            if depth == 0:
                rx, ry, rz = (1.5 * math.sin(4 * math.pi * t), 10.0 * math.sin(math.pi * t), 0.0)
            # Internal rotation R = Rz(rz) Rx(rx) Ry(ry) expressed per axis; Z-up files turn
            # internal axes (X, Y, Z) into file axes (X, Z, -Y).
            vals = {"X": rx, "Y": ry, "Z": rz}
            if z_up:
                vals = {"X": rx, "Z": ry, "Y": -rz}
            pos = [0.0, hips_y + 2.0 * math.cos(4 * math.pi * t), 100.0 * t] if depth == 0 else node["offset"]
            pos = [scale * c for c in to_file(pos)]
            for ch in order:
                if ch.endswith("position"):
                    row.append(pos[AXIS[ch[0]]])
                else:
                    row.append(vals[ch[0]])
        lines.append(" ".join(f"{v:.6f}" for v in row))
    with open(os.path.join(HERE, path), "w") as fh:
        fh.write("\n".join(lines) + "\n")


def mixamo():
    p = "mixamorig:"
    names = lambda s: [p + n for n in s]
    hand_l = fingers("L", p + "LeftHand{f}{i}", ["Thumb", "Index", "Middle", "Ring", "Pinky"])
    hand_r = fingers("R", p + "RightHand{f}{i}", ["Thumb", "Index", "Middle", "Ring", "Pinky"])
    arms = [arm("L", names(["LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand"]), hand_l),
            arm("R", names(["RightShoulder", "RightArm", "RightForeArm", "RightHand"]), hand_r)]
    spine = spine_chain(names(["Spine", "Spine1", "Spine2"]), 2, arms, (p + "Neck", p + "Head"), head_end=p + "HeadTop_End")
    legs = [leg("L", names(["LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase"]), toe_end=p + "LeftToe_End"),
            leg("R", names(["RightUpLeg", "RightLeg", "RightFoot", "RightToeBase"]), toe_end=p + "RightToe_End")]
    return J(p + "Hips", [0, 0, 0], legs + [spine])


def cmu31():
    arms = [arm("L", ["LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand"],
                [J("LeftFingerBase", [3.0, 0, 0], [J("LeftHandIndex1", [3.0, 0, 0], kind="finger")], kind="finger"), J("LThumb", [2.0, 0, 2.0], kind="finger")]),
            arm("R", ["RightShoulder", "RightArm", "RightForeArm", "RightHand"],
                [J("RightFingerBase", [-3.0, 0, 0], [J("RightHandIndex1", [-3.0, 0, 0], kind="finger")], kind="finger"), J("RThumb", [-2.0, 0, 2.0], kind="finger")])]
    # LowerBack sits on the hips, as in the CMU conversions; Neck and Neck1 both present.
    neck = J("Neck", [0, 8.0, 0], [J("Neck1", [0, 4.0, 0], [J("Head", [0, 8.0, 0], kind="head")], kind="neck")], kind="neck")
    spine1 = J("Spine1", [0, 14.0, 0], [neck] + arms, kind="spine")
    spine = J("Spine", [0, 16.0, 0], [spine1], kind="spine")
    lower = J("LowerBack", [0, 0, 0], [spine], kind="spine")
    legs = [leg("L", ["LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase"], hip_link="LHipJoint"),
            leg("R", ["RightUpLeg", "RightLeg", "RightFoot", "RightToeBase"], hip_link="RHipJoint")]
    return J("Hips", [0, 0, 0], legs + [lower])


def hik():
    hand_l = fingers("L", "LeftHand{f}{i}", ["Thumb", "Index", "Middle"], n=3)
    hand_r = fingers("R", "RightHand{f}{i}", ["Thumb", "Index", "Middle"], n=3) + [J("RightHandProp", [0, -4.0, 6.0])]
    arms = [arm("L", ["LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand"], hand_l),
            arm("R", ["RightShoulder", "RightArm", "RightForeArm", "RightHand"], hand_r)]
    # Four spine joints; the clavicles branch from Spine3.
    spine = spine_chain(["Spine", "Spine1", "Spine2", "Spine3"], 3, arms, ("Neck", "Head"))
    legs = [leg("L", ["LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase"]),
            leg("R", ["RightUpLeg", "RightLeg", "RightFoot", "RightToeBase"])]
    return J("Hips", [0, 0, 0], legs + [spine])


def blender_zup():
    arms = [arm("L", ["clavicle.L", "upperarm.L", "forearm.L", "hand.L"]),
            arm("R", ["clavicle.R", "upperarm.R", "forearm.R", "hand.R"])]
    spine = spine_chain(["spine", "spine.001"], 1, arms, ("neck", "head"))
    legs = [leg("L", ["thigh.L", "calf.L", "foot.L", "toe.L"]), leg("R", ["thigh.R", "calf.R", "foot.R", "toe.R"])]
    return J("pelvis", [0, 0, 0], legs + [spine])


def kinect_one_spine():
    # One spine joint, no clavicles, no toes; "Shoulder" is the upper arm, "Hip" the thigh.
    arms = [arm("L", [None, "ShoulderLeft", "ElbowLeft", "WristLeft"], clavicle=False),
            arm("R", [None, "ShoulderRight", "ElbowRight", "WristRight"], clavicle=False)]
    neck = J("Neck", [0, 24.0, 0], [J("Head", [0, 12.0, 0], kind="head")], kind="neck")
    spine = J("SpineMid", [0, 20.0, 0], [neck] + arms, kind="spine")
    legs = [leg("L", ["HipLeft", "KneeLeft", "AnkleLeft", None]), leg("R", ["HipRight", "KneeRight", "AnkleRight", None])]
    return J("SpineBase", [0, 0, 0], legs + [spine])


def ue4_mannequin():
    # Unreal's mannequin: a `root` bone on the floor above `pelvis` (like Bandai's
    # joint_Root), spine_01..03, clavicle/upperarm/lowerarm, thigh/calf and ball toes.
    arms = [arm("L", ["clavicle_l", "upperarm_l", "lowerarm_l", "hand_l"]),
            arm("R", ["clavicle_r", "upperarm_r", "lowerarm_r", "hand_r"])]
    spine = spine_chain(["spine_01", "spine_02", "spine_03"], 2, arms, ("neck_01", "head"))
    legs = [leg("L", ["thigh_l", "calf_l", "foot_l", "ball_l"]), leg("R", ["thigh_r", "calf_r", "foot_r", "ball_r"])]
    return J("root", [0, 0, 0], [J("pelvis", [0, 0, 0], legs + [spine])])


def max_biped():
    # 3ds Max Biped: names with spaces ("Bip01 L Thigh"), a Bip01 root above the pelvis.
    p = "Bip01 "
    arms = [arm("L", [p + "L Clavicle", p + "L UpperArm", p + "L Forearm", p + "L Hand"]),
            arm("R", [p + "R Clavicle", p + "R UpperArm", p + "R Forearm", p + "R Hand"])]
    spine = spine_chain([p + "Spine", p + "Spine1", p + "Spine2"], 2, arms, (p + "Neck", p + "Head"))
    legs = [leg("L", [p + "L Thigh", p + "L Calf", p + "L Foot", p + "L Toe0"]),
            leg("R", [p + "R Thigh", p + "R Calf", p + "R Foot", p + "R Toe0"])]
    return J("Bip01", [0, 0, 0], [J(p + "Pelvis", [0, 0, 0], legs + [spine])])


def rokoko():
    # Rokoko-style naming: Thigh/Shin legs, four spine joints Spine1..Spine4.
    arms = [arm("L", ["LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand"]),
            arm("R", ["RightShoulder", "RightArm", "RightForeArm", "RightHand"])]
    spine = spine_chain(["Spine1", "Spine2", "Spine3", "Spine4"], 3, arms, ("Neck", "Head"))
    legs = [leg("L", ["LeftThigh", "LeftShin", "LeftFoot", "LeftToe"]), leg("R", ["RightThigh", "RightShin", "RightFoot", "RightToe"])]
    return J("Hips", [0, 0, 0], legs + [spine])


def daz_genesis8():
    # DAZ Genesis 8: the hip is the root, the legs hang from a pelvis below it and the spine
    # from the hip itself; limbs split into Bend and Twist bones (lShldrBend -> lShldrTwist
    # -> lForearmBend -> lForearmTwist -> lHand, lThighBend -> lThighTwist -> lShin); lower
    # and upper abdomen, chest and neck; eyes, a carpal and small toes as extras.
    def arm_twist(side, p):
        s = 1 if side == "L" else -1
        hand = J(p + "Hand", [s * 25.0, 0, 0], [J(p + "Carpal1", [s * 4.0, 0, 1.0], kind="finger")], kind="hand" + side)
        ftw = J(p + "ForearmTwist", [s * 13.5, 0, 0], [hand])
        fb = J(p + "ForearmBend", [s * 13.5, 0, 0], [ftw], kind="elbow" + side)
        stw = J(p + "ShldrTwist", [s * 12.0, 0, 0], [fb])
        sb = J(p + "ShldrBend", [s * 12.0, 0, 0], [stw], kind="shoulder" + side)
        return J(p + "Collar", [s * 5.0, 4.0, 0], [sb], kind="clavicle")

    def leg_twist(side, p):
        s = 1 if side == "L" else -1
        toe = J(p + "Toe", [0, -1.0, 6.0], [J(p + "SmallToe1", [s * 2.0, 0, 3.0])], kind="toes" + side)
        foot = J(p + "Foot", [0, -41.0, 0], [J(p + "Metatarsals", [0, -2.0, 6.0], [toe])], kind="foot" + side)
        shin = J(p + "Shin", [0, -21.0, 0], [foot], kind="knee" + side)
        return J(p + "ThighBend", [s * 9.0, -6.0, 0], [J(p + "ThighTwist", [0, -21.0, 0], [shin])], kind="hip" + side)

    head = J("head", [0, 6.0, 0], [J("lEye", [3.0, 8.0, 8.0]), J("rEye", [-3.0, 8.0, 8.0])], kind="head")
    neck = J("neckLower", [0, 6.0, 0], [J("neckUpper", [0, 4.0, 0], [head], kind="neck")], kind="neck")
    chest_u = J("chestUpper", [0, 10.0, 0], [neck, arm_twist("L", "l"), arm_twist("R", "r")], kind="spine")
    spine = J("abdomenLower", [0, 4.0, 0], [J("abdomenUpper", [0, 10.0, 0], [J("chestLower", [0, 10.0, 0], [chest_u], kind="spine")], kind="spine")], kind="spine")
    return J("hip", [0, 0, 0], [J("pelvis", [0, 0, 0], [leg_twist("L", "l"), leg_twist("R", "r")]), spine])


def poser_classic():
    # Poser / DAZ Genesis 1-2 names, as in the widely shared "DAZ-friendly" conversions of
    # the CMU library: hip, abdomen, chest, lCollar/lShldr/lForeArm/lHand, lButtock above
    # lThigh/lShin/lFoot, no toes.
    arms = [arm("L", ["lCollar", "lShldr", "lForeArm", "lHand"]), arm("R", ["rCollar", "rShldr", "rForeArm", "rHand"])]
    spine = spine_chain(["abdomen", "chest"], 1, arms, ("neck", "head"))
    legs = [leg("L", ["lThigh", "lShin", "lFoot", None], hip_link="lButtock"),
            leg("R", ["rThigh", "rShin", "rFoot", None], hip_link="rButtock")]
    return J("hip", [0, 0, 0], legs + [spine])


def ue5_manny():
    # Unreal Engine 5's mannequin (Manny): root -> pelvis, five spine bones with the
    # clavicles on spine_05, two neck bones, twist bones beside the limb bones (children of
    # upperarm, lowerarm, thigh and calf next to the next limb bone), a finger, and the IK
    # helper bones UE exports under the root (ik_foot_l sits near the foot, ik_hand_l near
    # the hand): none of those may be taken for a limb.
    def arm5(side):
        s, x = (1, "l") if side == "L" else (-1, "r")
        hand = J(f"hand_{x}", [s * 25.0, 0, 0], [J(f"index_01_{x}", [s * 8.0, 0, 2.0], [J(f"index_02_{x}", [s * 3.0, 0, 0], kind="finger")], kind="finger")], kind="hand" + side)
        fore = J(f"lowerarm_{x}", [s * 27.0, 0, 0], [hand, J(f"lowerarm_twist_01_{x}", [s * 13.0, 0, 0]), J(f"lowerarm_twist_02_{x}", [s * 20.0, 0, 0])], kind="elbow" + side)
        upper = J(f"upperarm_{x}", [s * 12.0, 0, 0], [fore, J(f"upperarm_twist_01_{x}", [s * 6.0, 0, 0]), J(f"upperarm_twist_02_{x}", [s * 12.0, 0, 0])], kind="shoulder" + side)
        return J(f"clavicle_{x}", [s * 5.0, 14.0, 0], [upper], kind="clavicle")

    def leg5(side):
        s, x = (1, "l") if side == "L" else (-1, "r")
        foot = J(f"foot_{x}", [0, -41.0, 0], [J(f"ball_{x}", [0, -3.0, 12.0], kind="toes" + side)], kind="foot" + side)
        calf = J(f"calf_{x}", [0, -42.0, 0], [foot, J(f"calf_twist_01_{x}", [0, -20.0, 0])], kind="knee" + side)
        return J(f"thigh_{x}", [s * 9.0, -6.0, 0], [calf, J(f"thigh_twist_01_{x}", [0, -20.0, 0])], kind="hip" + side)

    neck = J("neck_01", [0, 6.0, 0], [J("neck_02", [0, 4.0, 0], [J("head", [0, 10.0, 0], kind="head")], kind="neck")], kind="neck")
    node = None
    for i in range(4, -1, -1):
        kids = ([node] if node else [neck]) + ([arm5("L"), arm5("R")] if i == 4 else [])
        node = J(f"spine_0{i + 1}", [0, 7.0 if i > 0 else 4.0, 0], kids, kind="spine")
    ik_feet = J("ik_foot_root", [0, 0, 0], [J("ik_foot_l", [9.0, 10.0, 0]), J("ik_foot_r", [-9.0, 10.0, 0])])
    ik_hands = J("ik_hand_root", [0, 0, 0], [J("ik_hand_gun", [20.0, 100.0, 20.0], [J("ik_hand_l", [10.0, 0, 0]), J("ik_hand_r", [-10.0, 0, 0])])])
    return J("root", [0, 0, 0], [J("pelvis", [0, 0, 0], [leg5("L"), leg5("R"), node]), ik_feet, ik_hands])


def character_creator():
    # Reallusion Character Creator 4 / iClone (CC_Base_ names): BoneRoot -> Hip, the legs
    # under a Pelvis below it and the spine (Waist, Spine01, Spine02) from the Hip itself, as
    # DAZ does; the only neck bones are NeckTwist01 -> NeckTwist02; twist and "ShareBone"
    # helpers beside every limb bone, ribs and breasts on Spine02, a face under the head.
    p = "CC_Base_"

    def arm_cc(side):
        s = 1 if side == "L" else -1
        q = p + side + "_"
        hand = J(q + "Hand", [s * 25.0, 0, 0], [J(q + "Index1", [s * 8.0, 0, 2.0], [J(q + "Index2", [s * 3.0, 0, 0], kind="finger")], kind="finger")], kind="hand" + side)
        fore = J(q + "Forearm", [s * 27.0, 0, 0], [J(q + "ForearmTwist01", [s * 9.0, 0, 0]), J(q + "ForearmTwist02", [s * 18.0, 0, 0]), hand,
                                                   J(q + "ElbowShareBone", [s * 1.0, 0, -2.0])], kind="elbow" + side)
        upper = J(q + "Upperarm", [s * 12.0, 0, 0], [J(q + "UpperarmTwist01", [s * 6.0, 0, 0]), fore, J(q + "UpperarmTwist02", [s * 12.0, 0, 0])], kind="shoulder" + side)
        return J(q + "Clavicle", [s * 5.0, 14.0, 0], [upper], kind="clavicle")

    def leg_cc(side):
        s = 1 if side == "L" else -1
        q = p + side + "_"
        toe = J(q + "ToeBase", [0, -3.0, 12.0], [J(q + "BigToe1", [s * 1.0, 0, 4.0]), J(q + "ToeBaseShareBone", [0, 0, 1.0])], kind="toes" + side)
        foot = J(q + "Foot", [0, -41.0, 0], [toe], kind="foot" + side)
        calf = J(q + "Calf", [0, -42.0, 0], [J(q + "CalfTwist01", [0, -14.0, 0]), J(q + "CalfTwist02", [0, -28.0, 0]), foot,
                                            J(q + "KneeShareBone", [0, 0, 2.0])], kind="knee" + side)
        return J(q + "Thigh", [s * 9.0, -6.0, 0], [calf, J(q + "ThighTwist01", [0, -14.0, 0]), J(q + "ThighTwist02", [0, -28.0, 0])], kind="hip" + side)

    face = J(p + "FacialBone", [0, 4.0, 6.0], [J(p + "JawRoot", [0, -3.0, 2.0], [J(p + "Teeth02", [0, 0, 3.0])]), J(p + "L_Eye", [3.0, 4.0, 3.0]), J(p + "R_Eye", [-3.0, 4.0, 3.0])])
    neck = J(p + "NeckTwist01", [0, 6.0, 0], [J(p + "NeckTwist02", [0, 4.0, 0], [J(p + "Head", [0, 4.0, 0], [face], kind="head")], kind="neck")], kind="neck")
    ribs = [J(p + "L_RibsTwist", [6.0, 5.0, 4.0], [J(p + "L_Breast", [2.0, -2.0, 6.0])]), J(p + "R_RibsTwist", [-6.0, 5.0, 4.0], [J(p + "R_Breast", [-2.0, -2.0, 6.0])])]
    chest = J(p + "Spine02", [0, 12.0, 0], [neck, arm_cc("L"), arm_cc("R")] + ribs, kind="spine")
    waist = J(p + "Waist", [0, 6.0, 0], [J(p + "Spine01", [0, 12.0, 0], [chest], kind="spine")], kind="spine")
    return J(p + "BoneRoot", [0, 0, 0], [J(p + "Hip", [0, 0, 0], [J(p + "Pelvis", [0, 0, 0], [leg_cc("L"), leg_cc("R")]), waist])])


def xsens_mvn():
    # Xsens MVN: vertebra names for the spine (L5, L3, T12, T8, the clavicles on T8),
    # UpperLeg/LowerLeg and UpperArm/ForeArm, at 60 fps.
    arms = [arm("L", ["LeftShoulder", "LeftUpperArm", "LeftForeArm", "LeftHand"]), arm("R", ["RightShoulder", "RightUpperArm", "RightForeArm", "RightHand"])]
    spine = spine_chain(["L5", "L3", "T12", "T8"], 3, arms, ("Neck", "Head"))
    legs = [leg("L", ["LeftUpperLeg", "LeftLowerLeg", "LeftFoot", "LeftToe"]), leg("R", ["RightUpperLeg", "RightLowerLeg", "RightFoot", "RightToe"])]
    return J("Pelvis", [0, 0, 0], legs + [spine])


def rigify():
    # Blender's Rigify, its deform (DEF-) bones as a BVH export writes them, at Blender's
    # default 24 fps: the spine is DEF-spine (the hips) to DEF-spine.006, so neither the
    # neck (.004, .005) nor the head (.006) is named; every limb bone is split in two
    # (DEF-thigh.L -> DEF-thigh.L.001 -> DEF-shin.L), the clavicle is DEF-shoulder.L.
    def arm_rg(side):
        s = 1 if side == "L" else -1
        hand = J(f"DEF-hand.{side}", [s * 25.0, 0, 0], kind="hand" + side)
        fore = J(f"DEF-forearm.{side}", [s * 13.5, 0, 0], [J(f"DEF-forearm.{side}.001", [s * 13.5, 0, 0], [hand])], kind="elbow" + side)
        upper = J(f"DEF-upper_arm.{side}", [s * 6.0, 0, 0], [J(f"DEF-upper_arm.{side}.001", [s * 6.0, 0, 0], [fore])], kind="shoulder" + side)
        return J(f"DEF-shoulder.{side}", [s * 5.0, 14.0, 0], [upper], kind="clavicle")

    def leg_rg(side):
        s = 1 if side == "L" else -1
        foot = J(f"DEF-foot.{side}", [0, -41.0, 0], [J(f"DEF-toe.{side}", [0, -3.0, 12.0], kind="toes" + side)], kind="foot" + side)
        shin = J(f"DEF-shin.{side}", [0, -21.0, 0], [J(f"DEF-shin.{side}.001", [0, -21.0, 0], [foot])], kind="knee" + side)
        return J(f"DEF-thigh.{side}", [s * 9.0, -6.0, 0], [J(f"DEF-thigh.{side}.001", [0, -21.0, 0], [shin])], kind="hip" + side)

    head = J("DEF-spine.006", [0, 5.0, 0], kind="head")
    neck = J("DEF-spine.004", [0, 6.0, 0], [J("DEF-spine.005", [0, 5.0, 0], [head], kind="neck")], kind="neck")
    chest = J("DEF-spine.003", [0, 12.0, 0], [neck, arm_rg("L"), arm_rg("R")], kind="spine")
    spine = J("DEF-spine.001", [0, 10.0, 0], [J("DEF-spine.002", [0, 10.0, 0], [chest], kind="spine")], kind="spine")
    return J("DEF-spine", [0, 0, 0], [leg_rg("L"), leg_rg("R"), spine])


if __name__ == "__main__":
    write("mixamo_fingers.bvh", mixamo(), fps=30, frames=40)
    write("cmu31_120fps.bvh", cmu31(), fps=120, frames=121, units=0.0254 / 0.45, rot_order="ZYX")
    write("hik_4spine_inches_24fps.bvh", hik(), fps=24, frames=30, units=0.0254, rot_order="ZXY", root_order="ZXY")
    write("blender_zup_metres_60fps.bvh", blender_zup(), fps=60, frames=60, units=1.0, z_up=True, rot_order="XYZ")
    write("kinect_one_spine.bvh", kinect_one_spine(), fps=30, frames=30, rot_order="YXZ", all_pos=True)
    write("ue4_mannequin_cm.bvh", ue4_mannequin(), fps=30, frames=60)
    write("max_biped_spaces_inches.bvh", max_biped(), fps=30, frames=60, units=0.0254, rot_order="ZYX")
    write("rokoko_4spine_60fps.bvh", rokoko(), fps=60, frames=120)
    write("daz_genesis8_twist.bvh", daz_genesis8(), fps=30, frames=60, rot_order="YZX", root_order="ZXY")
    write("poser_classic_zxy.bvh", poser_classic(), fps=30, frames=60, rot_order="ZXY", root_order="ZYX")
    write("ue5_manny_ik_bones.bvh", ue5_manny(), fps=30, frames=60)
    write("character_creator_neck_twist.bvh", character_creator(), fps=30, frames=60)
    write("xsens_mvn_vertebrae_60fps.bvh", xsens_mvn(), fps=60, frames=120)
    write("rigify_def_24fps.bvh", rigify(), fps=24, frames=48)
