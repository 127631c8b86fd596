# Blender keys and a curve -> a `mofa sample` request; its BVH -> actions.
# Everything that fails raises GenerateError with the message the operator
# reports.
import json
import math
import os
import shutil
import subprocess
import tempfile
import time

import bpy
from mathutils import Quaternion, Vector

from . import bvh, pose, rig
from .convert import (MAX_MODEL_FRAMES, MODEL_FPS, GenerateError, TimeMap, curve_ground_points,
                      model_heading_of, path_samples)

SOURCE_KEY = "mofa_source"  # on a generated action: the action its keys came from
SHIPPED_MODEL = os.path.join("assets", "models", "mofa-cpu.mofa")


def addon_prefs(context):
    addon = context.preferences.addons.get(__package__)
    return addon.preferences if addon else None


def find_binary(context):
    prefs = addon_prefs(context)
    given = bpy.path.abspath(prefs.mofa_bin) if prefs and prefs.mofa_bin else ""
    where = "the add-on's preferences"
    if not given and os.environ.get("MOFA_BIN"):
        given, where = os.environ["MOFA_BIN"], "$MOFA_BIN"
    if given:
        if not os.path.isfile(given) or not os.access(given, os.X_OK):
            raise GenerateError("MoFA binary '%s' (from %s) is not an executable file" % (given, where))
        return os.path.abspath(given)
    found = shutil.which("mofa")
    if found:
        return found
    raise GenerateError("no MoFA binary: set its path in Edit > Preferences > Add-ons > MoFA Studio, "
                        "or $MOFA_BIN, or put `mofa` on PATH")


def find_model(context, binary):
    """(path of the model the request goes to, whether to pass --model)."""
    prefs = addon_prefs(context)
    if prefs and prefs.model_path:
        path = bpy.path.abspath(prefs.model_path)
        if not os.path.isfile(path):
            raise GenerateError("model file '%s' (from the add-on's preferences) does not exist" % path)
        return path, True
    candidates = []
    if os.environ.get("MOFA_RESOURCE_DIR"):
        candidates.append(os.path.join(os.environ["MOFA_RESOURCE_DIR"], SHIPPED_MODEL))
    d = os.path.dirname(os.path.realpath(binary))
    for _ in range(3):  # build/mofa -> <checkout>/assets/..., or an install's share dir
        candidates.append(os.path.join(d, SHIPPED_MODEL))
        d = os.path.dirname(d)
    for c in candidates:
        if os.path.isfile(c):
            return c, True  # passed on, so the skeleton read here is the model's
    return None, False


_skeleton_cache = {}


def model_skeleton(context, binary, workdir):
    model, explicit = find_model(context, binary)
    if model:
        key = (model, os.path.getmtime(model))
        if key not in _skeleton_cache:
            try:
                _skeleton_cache[key] = rig.read_model_skeleton(model)
            except rig.RigError as e:
                raise GenerateError(str(e))
        return _skeleton_cache[key], (model if explicit else None)
    # No model file found next to the binary: ask mofa for one frame, whose
    # BVH header is the model's skeleton.
    key = ("probe", binary)
    if key not in _skeleton_cache:
        req = os.path.join(workdir, "probe.json")
        with open(req, "w") as f:
            json.dump({"frames": 1, "steps": 1}, f)
        out = os.path.join(workdir, "probe.bvh")
        r = subprocess.run([binary, "sample", "--keys", req, "--out", out], capture_output=True, text=True,
                           env=mofa_env(), cwd=workdir)
        if r.returncode != 0:
            raise GenerateError("mofa sample exited with %d: %s" % (r.returncode, last_lines(r.stderr)))
        try:
            _skeleton_cache[key] = rig.skeleton_from_bvh(bvh.read_bvh(out), binary)
        except bvh.BvhError as e:
            raise GenerateError(str(e))
    return _skeleton_cache[key], None


def mofa_env():
    env = dict(os.environ)
    env.setdefault("OMP_WAIT_POLICY", "PASSIVE")  # mofa would re-execute itself to set it
    return env


def last_lines(text, n=6):
    lines = [l for l in (text or "").strip().splitlines() if l.strip()]
    return " | ".join(lines[-n:]) if lines else "(nothing on stderr)"


class Job:
    """Everything one generation needs: the request, the frames, the files."""

    def __init__(self):
        self.workdir = None
        self.commands = []  # (seed, argv, out_path)
        self.procs = []
        self.started = None


def prepare(context, arm, frames, seed, candidates, steps, path_fit=0.5, lock_feet=True):
    """Checks everything and writes the request. Returns a Job."""
    if arm is None or arm.type != "ARMATURE":
        raise GenerateError("select an armature (the active object is %s)"
                            % ("nothing" if arm is None else "'%s', a %s" % (arm.name, arm.type.lower())))
    binary = find_binary(context)
    job = Job()
    job.t0 = time.time()
    job.workdir = tempfile.mkdtemp(prefix="mofa_blender_")
    try:
        skel, model_arg = model_skeleton(context, binary, job.workdir)
        try:
            rm = rig.RigMap(arm, skel)
        except rig.RigError as ours:
            try:
                rm = rig.ForeignRig(arm)  # through mofa retarget
            except rig.RigError as e:
                raise GenerateError("%s; %s" % (ours, e))
        source = source_action(arm)
        curves = pose.ActionCurves(source)
        rot_frames, root_loc = curves.keyed(rm)
        if not rot_frames and rm.foreign:
            retarget_keys(job, binary, rm, skel, [])  # says first when the rig cannot be mapped at all
        if source is None:
            raise GenerateError("'%s' has no action: pose it and key the pose (I in the viewport, rotations) "
                                "on at least one frame" % arm.name)
        if not rot_frames:
            raise GenerateError("'%s' has no keyed poses in action '%s': key bone rotations (I in the viewport) "
                                "on at least one frame" % (arm.name, source.name))
        scene = context.scene
        fps = scene.render.fps / scene.render.fps_base
        f0 = scene.frame_start
        out = sorted(f for f in rot_frames if f < f0 or f > f0 + frames - 1)
        if out:
            raise GenerateError("%s %s outside the clip (frames %d to %d: the scene's start frame and %d frames); "
                                "make the clip longer or move the scene's start"
                                % ("a key at frame" if len(out) == 1 else "keys at frames",
                                   ", ".join(str(f) for f in out[:5]) + (" lies" if len(out) == 1 else " lie"),
                                   f0, f0 + frames - 1, frames))
        tm = TimeMap(f0, frames, fps, rot_frames.keys())
        world_rot = rm.world_rotation()

        # the keys, in the world frame (Y up, cm): the model's rig's global
        # rotations, or a foreign rig's rotations from its rest pose
        keys = []
        for f in sorted(rot_frames):
            rots, head = curves.pose(rm, f)
            g = rm.model_globals(rots, world_rot)
            root = rig.C_INV @ (arm.matrix_world @ head) * 100.0
            keys.append((f, g, root, rot_frames[f]))

        # the path
        path = []
        path_obj = getattr(scene, "mofa_path", None)
        if path_obj is not None:
            if path_obj.type != "CURVE":
                raise GenerateError("the path '%s' is a %s, not a curve" % (path_obj.name, path_obj.type.lower()))
            pts = curve_ground_points(path_obj, context.evaluated_depsgraph_get())
            if len(pts) < 2:
                raise GenerateError("the path '%s' has fewer than two points on the ground" % path_obj.name)
            samples, length = path_samples(pts, tm.frames)
            speed = length / max(1e-6, (tm.frames - 1) / MODEL_FPS)
            if speed > 8.0:
                raise GenerateError("the path '%s' is %.1f m long: %.1f m/s over %d frames, faster than a sprint; "
                                    "make the clip longer" % (path_obj.name, length, speed, frames))
            path = [(p.x * 100.0, -p.y * 100.0, model_heading_of(d)) for p, d in samples]

        # the request's frame: frame 0 at the origin, facing +Z
        if path:
            origin = Vector((path[0][0], 0.0, path[0][1]))
            h0 = path[0][2]
        else:
            f, g, root, _ = keys[0]
            origin = Vector((root.x, 0.0, root.z))
            h0 = rm.skel.heading(g[0])
        turn = rig.yaw(-h0)
        canon = [(f, [turn @ q for q in g], turn @ (root - origin), joints) for f, g, root, joints in keys]

        scale = 1.0
        if rm.foreign:
            canon, scale = retarget_keys(job, binary, rm, skel, canon)

        req_keys = []
        for f, g, root, joints in canon:
            local = rig.locals_from_globals(skel, g)
            k = {"frame": tm.key_model[f], "rotations": [[round(c, 7) for c in q] for q in local]}
            if not rm.foreign and len(joints) < len(skel):
                k["joints"] = [skel.names[j] for j in sorted(joints)]
            elif f in root_loc:
                k["root"] = [round(root.x, 4), round(root.y, 4), round(root.z, 4)]
            req_keys.append(k)
        req_path = []
        for m, (x, z, h) in enumerate(path):
            if len(path) >= 6 and m in (1, len(path) - 2):
                continue  # the curve's ends as waypoints: kept exact under the path fit
            p = turn @ Vector((x - origin.x, 0.0, z - origin.z)) * scale
            hc = math.atan2(math.sin(h - h0), math.cos(h - h0))
            req_path.append({"frame": m, "x": round(p.x, 3), "z": round(p.z, 3), "heading": round(hc, 5)})
        request = {"frames": tm.frames, "steps": steps, "seed": seed, "exact_keyframes": True,
                   "path_fit_seconds": round(path_fit, 3), "keyframes": req_keys}
        if req_path:
            request["path"] = req_path
        req_file = os.path.join(job.workdir, "request.json")
        with open(req_file, "w") as f:
            json.dump(request, f)

        job.arm, job.rigmap, job.skel, job.timemap = arm, rm, skel, tm
        job.origin, job.h0, job.source = origin, h0, source
        job.request_file, job.binary = req_file, binary
        for i in range(candidates):
            s = seed + i
            out = os.path.join(job.workdir, "seed%d.bvh" % s)
            argv = [binary, "sample", "--keys", req_file, "--out", out, "--seed", str(s)]
            if lock_feet:
                argv.append("--lock-feet")
            if model_arg:
                argv += ["--model", model_arg]
            if rm.foreign:
                argv += ["--rig", job.rig_bvh]
            job.commands.append((s, argv, out))
        return job
    except Exception:
        cleanup(job)
        raise


def retarget_keys(job, binary, rm, skel, canon):
    """A foreign rig's keys onto the model's rig with `mofa retarget` (its
    rest pose and the keys as a BVH). Returns the keys as model global
    rotations and roots, and the rigs' scale (model / foreign legs)."""
    rest = [Quaternion() for _ in range(len(rm.skel))]
    # two calibration frames: the rest pose at the origin and 100 cm along x
    frames = [((0.0, 0.0, 0.0), rest), ((100.0, 0.0, 0.0), rest)]
    for f, g, root, _ in canon:
        frames.append((tuple(root), rig.locals_from_globals(rm.skel, g)))
    job.rig_bvh = os.path.join(job.workdir, "rig.bvh")
    with open(job.rig_bvh, "w") as f:
        f.write(rig.bvh_text(rm.skel, frames))
    model_rig = os.path.join(job.workdir, "model_rig.bvh")
    with open(model_rig, "w") as f:
        f.write(rig.bvh_text(skel, [((0.0, 0.0, 0.0), [Quaternion() for _ in range(len(skel))])]))
    out = os.path.join(job.workdir, "keys_on_model.bvh")
    map_file = os.path.join(job.workdir, "map.json")
    r = subprocess.run([binary, "retarget", job.rig_bvh, "--to", model_rig, "--out", out, "--write-map", map_file],
                       capture_output=True, text=True, env=mofa_env(), cwd=job.workdir)
    if r.returncode != 0:
        why = last_lines(r.stderr).replace(job.workdir + os.sep, "")
        why = why.replace("mofa retarget: rig.bvh -> model_rig.bvh: ", "")
        why = why.split("; write the map by hand")[0]  # not an option here: mofa sample --rig finds its own
        raise GenerateError("'%s' cannot be mapped onto the model's rig (mofa retarget exited with %d: %s)"
                            % (rm.obj.name, r.returncode, why))
    try:
        clip = bvh.read_bvh(out)
        with open(map_file) as f:
            used = {v for v in json.load(f)["map"].values() if v}
    except (bvh.BvhError, OSError, ValueError, KeyError) as e:
        raise GenerateError("mofa retarget's result: %s" % e)
    if clip.names != skel.names or clip.num_frames != len(frames):
        raise GenerateError("mofa retarget's result is not the model's rig with %d frames" % len(frames))
    rm.mapped = {j for j, n in enumerate(rm.skel.names) if n in used} | {0}
    scale = (Vector(clip.positions[1]) - Vector(clip.positions[0])).length / 100.0
    if not 0.05 < scale < 20.0:
        raise GenerateError("'%s' and the model's rig differ %.2f times in leg length; is the armature "
                            "in metres?" % (rm.obj.name, 1.0 / max(scale, 1e-9)))
    keys = []
    for i, (f, _g, _root, joints) in enumerate(canon):
        g = rig.globals_from_locals(skel, clip.rotations[i + 2])
        keys.append((f, g, Vector(clip.positions[i + 2]), joints))
    return keys, scale


def source_action(arm):
    ad = arm.animation_data
    act = ad.action if ad else None
    if act is not None and act.get(SOURCE_KEY):
        src = bpy.data.actions.get(act[SOURCE_KEY])
        if src is not None:
            return src
    return act


def start(job, parallel=2):
    """Starts the mofa processes (at most `parallel` at a time; poll() starts the rest)."""
    job.started = time.time()
    job.pending = list(job.commands)
    job.procs = []
    job.parallel = max(1, parallel)
    poll(job)


def poll(job):
    """Starts what may start; True when every process has finished."""
    running = [p for p in job.procs if p[1].poll() is None]
    while job.pending and len(running) < job.parallel:
        seed, argv, out = job.pending.pop(0)
        err = open(os.path.join(job.workdir, "seed%d.stderr" % seed), "w+")
        try:
            proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=err, cwd=job.workdir, env=mofa_env())
        except OSError as e:
            err.close()
            raise GenerateError("cannot run '%s': %s" % (argv[0], e.strerror or e))
        job.procs.append((seed, proc, out, err))
        running.append(job.procs[-1])
    return not job.pending and all(p[1].poll() is not None for p in job.procs)


def cancel(job):
    for _seed, proc, _out, _err in job.procs:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    job.pending = []
    cleanup(job)


def wait(job):
    while not poll(job):
        time.sleep(0.02)


def finish(job, context):
    """Reads every result into an action; the first is put on the armature. Returns the actions."""
    try:
        for seed, proc, out, err in job.procs:
            err.seek(0)
            text = err.read()
            err.close()
            if proc.returncode != 0:
                raise GenerateError("mofa sample exited with %d: %s" % (
                    proc.returncode, last_lines(text).replace(job.workdir + os.sep, "")))
        actions = []
        for seed, proc, out, _err in job.procs:
            try:
                clip = bvh.read_bvh(out)
            except bvh.BvhError as e:
                raise GenerateError("mofa sample's result: %s" % e)
            actions.append(write_action(job, clip, seed))
        arm = job.arm
        if arm.animation_data is None:
            arm.animation_data_create()
        if job.source is not None:
            job.source.use_fake_user = True  # it keeps the keys: not lost when unassigned
        arm.animation_data.action = actions[0]
        scene = context.scene
        if scene.frame_end < job.timemap.f_end:
            scene.frame_end = job.timemap.f_end
        return actions
    finally:
        cleanup(job)


def cleanup(job):
    for p in getattr(job, "procs", []):
        try:
            p[3].close()
        except Exception:
            pass
    if job.workdir and os.path.isdir(job.workdir) and not os.environ.get("MOFA_BLENDER_KEEP"):
        shutil.rmtree(job.workdir, ignore_errors=True)


def write_action(job, clip, seed):
    rm, tm = job.rigmap, job.timemap
    skel = rm.skel  # the model's, or the foreign rig's (mofa sample --rig)
    if clip.names != skel.names:
        raise GenerateError("mofa sample's result has joints %s..., the model's skeleton %s..."
                            % (", ".join(clip.names[:3]), ", ".join(skel.names[:3])))
    back = rig.yaw(job.h0)
    arm = job.arm
    world_inv = arm.matrix_world.inverted()
    world_rot_inv = rm.world_rotation().transposed()
    n = clip.num_frames
    bases, locs = [], []
    for m in range(n):
        g = rig.globals_from_locals(skel, clip.rotations[m])
        g = [back @ q for q in g]
        bases.append(rm.bases(rm.bone_rotations(g, world_rot_inv)))
        p = back @ Vector(clip.positions[m]) + job.origin
        head = world_inv @ (rig.C @ p / 100.0)
        locs.append(rm.root_location(head))

    # onto the scene's frames
    frames = list(range(tm.f0, tm.f_end + 1))
    J = len(skel)
    rot_curves = [[] for _ in range(J)]
    loc_curve = []
    prev = [None] * J
    for f in frames:
        u = min(max(tm.model_time(f), 0.0), n - 1.0)
        i = min(int(math.floor(u)), n - 2) if n > 1 else 0
        t = u - i if n > 1 else 0.0
        i1 = min(i + 1, n - 1)
        for j in range(J):
            a, b = bases[i][j], bases[i1][j]
            if a.dot(b) < 0:
                b = -b
            q = a.slerp(b, t) if t > 1e-6 else a.copy()
            if prev[j] is not None and q.dot(prev[j]) < 0:
                q = -q
            prev[j] = q
            rot_curves[j].append(q)
        loc_curve.append(locs[i].lerp(locs[i1], t))

    name = "mofa_%s_seed%d" % (arm.name, seed)
    old = bpy.data.actions.get(name)
    if old is not None and old.get(SOURCE_KEY):
        bpy.data.actions.remove(old)  # generated again with this seed: the new one replaces it
    act = bpy.data.actions.new(name)
    act.use_fake_user = True
    act[SOURCE_KEY] = job.source.name
    act["mofa_seed"] = seed
    act["mofa_frames"] = tm.frames
    xs = [float(f) for f in frames]

    def put(path, index, values, group):
        fc = act.fcurves.new(path, index=index, action_group=group)
        fc.keyframe_points.add(len(xs))
        co = [0.0] * (2 * len(xs))
        co[0::2] = xs
        co[1::2] = values
        fc.keyframe_points.foreach_set("co", co)
        fc.keyframe_points.foreach_set("interpolation", [1] * len(xs))  # LINEAR: the model's frames
        fc.update()

    for j, bone in enumerate(rm.bones):
        if j not in rm.mapped:
            continue  # no joint of the model drives it: left to its own keys
        pb = arm.pose.bones[bone.name]
        pb.rotation_mode = "QUATERNION"
        base = 'pose.bones["%s"].' % bone.name.replace("\\", "\\\\").replace('"', '\\"')
        for c in range(4):
            put(base + "rotation_quaternion", c, [q[c] for q in rot_curves[j]], bone.name)
        if j == 0:
            for c in range(3):
                put(base + "location", c, [v[c] for v in loc_curve], bone.name)
    return act
