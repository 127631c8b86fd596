# The MoFA panel for docs/blender.md, with Blender's UI under Xvfb:
#   xvfb-run -s "-screen 0 1280x720x24" blender --factory-startup --enable-event-simulate \
#     --python tools/blender/panel_screenshot.py -- RIG.glb OUT.png [STATUS.png]
# with $MOFA_BIN the mofa binary. Imports RIG.glb (a .glb of our rig: mofa
# export or mofa sample), keys two poses (frames 1 and 60), draws a curve
# to (1, 4) m, presses Generate as a user would (the modal operator: its
# progress in the status bar, saved to STATUS.png when given), then saves
# the window with the sidebar's MoFA tab at frame 60 (the tab is clicked
# with simulated events, hence --enable-event-simulate).
import math
import os
import sys

import bpy
from mathutils import Quaternion, Vector


argv = sys.argv[sys.argv.index("--") + 1:]
rig_glb, out_png = argv[0], argv[1]
status_png = argv[2] if len(argv) > 2 else None
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mofa_blender  # noqa: E402

bpy.context.preferences.view.show_splash = False
mofa_blender.register()
for o in list(bpy.data.objects):
    bpy.data.objects.remove(o)
bpy.ops.import_scene.gltf(filepath=rig_glb)
scene = bpy.context.scene
arm = next(o for o in bpy.data.objects if o.type == "ARMATURE")
bpy.context.view_layer.objects.active = arm
arm.select_set(True)
clip = arm.animation_data.action


def fc_quat(action, bone, frame):
    p = 'pose.bones["%s"].rotation_quaternion' % bone
    fcs = {fc.array_index: fc for fc in action.fcurves if fc.data_path == p}
    return Quaternion([fcs[i].evaluate(frame) if i in fcs else (1.0 if i == 0 else 0.0) for i in range(4)])


bpy.ops.mofa.new_keys()  # the imported clip's action is kept, keys go to a new one
keys = arm.animation_data.action
for f, src in ((1, 1), (60, 25)):
    for pb in arm.pose.bones:
        q = fc_quat(clip, pb.name, src)
        if f == 60 and pb.name == "UpperArm_L":
            q = q @ Quaternion((0.0, 0.0, 1.0), math.radians(40.0))
        pb.rotation_mode = "QUATERNION"
        pb.rotation_quaternion = q.normalized()
        pb.keyframe_insert("rotation_quaternion", frame=f, group=pb.name)
bpy.data.actions.remove(clip)
cu = bpy.data.curves.new("Path", "CURVE")
cu.dimensions = "3D"
cu.bevel_depth = 0.015
sp = cu.splines.new("BEZIER")
sp.bezier_points.add(1)
for bp, co in zip(sp.bezier_points, ((0.0, 0.0, 0.0), (1.0, 4.0, 0.0))):
    bp.co = co
    bp.handle_left_type = bp.handle_right_type = "VECTOR"
path = bpy.data.objects.new("Path", cu)
scene.collection.objects.link(path)
scene.mofa_path = path
scene.frame_end = 120


def view3d():
    win = bpy.context.window_manager.windows[0]
    for area in win.screen.areas:
        if area.type == "VIEW_3D":
            region = next(r for r in area.regions if r.type == "WINDOW")
            return win, area, region
    raise RuntimeError("no 3D view")


def setup():
    win, area, region = view3d()
    space = area.spaces.active
    space.show_region_ui = True
    space.shading.type = "SOLID"
    space.overlay.show_floor = True
    with bpy.context.temp_override(window=win, area=area, region=region):
        bpy.ops.mofa.generate("INVOKE_DEFAULT", frames=120, seed=1)
    bpy.app.timers.register(status_shot, first_interval=0.3)
    return None


def status_shot():
    if status_png:
        win, area, region = view3d()
        with bpy.context.temp_override(window=win):
            bpy.ops.screen.screenshot(filepath=status_png)
    bpy.app.timers.register(wait_done, first_interval=0.2)
    return None


def wait_done():
    act = arm.animation_data.action
    if act is None or not act.name.startswith("mofa"):
        if not scene.mofa.status_error:
            return 0.2
        print("MOFA_SHOT generate failed:", scene.mofa.status)
    print("MOFA_SHOT", scene.mofa.status)
    scene.frame_set(60)
    win, area, region = view3d()
    r3d = area.spaces.active.region_3d
    target, eye = Vector((0.9, 1.9, 0.6)), Vector((5.2, -2.2, 2.6))
    r3d.view_location = target
    r3d.view_rotation = (target - eye).to_track_quat("-Z", "Y")
    r3d.view_distance = (target - eye).length
    for a in win.screen.areas:
        if a.type == "DOPESHEET_EDITOR":  # the timeline: the clip's range
            with bpy.context.temp_override(window=win, area=a, region=next(r for r in a.regions if r.type == "WINDOW")):
                bpy.ops.action.view_all()
    bpy.app.timers.register(find_tab, first_interval=0.3)
    return None


# The sidebar's MoFA tab: click down the tab column until the panel draws.
_tab = {"y": None}


def find_tab():
    win, area, region = view3d()
    ui = next(r for r in area.regions if r.type == "UI")
    if _tab["y"] is not None and mofa_blender.VIEW3D_PT_mofa.drawn:
        bpy.app.timers.register(shoot, first_interval=0.3)
        return None
    _tab["y"] = ui.y + ui.height - 8 if _tab["y"] is None else _tab["y"] - 12
    if _tab["y"] < ui.y:
        print("MOFA_SHOT no MoFA tab found")
        bpy.app.timers.register(shoot, first_interval=0.1)
        return None
    mofa_blender.VIEW3D_PT_mofa.drawn = False
    x = ui.x + ui.width - 10
    win.event_simulate(type="MOUSEMOVE", value="NOTHING", x=x, y=_tab["y"])
    win.event_simulate(type="LEFTMOUSE", value="PRESS", x=x, y=_tab["y"])
    win.event_simulate(type="LEFTMOUSE", value="RELEASE", x=x, y=_tab["y"])
    for r in area.regions:
        r.tag_redraw()
    return 0.25


def shoot():
    win, area, region = view3d()
    win.event_simulate(type="MOUSEMOVE", value="NOTHING", x=area.x + 300, y=area.y + 200)
    with bpy.context.temp_override(window=win):
        bpy.ops.screen.screenshot(filepath=out_png)
    print("MOFA_SHOT saved", out_png)
    bpy.ops.wm.quit_blender()
    return None


bpy.app.timers.register(setup, first_interval=0.5)
