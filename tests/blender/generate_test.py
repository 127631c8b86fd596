# The add-on headless in Blender (tests/blender/run_test.sh runs it):
#   blender -b --factory-startup --python-exit-code 1 --python generate_test.py -- SOURCE_DIR RIG.glb
# with $MOFA_BIN the mofa binary. Imports our rig from RIG.glb (the add-on's
# register() lets Debian's 3.4 glTF importer run on numpy 1.24), keys two
# poses (frames 1 and 60), draws a Bezier curve from (0, 0) to (1, 4) m,
# runs bpy.ops.mofa.generate(frames=120, seed=1) and checks the action: at
# least 120 frames, the poses at the keyed frames within 3 degrees of the
# keys, the root ending within 10 cm of the curve's end, the body upright,
# on the ground and facing along the curve. Then two candidates, another
# rig (tests/data/characters/blender_figure.glb, through mofa retarget) and
# the failures the operator must report. Prints MOFA_TIMING and MOFA_CHECK
# lines; exits 1 when any check failed.
import math
import os
import stat
import sys
import tempfile
import time

import bpy
from mathutils import Matrix, Quaternion, Vector


argv = sys.argv[sys.argv.index("--") + 1:]
source_dir, rig_glb = argv[0], argv[1]
sys.path.insert(0, os.path.join(source_dir, "tools", "blender"))
import mofa_blender  # noqa: E402

failures = []


def check(ok, what):
    print("MOFA_CHECK %s: %s" % ("ok" if ok else "FAILED", what))
    if not ok:
        failures.append(what)


def qangle(a, b):
    d = a.normalized().inverted() @ b.normalized()
    return math.degrees(2.0 * math.atan2(Vector((d.x, d.y, d.z)).length, abs(d.w)))


def fc_quat(action, bone, frame):
    p = 'pose.bones["%s"].rotation_quaternion' % bone
    fcs = {fc.array_index: fc for fc in action.fcurves if fc.data_path == p}
    return Quaternion([fcs[i].evaluate(frame) if i in fcs else (1.0 if i == 0 else 0.0) for i in range(4)])


def fc_vec(action, bone, frame):
    p = 'pose.bones["%s"].location' % bone
    fcs = {fc.array_index: fc for fc in action.fcurves if fc.data_path == p}
    return Vector([fcs[i].evaluate(frame) if i in fcs else 0.0 for i in range(3)])


bpy.ops.wm.read_factory_settings(use_empty=True)
mofa_blender.register()
scene = bpy.context.scene  # the factory default: 24 fps, starting at frame 1

t0 = time.time()
bpy.ops.import_scene.gltf(filepath=rig_glb)
t_import = time.time() - t0
arm = next(o for o in bpy.data.objects if o.type == "ARMATURE")
bpy.context.view_layer.objects.active = arm
arm.select_set(True)
clip = arm.animation_data.action

# Two poses, as an animator would key them: frame 1 takes the clip's first
# pose, frame 60 its pose at frame 25 with the left arm raised 40 degrees.
bpy.ops.mofa.new_keys()  # the imported clip's action is kept, keys go to a new one
keys = arm.animation_data.action
bones = [pb.name for pb in arm.pose.bones]
root = arm.data.bones[0].name
poses = {}
for f, src in ((1, 1), (60, 25)):
    for pb in arm.pose.bones:
        q = fc_quat(clip, pb.name, src)
        if f == 60 and pb.name == "UpperArm_L":
            q = q @ Quaternion((0.0, 0.0, 1.0), math.radians(40.0))
        pb.rotation_mode = "QUATERNION"
        pb.rotation_quaternion = q.normalized()
        pb.keyframe_insert("rotation_quaternion", frame=f, group=pb.name)
        poses[(f, pb.name)] = q.normalized()

# The path: a Bezier curve on the ground from (0, 0) to (1, 4) m.
cu = bpy.data.curves.new("path", "CURVE")
cu.dimensions = "3D"
cu.bevel_depth = 0.01  # seen in the viewport; the path is the curve, not its tube
sp = cu.splines.new("BEZIER")
sp.bezier_points.add(1)
for bp, co in zip(sp.bezier_points, ((0.0, 0.0, 0.0), (1.0, 4.0, 0.0))):
    bp.co = co
    bp.handle_left_type = bp.handle_right_type = "VECTOR"
path = bpy.data.objects.new("path", cu)
scene.collection.objects.link(path)
scene.mofa_path = path

t0 = time.time()
result = bpy.ops.mofa.generate(frames=120, seed=1)
t_generate = time.time() - t0
print("MOFA_TIMING import %.2f s, generate %.2f s (mofa sample included), both %.2f s"
      % (t_import, t_generate, t_import + t_generate))
check(result == {"FINISHED"}, "generate finished (%s)" % result)
act = arm.animation_data.action
check(act is not None and act.name.startswith("mofa"), "a new mofa action on the armature (%s)" % (act and act.name))
lo, hi = act.frame_range
check(hi - lo + 1 >= 120, "the action spans %d frames (%g to %g), at least 120" % (hi - lo + 1, lo, hi))

# Poses at the keyed frames: every bone but the root by its local rotation;
# the root by its rotation with the heading taken out (a key without a keyed
# root location leaves the heading to the path).
rest_root = arm.data.bones[root].matrix_local.to_quaternion()
for f in (1, 60):
    worst, worst_bone = -1.0, None
    for name in bones:
        key = poses[(f, name)]
        got = fc_quat(act, name, f)
        if name == root:
            d = (rest_root @ got) @ (rest_root @ key).inverted()
            twist = Quaternion((d.w, 0.0, 0.0, d.z)).normalized()  # about world Z
            err = qangle(d @ twist.inverted(), Quaternion())
        else:
            err = qangle(got, key)
        if err > worst:
            worst, worst_bone = err, name
    check(worst < 3.0, "frame %d: every bone within %.4f degrees of its key (worst %s), under 3" % (f, worst, worst_bone))

# The root's end against the curve's end (world XY).
end = arm.matrix_world @ (arm.data.bones[root].matrix_local
                          @ (Matrix.Translation(fc_vec(act, root, hi)) @ fc_quat(act, root, hi).to_matrix().to_4x4())
                          ).translation
d = (Vector((end.x, end.y)) - Vector((1.0, 4.0))).length
check(d < 0.10, "the root ends at (%.3f, %.3f) m, %.1f cm from the curve's end (1, 4), under 10" % (end.x, end.y, d * 100))
check(keys.use_fake_user and "keys" in bpy.data.actions, "the keyed action is kept")

# The body as Blender evaluates it, every 10th frame: upright (the hips
# 0.6-1.1 m up), a foot on the ground (the lowest joint within 10 cm of it),
# facing along the curve once under way (frames 40 to 110).
pbs = arm.pose.bones
along = Vector((1.0, 4.0, 0.0)).normalized()
hips_z, lowest, facing = [], [], []
for f in range(int(lo), int(hi) + 1, 10):
    scene.frame_set(f)
    heads = [arm.matrix_world @ pb.head for pb in pbs]
    hips_z.append(heads[0].z)
    lowest.append(min(h.z for h in heads))
    left = (arm.matrix_world @ pbs["UpperLeg_L"].head) - (arm.matrix_world @ pbs["UpperLeg_R"].head)
    fwd = left.cross(Vector((0.0, 0.0, 1.0)))
    fwd.z = 0.0
    if 40 <= f <= 110:
        facing.append(math.degrees(fwd.angle(along)))
check(all(0.6 < z < 1.1 for z in hips_z), "upright: the hips %.2f to %.2f m up" % (min(hips_z), max(hips_z)))
check(all(abs(z) < 0.10 for z in lowest), "on the ground: the lowest joint %.3f to %.3f m" % (min(lowest), max(lowest)))
check(max(facing) < 45.0, "facing along the curve: %.0f degrees off at most (frames 40-110)" % max(facing))

# Candidates: further actions, the keys read from the source action again.
t0 = time.time()
bpy.ops.mofa.generate(frames=120, seed=5, candidates=2)
t_cand = time.time() - t0
made = sorted(a.name for a in bpy.data.actions if a.get("mofa_source") == "keys")
print("MOFA_TIMING 2 candidates %.2f s" % t_cand)
check(len(made) == 3 and arm.animation_data.action.name.endswith("seed5"), "candidates as actions: %s" % made)


# Another rig, through mofa retarget: the Blender-made figure of
# tests/data/characters (Rigify-style names, a T-pose), its arms keyed down
# and its legs apart, on the same curve.
before = set(bpy.data.objects)
bpy.ops.import_scene.gltf(filepath=os.path.join(source_dir, "tests", "data", "characters", "blender_figure.glb"))
fig = next(o for o in set(bpy.data.objects) - before if o.type == "ARMATURE")
bpy.context.view_layer.objects.active = fig
fig.animation_data_create()
fig_keys = bpy.data.actions.new("figure_keys")
fig.animation_data.action = fig_keys
turns = {1: {"upper_arm.L": ((0, 1, 0), 60), "upper_arm.R": ((0, 1, 0), -60), "thigh.L": ((1, 0, 0), 25),
             "thigh.R": ((1, 0, 0), -20)},
         60: {"upper_arm.L": ((0, 1, 0), 55), "upper_arm.R": ((0, 1, 0), -70), "thigh.L": ((1, 0, 0), -20),
              "thigh.R": ((1, 0, 0), 25), "forearm.L": ((0, 1, 0), 30)}}
fig_poses = {}
for f, by_bone in turns.items():
    for pb in fig.pose.bones:
        pb.rotation_mode = "QUATERNION"
        q = Quaternion()
        if pb.name in by_bone:  # a turn about a world axis, as the bone's basis at rest
            axis, deg = by_bone[pb.name]
            e = pb.bone.matrix_local.to_quaternion()
            q = e.inverted() @ Quaternion(axis, math.radians(deg)) @ e
        pb.rotation_quaternion = q
        pb.keyframe_insert("rotation_quaternion", frame=f, group=pb.name)
        fig_poses[(f, pb.name)] = q
t0 = time.time()
result = bpy.ops.mofa.generate(frames=120, seed=1)
t_fig = time.time() - t0
print("MOFA_TIMING another rig (mofa retarget, then mofa sample --rig): generate %.2f s" % t_fig)
fact = fig.animation_data.action
check(result == {"FINISHED"} and fact.name.startswith("mofa"), "another rig: a mofa action (%s)" % fact.name)
flo, fhi = fact.frame_range
check(fhi - flo + 1 >= 120, "another rig: %d frames" % (fhi - flo + 1))
fig_root = fig.data.bones[0].name
for f in (1, 60):
    worst, worst_bone = -1.0, None
    for pb in fig.pose.bones:
        if pb.name == fig_root:
            continue
        err = qangle(fc_quat(fact, pb.name, f), fig_poses[(f, pb.name)])
        if err > worst:
            worst, worst_bone = err, pb.name
    check(worst < 3.0, "another rig, frame %d: every bone but the root within %.4f degrees of its key (worst %s)"
          % (f, worst, worst_bone))
scene.frame_set(int(fhi))
end = fig.matrix_world @ fig.pose.bones[fig_root].head
d = (Vector((end.x, end.y)) - Vector((1.0, 4.0))).length
check(d < 0.10, "another rig: the root ends %.1f cm from the curve's end" % (d * 100))
bpy.context.view_layer.objects.active = arm


# The failures, each with its report.
def expect_error(what, needle, **kw):
    try:
        bpy.ops.mofa.generate(frames=120, seed=1, **kw)
        check(False, "%s: reported (it finished instead)" % what)
    except RuntimeError as e:
        msg = str(e).strip().replace("\n", " ")
        check(needle in msg, "%s: reported '%s'" % (what, msg))


mofa_bin = os.environ.get("MOFA_BIN", "")
os.environ["MOFA_BIN"] = os.path.join(tempfile.gettempdir(), "no-such-dir", "mofa")
expect_error("no binary", "is not an executable file")
os.environ["MOFA_BIN"] = mofa_bin
fail_bin = os.path.join(tempfile.mkdtemp(prefix="mofa_fail_"), "mofa")
with open(fail_bin, "w") as f:
    f.write("#!/bin/sh\necho 'model exploded: out of cheese' >&2\nexit 3\n")
os.chmod(fail_bin, os.stat(fail_bin).st_mode | stat.S_IXUSR)
os.environ["MOFA_BIN"] = fail_bin
expect_error("mofa exits non-zero", "exited with 3: model exploded: out of cheese")
os.environ["MOFA_BIN"] = mofa_bin
arm.animation_data.action = bpy.data.actions.new("empty")
expect_error("no keys", "no keyed poses")
arm.animation_data.action = keys
other = bpy.data.objects.new("other", bpy.data.armatures.new("other"))
scene.collection.objects.link(other)
bpy.context.view_layer.objects.active = other
bpy.ops.object.mode_set(mode="EDIT")
eb = other.data.edit_bones.new("Bone")
eb.tail = (0.0, 0.0, 1.0)
bpy.ops.object.mode_set(mode="OBJECT")
expect_error("a rig the model cannot map", "cannot be mapped onto the model")
bpy.context.view_layer.objects.active = path
expect_error("not an armature", "select an armature")

print("MOFA_RESULT %s" % ("ok" if not failures else "FAILED: " + "; ".join(failures)))
sys.exit(1 if failures else 0)
