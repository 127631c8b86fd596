# The model's skeleton and how an armature imported from our glTF carries
# it. No bpy calls that change anything: reading an armature, math only.
#
# Conventions (docs/representation.md, docs/file-formats.md): the model's
# world is Y up, cm, heading 0 facing +Z; a joint's rotation is local to its
# parent with the rest pose (all identity) on world-aligned offsets. Blender
# is Z up, metres; our glTF exporter writes the rest pose as node
# translations without rotations, and Blender's glTF importer turns it into
# bones whose armature-space frame is  C G_j C^-1 Q_j  in every pose, where
# G_j is the joint's global rotation in the model's frame, C maps Y up to Z
# up, and Q_j is the importer's fixed per-bone turn (its bone-direction
# heuristic; the bind pose it picks from the inverse bind matrices, our
# mannequin's A-pose, cancels out). Q_j depends only on the rest offsets and
# the import's heuristic, so it is recomputed here and checked against the
# bones' rest geometry, which also tells a rig that is not ours.
import json
import math
import struct

from mathutils import Matrix, Quaternion, Vector

# glTF / model (x, y, z) -> Blender (x, -z, y).
C = Matrix(((1.0, 0.0, 0.0), (0.0, 0.0, -1.0), (0.0, 1.0, 0.0)))
C_INV = C.transposed()


class RigError(Exception):
    pass


class ModelSkeleton:
    def __init__(self, names, parents, offsets, source):
        self.names = list(names)
        self.parents = list(parents)
        self.offsets = [Vector(o) for o in offsets]
        self.source = source
        self.index = {n: j for j, n in enumerate(self.names)}
        self.children = [[] for _ in self.names]
        for j, p in enumerate(self.parents):
            if p >= 0:
                self.children[p].append(j)
        # The rest left axis of the root (docs/representation.md, Heading):
        # the first _L/_R pair hanging off the root.
        self.left_rest = None
        for c in self.children[0] if self.names else []:
            n = self.names[c]
            for l, r in (("_L", "_R"), ("Left", "Right"), (".L", ".R"), ("_l", "_r")):
                if l in n and n.replace(l, r) in self.index:
                    d = self.offsets[c] - self.offsets[self.index[n.replace(l, r)]]
                    if d.length > 1e-6:
                        self.left_rest = d.normalized()
                        break
            if self.left_rest is not None:
                break
        if self.left_rest is None:
            self.left_rest = Vector((1.0, 0.0, 0.0))

    def __len__(self):
        return len(self.names)

    def heading(self, root_rotation):
        """Heading (radians, 0 faces +Z) of a root rotation in the model's frame."""
        left = root_rotation @ self.left_rest
        fx, fz = -left.z, left.x
        if abs(fx) < 1e-9 and abs(fz) < 1e-9:
            return 0.0
        return math.atan2(fx, fz)


def read_model_skeleton(path):
    """The skeleton in a .mofa model file's config (docs/file-formats.md)."""
    try:
        with open(path, "rb") as f:
            head = f.read(28)
            if len(head) < 28 or head[:8] != b"MOFAMDL\0":
                raise RigError("%s: not a MoFA model file" % path)
            (n,) = struct.unpack_from("<I", head, 24)
            if n > 64 * 1024 * 1024:
                raise RigError("%s: config size %d is not plausible" % (path, n))
            config = json.loads(f.read(n).decode("utf-8"))
    except OSError as e:
        raise RigError("%s: %s" % (path, e.strerror or e))
    except ValueError as e:
        raise RigError("%s: config is not JSON (%s)" % (path, e))
    joints = (config.get("skeleton") or {}).get("joints") if isinstance(config, dict) else None
    if not joints:
        raise RigError("%s: the model has no skeleton in its config" % path)
    return ModelSkeleton([j["name"] for j in joints], [int(j["parent"]) for j in joints],
                         [j["offset"] for j in joints], path)


def skeleton_from_bvh(clip, source):
    return ModelSkeleton(clip.names, clip.parents, clip.offsets, source)


# --- the importer's bone turns (io_scene_gltf2/blender/imp/gltf2_blender_vnode.py)

def _nearby_signed_perm_matrix(rot):
    m = rot.to_matrix()
    x, y, z = m[0], m[1], m[2]
    a, b, c = abs(x[0]), abs(x[1]), abs(x[2])
    i = 0 if a >= b and a >= c else 1 if b >= c else 2
    x[i] = 1 if x[i] > 0 else -1
    x[(i + 1) % 3] = 0
    x[(i + 2) % 3] = 0
    a, b = abs(y[(i + 1) % 3]), abs(y[(i + 2) % 3])
    j = (i + 1) % 3 if a >= b else (i + 2) % 3
    y[j] = 1 if y[j] > 0 else -1
    y[(j + 1) % 3] = 0
    y[(j + 2) % 3] = 0
    k = 3 - i - j
    z[k] = 1 if z[k] > 0 else -1
    z[(k + 1) % 3] = 0
    z[(k + 2) % 3] = 0
    return m


HEURISTICS = ("TEMPERANCE", "FORTUNE", "BLENDER", "NONE")


def bone_turns(skel, heuristic):
    """Q_j (3x3, Blender armature space) of each joint for one importer heuristic."""
    MIN_BONE_LENGTH = 0.004
    rots = [None] * len(skel)
    for j in range(len(skel)):
        parent_rot = rots[skel.parents[j]] if skel.parents[j] >= 0 else None
        if heuristic == "BLENDER":
            rot = Quaternion((2 ** 0.5 / 2, 2 ** 0.5 / 2, 0, 0))
        elif heuristic == "NONE":
            rot = None
        else:
            locs = [C @ (skel.offsets[c] / 100.0) for c in skel.children[j]]
            locs = [v for v in locs if v.length > MIN_BONE_LENGTH]
            if locs:
                centroid = sum(locs, Vector((0.0, 0.0, 0.0)))
                rot = Vector((0.0, 1.0, 0.0)).rotation_difference(centroid)
                if heuristic == "TEMPERANCE":
                    rot = _nearby_signed_perm_matrix(rot).to_quaternion()
            else:
                rot = parent_rot
        rots[j] = rot
    return [r.to_matrix() if r is not None else Matrix.Identity(3) for r in rots]


def _angle(a, b):
    if a.length < 1e-9 or b.length < 1e-9:
        return 0.0
    return math.degrees(a.angle(b))


class ArmatureRig:
    """What both kinds of rig share: the bones (one per skeleton joint, in
    its order), their rest frames E_j (armature space) and pose-bone bases."""

    def _init_rest(self, arm_obj, skel, bones):
        self.obj, self.skel, self.bones = arm_obj, skel, bones
        self.rest = [b.matrix_local.to_3x3().normalized() for b in bones]
        self.rest_head = [b.head_local.copy() for b in bones]
        self.rest_inv = [r.transposed() for r in self.rest]
        self.rest_rel = []  # E_j^-1 E_parent
        for j, p in enumerate(skel.parents):
            self.rest_rel.append(self.rest_inv[j] @ self.rest[p] if p >= 0 else self.rest_inv[j])

    def world_rotation(self):
        return self.obj.matrix_world.to_quaternion().to_matrix()

    def bases(self, bone_rotations):
        """Pose-bone basis rotations (quaternions) of armature-space bone rotations."""
        out = []
        for j, p in enumerate(self.skel.parents):
            if p < 0:
                m = self.rest_inv[j] @ bone_rotations[j]
            else:
                m = self.rest_rel[j] @ bone_rotations[p].transposed() @ bone_rotations[j]
            out.append(m.to_quaternion())
        return out

    def root_location(self, head):
        """Pose-bone location of the root that puts its head at `head` (armature space)."""
        return self.rest_inv[0] @ (head - self.rest_head[0])


class RigMap(ArmatureRig):
    """An armature of the model's rig, as our glTF imports: bone per joint,
    the turns Q_j. Raises RigError saying what does not fit."""

    TOLERANCE_DEG = 3.0
    foreign = False

    def __init__(self, arm_obj, skel):
        bones = arm_obj.data.bones
        missing = [n for n in skel.names if n not in bones]
        if missing:
            shown = ", ".join(missing[:6]) + (", ..." if len(missing) > 6 else "")
            raise RigError("'%s' is not the model's rig: no bone for %d of its %d joints (%s)"
                           % (arm_obj.name, len(missing), len(skel), shown))
        ordered = [bones[n] for n in skel.names]
        for j, b in enumerate(ordered):
            p = skel.parents[j]
            want = skel.names[p] if p >= 0 else None
            have = b.parent.name if b.parent else None
            if p >= 0 and have != want:
                raise RigError("'%s' is not the model's rig: bone %s hangs from %s, the model's joint from %s"
                               % (arm_obj.name, b.name, have, want))
        self._init_rest(arm_obj, skel, ordered)
        best = None
        for h in HEURISTICS:
            q = bone_turns(skel, h)
            err, worst = 0.0, None
            for j in range(len(skel)):
                a = self.rest[j] @ q[j].transposed()  # the bind pose's turn of joint j
                for c in skel.children[j]:
                    if skel.offsets[c].length < 0.4:
                        continue
                    e = _angle(a @ (C @ skel.offsets[c]), self.rest_head[c] - self.rest_head[j])
                    if e > err:
                        err, worst = e, skel.names[c]
            if best is None or err < best[0]:
                best = (err, worst, h, q)
            if err < 0.05:
                break
        self.fit_error_deg, worst, self.heuristic, self.turns = best
        if self.fit_error_deg > self.TOLERANCE_DEG:
            raise RigError("'%s' has the model's bone names but not the rest pose our glTF gives it (bone %s is "
                           "%.0f degrees off under any glTF import setting)" % (arm_obj.name, worst, self.fit_error_deg))
        self.turns_inv = [q.transposed() for q in self.turns]
        self.mapped = set(range(len(skel)))

    def model_globals(self, bone_rotations, world_rot):
        """Model-frame (world, Y up) global rotations from armature-space bone rotations."""
        return [(C_INV @ world_rot @ r @ self.turns_inv[j] @ C).to_quaternion().normalized()
                for j, r in enumerate(bone_rotations)]

    def bone_rotations(self, model_globals, world_rot_inv):
        """Armature-space bone rotations (3x3) from model-frame global rotations."""
        return [world_rot_inv @ C @ g.to_matrix() @ C_INV @ self.turns[j] for j, g in enumerate(model_globals)]


class ForeignRig(ArmatureRig):
    """Any other armature, as a BVH rig whose rest pose is the armature's rest
    pose in world space (Y up, cm): `mofa retarget` carries poses between it
    and the model's rig. Every bone is a joint, depth first from one root."""

    foreign = True

    def __init__(self, arm_obj):
        roots = [b for b in arm_obj.data.bones if b.parent is None]
        if len(roots) != 1:
            raise RigError("'%s' has %d root bones; a rig for mofa needs one (parent the others to it)"
                           % (arm_obj.name, len(roots)))
        ordered, parents = [], []

        def visit(b, parent):
            ordered.append(b)
            parents.append(parent)
            me = len(ordered) - 1
            for c in b.children:
                visit(c, me)

        visit(roots[0], -1)
        mw = arm_obj.matrix_world
        world_head = [C_INV @ (mw @ b.head_local) * 100.0 for b in ordered]
        offsets = [Vector((0.0, 0.0, 0.0)) if p < 0 else world_head[j] - world_head[p] for j, p in enumerate(parents)]
        skel = ModelSkeleton([b.name for b in ordered], parents, offsets, arm_obj.name)
        skel.end_sites = [None if b.children else (C_INV @ (mw @ b.tail_local) * 100.0 - world_head[j])
                          for j, b in enumerate(ordered)]
        self._init_rest(arm_obj, skel, ordered)
        self.mapped = set(range(len(skel)))  # narrowed to what the joint map drives

    def model_globals(self, bone_rotations, world_rot):
        """World (Y up) rotations relative to the rest pose, as the rig's BVH holds them."""
        w_inv = world_rot.transposed()
        return [(C_INV @ world_rot @ r @ self.rest_inv[j] @ w_inv @ C).to_quaternion().normalized()
                for j, r in enumerate(bone_rotations)]

    def bone_rotations(self, model_globals, world_rot_inv):
        w = world_rot_inv.transposed()
        return [world_rot_inv @ C @ g.to_matrix() @ C_INV @ w @ self.rest[j] for j, g in enumerate(model_globals)]


def bvh_text(skel, frames, frame_time=0.05):
    """A BVH of `skel` (offsets in cm; end_sites where the skeleton has them):
    frames = [(root position, [local quaternion per joint])]."""
    out = ["HIERARCHY"]
    ends = getattr(skel, "end_sites", None)

    def joint(j, depth):
        pad = "\t" * depth
        out.append("%s%s %s" % (pad, "ROOT" if depth == 0 else "JOINT", skel.names[j]))
        out.append(pad + "{")
        o = skel.offsets[j] if depth else Vector((0.0, 0.0, 0.0))  # the root's position: its channels alone
        out.append("%s\tOFFSET %.6f %.6f %.6f" % (pad, o.x, o.y, o.z))
        out.append(pad + ("\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation" if depth == 0
                          else "\tCHANNELS 3 Zrotation Xrotation Yrotation"))
        for c in skel.children[j]:
            joint(c, depth + 1)
        if not skel.children[j]:
            e = ends[j] if ends and ends[j] is not None else Vector((0.0, 0.0, 0.0))
            out.append("%s\tEnd Site\n%s\t{\n%s\t\tOFFSET %.6f %.6f %.6f\n%s\t}" % (pad, pad, pad, e.x, e.y, e.z, pad))
        out.append(pad + "}")

    joint(0, 0)
    out.append("MOTION")
    out.append("Frames: %d" % len(frames))
    out.append("Frame Time: %.6f" % frame_time)
    for pos, rots in frames:
        vals = ["%.5f" % v for v in pos]
        for q in rots:
            e = q.to_matrix().to_euler("YXZ")  # R = Rz Rx Ry: Zrotation Xrotation Yrotation
            vals += ["%.6f" % math.degrees(e.z), "%.6f" % math.degrees(e.x), "%.6f" % math.degrees(e.y)]
        out.append(" ".join(vals))
    return "\n".join(out) + "\n"


def globals_from_locals(skel, local):
    g = [None] * len(local)
    for j, q in enumerate(local):
        p = skel.parents[j]
        g[j] = (g[p] @ q) if p >= 0 else q.copy()
    return g


def locals_from_globals(skel, glob):
    out = []
    for j, q in enumerate(glob):
        p = skel.parents[j]
        out.append((glob[p].inverted() @ q).normalized() if p >= 0 else q.copy())
    return out


def yaw(h):
    """Rotation about the model's +Y by h (turns +Z towards +X)."""
    return Quaternion((0.0, 1.0, 0.0), h)
