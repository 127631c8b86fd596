# Makes the foreign character fixture: a rigged, skinned figure of Blender's
# own making (Rigify-style bone names, a T-pose, Blender's bone rolls, a
# skin-modifier mesh weighted by bone heat), exported as FBX and as glTF.
# Run from the repository root:
#   blender -b --factory-startup --python tests/tools/make_character.py
# Writes tests/data/characters/blender_figure.{fbx,glb}; commit what it makes.
import os

import bpy
import numpy

numpy.bool = bool  # Debian's Blender 3.4 glTF exporter still uses it

OUT = os.path.join(os.getcwd(), "tests", "data", "characters")
os.makedirs(OUT, exist_ok=True)
bpy.ops.wm.read_factory_settings(use_empty=True)

# Bones: name, parent, head, tail (metres, Z up, facing -Y, left = +X).
BONES = [
    ("pelvis", None, (0, 0, 0.95), (0, 0, 1.05)),
    ("spine", "pelvis", (0, 0, 1.05), (0, 0.01, 1.25)),
    ("chest", "spine", (0, 0.01, 1.25), (0, 0, 1.45)),
    ("neck", "chest", (0, 0, 1.45), (0, -0.01, 1.55)),
    ("head", "neck", (0, -0.01, 1.55), (0, -0.01, 1.76)),
]
for side, x in (("L", 1.0), ("R", -1.0)):
    BONES += [
        (f"shoulder.{side}", "chest", (0.02 * x, 0, 1.42), (0.17 * x, 0, 1.42)),
        (f"upper_arm.{side}", f"shoulder.{side}", (0.17 * x, 0, 1.42), (0.45 * x, 0.01, 1.42)),
        (f"forearm.{side}", f"upper_arm.{side}", (0.45 * x, 0.01, 1.42), (0.70 * x, 0, 1.42)),
        (f"hand.{side}", f"forearm.{side}", (0.70 * x, 0, 1.42), (0.80 * x, 0, 1.42)),
        (f"thigh.{side}", "pelvis", (0.09 * x, 0, 0.95), (0.10 * x, -0.01, 0.52)),
        (f"shin.{side}", f"thigh.{side}", (0.10 * x, -0.01, 0.52), (0.10 * x, 0.02, 0.09)),
        (f"foot.{side}", f"shin.{side}", (0.10 * x, 0.02, 0.09), (0.10 * x, -0.12, 0.02)),
        (f"toe.{side}", f"foot.{side}", (0.10 * x, -0.12, 0.02), (0.10 * x, -0.19, 0.02)),
    ]
# Skin radii at each bone's head and tail (metres).
RADII = {"pelvis": 0.12, "spine": 0.12, "chest": 0.13, "neck": 0.05, "head": 0.09, "shoulder": 0.06,
         "upper_arm": 0.05, "forearm": 0.04, "hand": 0.03, "thigh": 0.08, "shin": 0.055, "foot": 0.04,
         "toe": 0.03}

arm_data = bpy.data.armatures.new("FigureRig")
rig = bpy.data.objects.new("FigureRig", arm_data)
bpy.context.scene.collection.objects.link(rig)
bpy.context.view_layer.objects.active = rig
bpy.ops.object.mode_set(mode="EDIT")
for name, parent, head, tail in BONES:
    b = arm_data.edit_bones.new(name)
    b.head, b.tail = head, tail
    b.roll = 0.3 if name.startswith(("upper_arm", "forearm")) else 0.0  # frames of its own
    if parent:
        b.parent = arm_data.edit_bones[parent]
        b.use_connect = tuple(arm_data.edit_bones[parent].tail) == tuple(head)
bpy.ops.object.mode_set(mode="OBJECT")

# The body: one vertex per bone end, edges along the bones, a skin modifier
# and a subdivision, applied.
verts, edges, radius, index = [], [], [], {}
def vertex(p, r):
    key = tuple(round(c, 4) for c in p)
    if key not in index:
        index[key] = len(verts)
        verts.append(p)
        radius.append(r)
    return index[key]
for name, parent, head, tail in BONES:
    r = RADII[name.split(".")[0]]
    a, b = vertex(head, r), vertex(tail, r * 0.85)
    edges.append((a, b))
    if parent:  # join to the parent's nearest end (shoulders, hips)
        _, _, ph, pt = next(x for x in BONES if x[0] == parent)
        edges.append((vertex(pt, RADII[parent.split(".")[0]] * 0.85) if name.startswith(("shoulder", "neck"))
                      else vertex(ph, RADII[parent.split(".")[0]]), a))
edges = [e for e in edges if e[0] != e[1]]
mesh = bpy.data.meshes.new("FigureBody")
mesh.from_pydata(verts, edges, [])
body = bpy.data.objects.new("FigureBody", mesh)
bpy.context.scene.collection.objects.link(body)
body.modifiers.new("skin", "SKIN")
for v, r in zip(mesh.skin_vertices[0].data, radius):
    v.radius = (r, r)
mesh.skin_vertices[0].data[0].use_root = True
sub = body.modifiers.new("subsurf", "SUBSURF")
sub.levels = 1
bpy.context.view_layer.objects.active = body
for m in list(body.modifiers):
    bpy.ops.object.modifier_apply(modifier=m.name)
for poly in body.data.polygons:
    poly.use_smooth = True

# Bone-heat weights, as an artist would parent it.
bpy.ops.object.select_all(action="DESELECT")
body.select_set(True)
rig.select_set(True)
bpy.context.view_layer.objects.active = rig
bpy.ops.object.parent_set(type="ARMATURE_AUTO")
unweighted = sum(1 for v in body.data.vertices if not v.groups)
print("figure: %d vertices, %d faces, %d bones, %d unweighted" %
      (len(body.data.vertices), len(body.data.polygons), len(arm_data.bones), unweighted))

bpy.ops.object.select_all(action="SELECT")
bpy.ops.export_scene.fbx(filepath=os.path.join(OUT, "blender_figure.fbx"), add_leaf_bones=False,
                         bake_anim=False, object_types={"ARMATURE", "MESH"})
bpy.ops.export_scene.gltf(filepath=os.path.join(OUT, "blender_figure.glb"), export_format="GLB",
                          export_animations=False)
