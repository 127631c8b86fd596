# Renders a glTF clip with Blender (Cycles) at one frame, the camera on the body:
#   blender -b --factory-startup --python tests/tools/render_gltf.py -- IN.glb OUT.png FRAME
# (how docs/images/blender_*.png were made; numpy.bool for Blender 3.4's importer).
import bpy, numpy, sys, mathutils
numpy.bool = bool
argv = sys.argv[sys.argv.index("--") + 1:]
src, out, frame = argv[0], argv[1], int(argv[2])
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=src)
sc = bpy.context.scene
sc.render.fps = 20
sc.frame_set(frame)
arm = [o for o in bpy.data.objects if o.type == 'ARMATURE'][0]
mesh = [o for o in bpy.data.objects if o.type == 'MESH'][0]
print("MOFA", arm.name, len(arm.data.bones), mesh.name, len(mesh.data.vertices), [a.name for a in bpy.data.actions])
# camera framing the armature's world bounding box at this frame
deps = bpy.context.evaluated_depsgraph_get()
ev = mesh.evaluated_get(deps)
pts = [ev.matrix_world @ v.co for v in ev.data.vertices]
lo = mathutils.Vector([min(p[i] for p in pts) for i in range(3)]); hi = mathutils.Vector([max(p[i] for p in pts) for i in range(3)])
c = (lo + hi) / 2
cam_data = bpy.data.cameras.new("cam"); cam = bpy.data.objects.new("cam", cam_data); sc.collection.objects.link(cam)
cam.location = c + mathutils.Vector((2.6, -3.4, 0.6))
cam.rotation_euler = (c - cam.location).to_track_quat('-Z', 'Y').to_euler()
sc.camera = cam
sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", 'SUN')); sun.rotation_euler = (0.8, 0.2, 0.6); sun.data.energy = 2.0; sc.collection.objects.link(sun)
bpy.ops.mesh.primitive_plane_add(size=8, location=(c.x, c.y, lo.z))
mat = bpy.data.materials.new('floor'); mat.diffuse_color = (0.25, 0.27, 0.3, 1); mat.use_nodes = True
mat.node_tree.nodes['Principled BSDF'].inputs['Base Color'].default_value = (0.2, 0.22, 0.25, 1)
bpy.context.object.data.materials.append(mat)
w = bpy.data.worlds.new("w"); sc.world = w; w.color = (0.05, 0.055, 0.06)
sc.render.engine = 'CYCLES'; sc.cycles.samples = 96; sc.cycles.use_denoising = False
sc.render.resolution_x, sc.render.resolution_y = 640, 480
sc.render.filepath = out
bpy.ops.render.render(write_still=True)
