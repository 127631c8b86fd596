# An armature's pose at a frame of an action, from the action's fcurves
# (forward kinematics in Python, so any action can be read without
# assigning it or changing the scene's frame). Constraints and drivers are
# not evaluated: keys are what the model gets.
from mathutils import Euler, Matrix, Quaternion, Vector

ROTATION_PATHS = ("rotation_quaternion", "rotation_euler", "rotation_axis_angle")


def bone_of_path(data_path):
    """('Hips', 'rotation_quaternion') of 'pose.bones["Hips"].rotation_quaternion', else None."""
    if not data_path.startswith('pose.bones["'):
        return None
    end = data_path.find('"]', 12)
    if end < 0:
        return None
    name = data_path[12:end].replace('\\"', '"').replace("\\\\", "\\")
    prop = data_path[end + 3:] if data_path[end + 2:end + 3] == "." else ""
    return name, prop


class ActionCurves:
    def __init__(self, action):
        self.action = action
        self.curves = {}
        if action is not None:
            for fc in action.fcurves:
                self.curves[(fc.data_path, fc.array_index)] = fc

    def value(self, path, index, default):
        fc = self.curves.get((path, index))
        return fc.evaluate(self._frame) if fc is not None else default

    def keyed(self, rigmap):
        """{frame: set of joints with a rotation key there}, {frames with a root location key}."""
        names = rigmap.skel.index
        rot_frames, root_loc = {}, set()
        for (path, _i), fc in self.curves.items():
            bp = bone_of_path(path)
            if bp is None or bp[0] not in names:
                continue
            j = names[bp[0]]
            mode = rigmap.obj.pose.bones[bp[0]].rotation_mode
            want = ("rotation_quaternion" if mode == "QUATERNION" else
                    "rotation_axis_angle" if mode == "AXIS_ANGLE" else "rotation_euler")
            if bp[1] == want:
                for kp in fc.keyframe_points:
                    rot_frames.setdefault(int(round(kp.co.x)), set()).add(j)
            elif bp[1] == "location" and j == 0:
                for kp in fc.keyframe_points:
                    root_loc.add(int(round(kp.co.x)))
        return rot_frames, root_loc

    def pose(self, rigmap, frame):
        """Armature-space bone rotations (3x3) and the root's head at `frame`."""
        self._frame = frame
        rots, heads = [], []
        mats = [None] * len(rigmap.bones)
        for j, bone in enumerate(rigmap.bones):
            pb = rigmap.obj.pose.bones[bone.name]
            base = 'pose.bones["%s"].' % bone.name.replace("\\", "\\\\").replace('"', '\\"')
            loc = Vector([self.value(base + "location", i, pb.location[i]) for i in range(3)])
            mode = pb.rotation_mode
            if mode == "QUATERNION":
                r = Quaternion([self.value(base + "rotation_quaternion", i, pb.rotation_quaternion[i])
                                for i in range(4)])
                r = r.normalized() if r.magnitude > 1e-9 else Quaternion()
                rm = r.to_matrix()
            elif mode == "AXIS_ANGLE":
                a = [self.value(base + "rotation_axis_angle", i, pb.rotation_axis_angle[i]) for i in range(4)]
                axis = Vector(a[1:])
                rm = Quaternion(axis.normalized(), a[0]).to_matrix() if axis.length > 1e-9 else Matrix.Identity(3)
            else:
                rm = Euler([self.value(base + "rotation_euler", i, pb.rotation_euler[i]) for i in range(3)],
                           mode).to_matrix()
            basis = Matrix.Translation(loc) @ rm.to_4x4()
            p = rigmap.skel.parents[j]
            if p < 0:
                m = bone.matrix_local @ basis
            else:
                m = mats[p] @ rigmap.bones[p].matrix_local.inverted() @ bone.matrix_local @ basis
            mats[j] = m
            rots.append(m.to_3x3().normalized())
        return rots, mats[0].translation.copy()
