# The scene's frames, curve and headings in the model's terms (20 fps,
# Y-up cm): what generate.py sends and reads back.
import math

from mathutils import Vector
from mathutils.geometry import interpolate_bezier

MODEL_FPS = 20.0
MAX_MODEL_FRAMES = 2400


class GenerateError(Exception):
    """What the operator reports: every failure raises it with its message."""


# --- time: the scene's frames <-> the model's 20 fps

class TimeMap:
    """Scene frame f0 is model frame 0; each key's scene frame maps exactly
    onto its (rounded) model frame, linearly in between, so the generated
    pose at a keyed scene frame is the key itself."""

    def __init__(self, f0, scene_frames, fps, key_frames):
        self.f0, self.fps = f0, fps
        self.f_end = f0 + scene_frames - 1
        self.frames = min(MAX_MODEL_FRAMES, int(round((scene_frames - 1) * MODEL_FPS / fps)) + 1)
        self.key_model = {}
        anchors = []
        for f in sorted(key_frames):
            m = min(self.frames - 1, int(round((f - f0) * MODEL_FPS / fps)))
            if anchors and anchors[-1][0] == m:
                raise GenerateError("keys at frames %d and %d are less than 1/20 s apart: the model has one "
                                    "frame every 1/20 s (%.2g scene frames)" % (anchors[-1][1], f, fps / MODEL_FPS))
            anchors.append((m, float(f)))
            self.key_model[f] = m
        if not anchors or anchors[0][0] > 0:
            anchors.insert(0, (0, float(f0)))
        if anchors[-1][0] < self.frames - 1:
            anchors.append((self.frames - 1, float(max(self.f_end, anchors[-1][1] + 1))))
        self.anchors = anchors
        self.f_end = max(self.f_end, int(math.ceil(anchors[-1][1])))

    def model_time(self, f):
        """Model frame (float) shown at scene frame f."""
        a = self.anchors
        if f <= a[0][1]:
            return a[0][0] + (f - a[0][1]) * MODEL_FPS / self.fps
        for (m0, f0), (m1, f1) in zip(a, a[1:]):
            if f <= f1:
                return m0 + (m1 - m0) * (f - f0) / (f1 - f0)
        return a[-1][0] + (f - a[-1][1]) * MODEL_FPS / self.fps


# --- the path

def curve_ground_points(obj, depsgraph):
    """The curve's first spline in world space, in order, as ground points (X, Y):
    Bezier segments sampled, poly points as they are, NURBS through the
    evaluated curve (or its control points when it has a bevel)."""
    data = obj.data
    if not data.splines:
        return []
    sp = data.splines[0]
    mw = obj.matrix_world
    pts3 = []
    if sp.type == "BEZIER":
        bp = list(sp.bezier_points)
        segs = list(zip(bp, bp[1:])) + ([(bp[-1], bp[0])] if sp.use_cyclic_u and len(bp) > 1 else [])
        for a, b in segs:
            seg = interpolate_bezier(a.co, a.handle_right, b.handle_left, b.co, 33)
            pts3.extend(seg if not pts3 else seg[1:])
        if not segs and bp:
            pts3 = [bp[0].co]
    elif sp.type == "NURBS" and not (data.bevel_depth or data.extrude or data.bevel_object):
        ev = obj.evaluated_get(depsgraph)
        mesh = ev.to_mesh()
        try:
            edges = {tuple(sorted(e.vertices)) for e in mesh.edges}
            verts = [v.co.copy() for v in mesh.vertices]
            count = 1 if verts else 0
            while count < len(verts) and (count - 1, count) in edges:  # the first spline's run
                count += 1
            pts3 = verts[:count]
            mw = ev.matrix_world
        finally:
            ev.to_mesh_clear()
    else:
        pts3 = [p.co.xyz for p in sp.points]
        if sp.use_cyclic_u and pts3:
            pts3.append(pts3[0])
    pts = []
    for v in pts3:
        w = mw @ Vector(v)
        if not pts or (Vector((w.x, w.y)) - pts[-1]).length > 1e-5:
            pts.append(Vector((w.x, w.y)))
    return pts


def path_samples(pts, frames):
    """[(X, Y, dX, dY)] at each model frame, the curve walked at constant speed."""
    seg = [(pts[i + 1] - pts[i]).length for i in range(len(pts) - 1)]
    total = sum(seg)
    out = []
    i, acc = 0, 0.0
    for m in range(frames):
        s = total * m / max(1, frames - 1)
        while i < len(seg) - 1 and acc + seg[i] < s:
            acc += seg[i]
            i += 1
        t = 0.0 if seg[i] <= 0 else min(1.0, max(0.0, (s - acc) / seg[i]))
        p = pts[i].lerp(pts[i + 1], t)
        out.append((p, (pts[i + 1] - pts[i])))
    return out, total


def model_heading_of(direction):
    """Heading (0 faces +Z) of a Blender ground direction (X, Y)."""
    return math.atan2(direction.x, -direction.y)


# --- the job
