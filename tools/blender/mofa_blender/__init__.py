# MoFA Studio in Blender: key poses on our rig, draw a curve, and get the
# motion back from `mofa sample` as an action (docs/blender.md).
bl_info = {
    "name": "MoFA Studio",
    "author": "MoFA Studio",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "3D View > Sidebar (N) > MoFA",
    "description": "Generate motion between keyed poses along a curve with the MoFA model (mofa sample)",
    "category": "Animation",
}

import os
import textwrap
import time

import bpy
from bpy.props import BoolProperty, FloatProperty, IntProperty, PointerProperty, StringProperty

from . import generate, pose

_pending_jobs = []  # the modal operator's jobs, cancelled on unregister


class MofaPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    mofa_bin: StringProperty(
        name="mofa binary", subtype="FILE_PATH",
        description="The `mofa` command (build/mofa of a MoFA Studio checkout). Empty: $MOFA_BIN, else PATH")
    model_path: StringProperty(
        name="Model", subtype="FILE_PATH",
        description="A .mofa model file. Empty: mofa's shipped model (assets/models/mofa-cpu.mofa)")

    def draw(self, context):
        col = self.layout.column()
        col.prop(self, "mofa_bin")
        col.prop(self, "model_path")
        try:
            col.label(text="Using: " + generate.find_binary(context), icon="CHECKMARK")
        except generate.GenerateError as e:
            col.label(text=str(e), icon="ERROR")


def _curve_only(_self, obj):
    return obj.type == "CURVE"


class MofaSettings(bpy.types.PropertyGroup):
    frames: IntProperty(name="Frames", default=120, min=1, max=20000,
                        description="Length of the generated clip in the scene's frames, from its start frame")
    seed: IntProperty(name="Seed", default=1, min=0, description="Noise seed: same keys, path and seed, same motion")
    candidates: IntProperty(name="Candidates", default=1, min=1, max=16,
                            description="Clips to make (seeds seed, seed + 1, ...), each its own action")
    steps: IntProperty(name="Steps", default=35, min=1, max=1000, description="Sampler steps")
    path_fit: FloatProperty(name="Path Fit", default=0.5, min=0.0, max=5.0, subtype="TIME_ABSOLUTE", unit="TIME_ABSOLUTE",
                            description="Follow the curve at time scales above this many seconds, the gait's own "
                                        "sway kept (0: the root exactly on the curve on every frame)")
    lock_feet: BoolProperty(name="Lock Feet", default=True,
                            description="Hold each foot still while the model says it is down (leg IK), as the "
                                        "editor does by default")
    status: StringProperty(name="Status", default="")
    status_error: BoolProperty(name="Status is an error", default=False)


class MOFA_OT_generate(bpy.types.Operator):
    """Generate motion through the active armature's keyed poses along the path curve (mofa sample)"""
    bl_idname = "mofa.generate"
    bl_label = "Generate"
    bl_options = {"REGISTER", "UNDO"}

    frames: IntProperty(name="Frames", default=120, min=1, max=20000,
                        description="Length of the clip in the scene's frames, from the scene's start frame")
    seed: IntProperty(name="Seed", default=1, min=0)
    candidates: IntProperty(name="Candidates", default=1, min=1, max=16)
    steps: IntProperty(name="Steps", default=35, min=1, max=1000)
    path_fit: FloatProperty(name="Path Fit", default=0.5, min=0.0, max=5.0,
                            description="Seconds above which the root follows the curve (0: exactly on every frame)")
    lock_feet: BoolProperty(name="Lock Feet", default=True)

    _timer = None
    _job = None

    def _prepare(self, context):
        job = generate.prepare(context, context.active_object, self.frames, self.seed, self.candidates, self.steps,
                               self.path_fit, self.lock_feet)
        generate.start(job, parallel=max(1, min(self.candidates, (os.cpu_count() or 2) // 2)))
        return job

    def _done(self, context, job):
        actions = generate.finish(job, context)
        took = time.time() - job.t0  # prepare (and mofa retarget for another rig) included
        names = ", ".join(a.name for a in actions)
        msg = "MoFA: %s, frames %d to %d (%d model frames), %.1f s" % (
            names, job.timemap.f0, job.timemap.f_end, job.timemap.frames, took)
        context.scene.mofa.status = "%s in %.1f s" % (actions[0].name if len(actions) == 1 else
                                                      "%d candidates" % len(actions), took)
        context.scene.mofa.status_error = False
        self.report({"INFO"}, msg)

    def _fail(self, context, e):
        context.scene.mofa.status, context.scene.mofa.status_error = "MoFA: " + str(e), True
        self.report({"ERROR"}, "MoFA: " + str(e))

    def execute(self, context):
        try:
            job = self._prepare(context)
            generate.wait(job)
            self._done(context, job)
        except generate.GenerateError as e:
            self._fail(context, e)
            return {"CANCELLED"}
        return {"FINISHED"}

    def invoke(self, context, event):
        try:
            self._job = self._prepare(context)
        except generate.GenerateError as e:
            self._fail(context, e)
            return {"CANCELLED"}
        _pending_jobs.append(self._job)
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        wm.progress_begin(0, max(1, len(self._job.commands)))
        self._status(context)
        return {"RUNNING_MODAL"}

    def _status(self, context):
        job = self._job
        done = sum(1 for p in job.procs if p[1].poll() is not None)
        text = "MoFA: sampling %d model frames, %d/%d done, %.1f s (Esc cancels)" % (
            job.timemap.frames, done, len(job.commands), time.time() - job.started)
        if context.workspace:
            context.workspace.status_text_set(text)
        context.window_manager.progress_update(done)

    def _end(self, context):
        wm = context.window_manager
        if self._timer:
            wm.event_timer_remove(self._timer)
            self._timer = None
        wm.progress_end()
        if context.workspace:
            context.workspace.status_text_set(None)
        if self._job in _pending_jobs:
            _pending_jobs.remove(self._job)
        for area in context.screen.areas if context.screen else []:
            area.tag_redraw()

    def modal(self, context, event):
        if event.type == "ESC":
            generate.cancel(self._job)
            self._end(context)
            context.scene.mofa.status, context.scene.mofa.status_error = "MoFA: cancelled", False
            self.report({"WARNING"}, "MoFA: cancelled")
            return {"CANCELLED"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        try:
            finished = generate.poll(self._job)
            self._status(context)
            if not finished:
                return {"RUNNING_MODAL"}
            self._end(context)
            self._done(context, self._job)
        except generate.GenerateError as e:
            generate.cancel(self._job)
            self._end(context)
            self._fail(context, e)
            return {"CANCELLED"}
        return {"FINISHED"}


class MOFA_OT_use_action(bpy.types.Operator):
    """Play this action on the active armature"""
    bl_idname = "mofa.use_action"
    bl_label = "Use Action"
    bl_options = {"REGISTER", "UNDO"}

    action: StringProperty()

    def execute(self, context):
        arm = context.active_object
        act = bpy.data.actions.get(self.action)
        if arm is None or arm.type != "ARMATURE" or act is None:
            self.report({"ERROR"}, "MoFA: no armature or no action '%s'" % self.action)
            return {"CANCELLED"}
        if arm.animation_data is None:
            arm.animation_data_create()
        cur = arm.animation_data.action
        if cur is not None and not cur.get(generate.SOURCE_KEY):
            cur.use_fake_user = True  # the keys stay when another action is shown
        arm.animation_data.action = act
        return {"FINISHED"}


class MOFA_OT_new_keys(bpy.types.Operator):
    """Start an empty action for keys on the active armature (the one it has is kept)"""
    bl_idname = "mofa.new_keys"
    bl_label = "New Keys Action"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        arm = context.active_object
        if arm is None or arm.type != "ARMATURE":
            self.report({"ERROR"}, "MoFA: select an armature")
            return {"CANCELLED"}
        if arm.animation_data is None:
            arm.animation_data_create()
        cur = arm.animation_data.action
        if cur is not None:
            cur.use_fake_user = True
        arm.animation_data.action = bpy.data.actions.new("keys")
        self.report({"INFO"}, "MoFA: keys go to action '%s'%s" % (
            arm.animation_data.action.name, " ('%s' is kept)" % cur.name if cur else ""))
        return {"FINISHED"}


def _key_summary(arm):
    src = generate.source_action(arm)
    if src is None:
        return None, []
    frames = set()
    for fc in src.fcurves:
        bp = pose.bone_of_path(fc.data_path)
        if bp and bp[1] in pose.ROTATION_PATHS:
            frames.update(int(round(k.co.x)) for k in fc.keyframe_points)
    return src, sorted(frames)


class VIEW3D_PT_mofa(bpy.types.Panel):
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "MoFA"
    bl_label = "MoFA Studio"
    drawn = False  # set on every draw (tools/blender/panel_screenshot.py finds the tab by it)

    def draw(self, context):
        VIEW3D_PT_mofa.drawn = True
        layout = self.layout
        scene = context.scene
        s = scene.mofa
        arm = context.active_object
        if arm is None or arm.type != "ARMATURE":
            layout.label(text="Select an armature", icon="INFO")
        else:
            layout.label(text=arm.name, icon="ARMATURE_DATA")
            src, frames = _key_summary(arm)
            if src is None:
                layout.label(text="No action: key a pose (I)", icon="ERROR")
            else:
                shown = ", ".join(str(f) for f in frames[:8]) + (", ..." if len(frames) > 8 else "")
                box = layout.box()
                box.label(text="Keys: %s" % src.name, icon="KEYFRAME")
                box.label(text="%d keyed frame%s: %s" % (len(frames), "" if len(frames) == 1 else "s", shown or "-"))
                fps = scene.render.fps / scene.render.fps_base
                model = [round((f - scene.frame_start) * generate.MODEL_FPS / fps) for f in frames]
                if any(a == b for a, b in zip(model, model[1:])):
                    warn = box.column(align=True)
                    warn.alert = True
                    warn.label(text="Keys closer than 1/20 s (an", icon="ERROR")
                    warn.label(text="imported clip?): start new keys", icon="BLANK1")
            layout.operator(MOFA_OT_new_keys.bl_idname, icon="ADD")
        layout.prop(scene, "mofa_path", icon="CURVE_BEZCURVE")
        col = layout.column(align=True)
        col.prop(s, "frames")
        col.prop(s, "seed")
        col.prop(s, "candidates")
        col.prop(s, "steps")
        col.prop(s, "path_fit")
        col.prop(s, "lock_feet")
        op = layout.operator(MOFA_OT_generate.bl_idname, text="Generate", icon="PLAY")
        op.frames, op.seed, op.candidates, op.steps, op.path_fit = s.frames, s.seed, s.candidates, s.steps, s.path_fit
        op.lock_feet = s.lock_feet
        if arm is not None and arm.type == "ARMATURE":
            src = generate.source_action(arm)
            results = [a for a in bpy.data.actions if src is not None and a.get(generate.SOURCE_KEY) == src.name]
            if results:
                cur = arm.animation_data.action if arm.animation_data else None
                box = layout.box()
                box.label(text="Results", icon="ACTION")
                for a in [src] + results:
                    row = box.row()
                    label = a.name if a is not src else a.name + " (the keys)"
                    o = row.operator(MOFA_OT_use_action.bl_idname, text=label,
                                     icon="RADIOBUT_ON" if a == cur else "RADIOBUT_OFF", depress=a == cur)
                    o.action = a.name
        if s.status:
            col = layout.column(align=True)
            col.alert = s.status_error
            width = max(16, int((context.region.width - 50) / 8.5)) if context.region else 40
            for i, line in enumerate(textwrap.wrap(s.status, width) or [""]):
                col.label(text=line, icon=("ERROR" if s.status_error else "INFO") if i == 0 else "BLANK1")


classes = (MofaPreferences, MofaSettings, MOFA_OT_generate, MOFA_OT_use_action, MOFA_OT_new_keys, VIEW3D_PT_mofa)


def _numpy_bool_for_gltf():
    # Debian's Blender 3.4 glTF importer still uses numpy.bool, which numpy
    # 1.24 removed (File > Import > glTF fails with "module 'numpy' has no
    # attribute 'bool'"); it was an alias of bool.
    try:
        import numpy
        if "bool" not in numpy.__dict__:
            numpy.bool = bool
    except ImportError:
        pass


def register():
    _numpy_bool_for_gltf()
    for c in classes:
        bpy.utils.register_class(c)
    bpy.types.Scene.mofa = PointerProperty(type=MofaSettings)
    bpy.types.Scene.mofa_path = PointerProperty(
        type=bpy.types.Object, name="Path", poll=_curve_only,
        description="The root's path: a curve walked at constant speed over the clip (optional)")


def unregister():
    for job in list(_pending_jobs):
        generate.cancel(job)
    _pending_jobs.clear()
    del bpy.types.Scene.mofa_path
    del bpy.types.Scene.mofa
    for c in reversed(classes):
        bpy.utils.unregister_class(c)
