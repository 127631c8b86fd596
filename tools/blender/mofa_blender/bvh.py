# A small BVH reader for what `mofa sample --out OUT.bvh` writes: the
# model's skeleton (names, parents, offsets in cm) and every frame's root
# position (cm) and local rotations (as quaternions). No bpy here, only
# mathutils, so it also runs in Blender's bundled Python without a scene.
from mathutils import Quaternion

_AXES = {"Xrotation": (1.0, 0.0, 0.0), "Yrotation": (0.0, 1.0, 0.0), "Zrotation": (0.0, 0.0, 1.0)}


class BvhError(Exception):
    pass


class BvhClip:
    """names[j], parents[j] (-1 for the root), offsets[j] (cm), frame_time (s),
    positions[f] (root, cm), rotations[f][j] (mathutils.Quaternion, local to
    the parent as in the file; the root's is its world rotation)."""

    def __init__(self):
        self.names, self.parents, self.offsets, self.channels = [], [], [], []
        self.frame_time = 0.05
        self.positions, self.rotations = [], []

    @property
    def num_frames(self):
        return len(self.rotations)


def _tokens(text):
    for line_no, line in enumerate(text.splitlines(), 1):
        for tok in line.split():
            yield line_no, tok


def read_bvh(path):
    """The clip in `path`; BvhError naming the file and line on a problem."""
    try:
        with open(path, "r", encoding="utf-8", errors="replace") as f:
            text = f.read()
    except OSError as e:
        raise BvhError("%s: %s" % (path, e.strerror or e))
    clip = BvhClip()
    toks = _tokens(text)
    line = 0

    def nxt():
        nonlocal line
        try:
            line, tok = next(toks)
        except StopIteration:
            raise BvhError("%s: unexpected end of file" % path)
        return tok

    def number(tok):
        try:
            return float(tok)
        except ValueError:
            raise BvhError("%s:%d: expected a number, got '%s'" % (path, line, tok))

    if nxt() != "HIERARCHY":
        raise BvhError("%s:%d: not a BVH file (no HIERARCHY)" % (path, line))
    stack = []  # joint index per open brace; -2 for an End Site
    tok = nxt()
    while True:
        if tok in ("ROOT", "JOINT"):
            name = nxt()
            parent = next((j for j in reversed(stack) if j >= 0), -1) if stack else -1
            clip.names.append(name)
            clip.parents.append(parent)
            clip.offsets.append((0.0, 0.0, 0.0))
            clip.channels.append([])
            if nxt() != "{":
                raise BvhError("%s:%d: expected '{' after %s" % (path, line, name))
            stack.append(len(clip.names) - 1)
        elif tok == "End":
            nxt()  # Site
            if nxt() != "{":
                raise BvhError("%s:%d: expected '{' after End Site" % (path, line))
            stack.append(-2)
        elif tok == "OFFSET":
            v = (number(nxt()), number(nxt()), number(nxt()))
            if stack and stack[-1] >= 0:
                clip.offsets[stack[-1]] = v
        elif tok == "CHANNELS":
            n = int(number(nxt()))
            clip.channels[stack[-1]] = [nxt() for _ in range(n)]
        elif tok == "}":
            stack.pop()
        elif tok == "MOTION":
            break
        else:
            raise BvhError("%s:%d: unexpected '%s'" % (path, line, tok))
        tok = nxt()
    if nxt() != "Frames:":
        raise BvhError("%s:%d: expected 'Frames:'" % (path, line))
    frames = int(number(nxt()))
    if (nxt(), nxt()) != ("Frame", "Time:"):
        raise BvhError("%s:%d: expected 'Frame Time:'" % (path, line))
    clip.frame_time = number(nxt())
    nch = sum(len(c) for c in clip.channels)
    values = text.split("Frame Time:", 1)[1].split()[1:]
    if len(values) < frames * nch:
        raise BvhError("%s: %d frames of %d channels declared, %d values found" % (path, frames, nch, len(values)))
    try:
        values = [float(v) for v in values[: frames * nch]]
    except ValueError:
        raise BvhError("%s: a motion value is not a number" % path)
    # One quaternion per axis and degree would be slow; build each joint's
    # rotation from its channels in the file's order (BVH: the first
    # channel is the outermost rotation).
    plan = []
    for chans in clip.channels:
        plan.append([(_AXES.get(c), c) for c in chans])
    radians = 3.141592653589793 / 180.0
    for f in range(frames):
        at = f * nch
        pos = [0.0, 0.0, 0.0]
        rots = []
        for j, chans in enumerate(plan):
            q = Quaternion()
            for axis, c in chans:
                v = values[at]
                at += 1
                if axis is not None:
                    q = q @ Quaternion(axis, v * radians)
                elif j == 0:
                    pos["XYZ".index(c[0])] = v
            rots.append(q)
        clip.positions.append(tuple(pos))
        clip.rotations.append(rots)
    return clip
