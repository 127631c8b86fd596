#version 330 core
// Linear blend skinning: each vertex moved by up to four joints' matrices
// (bind pose -> pose), weighted. Rigid joint matrices, so the normal takes
// the blended matrix's upper 3x3 as it is.
uniform mat4 u_view_projection;
uniform vec4 u_color;
layout(std140) uniform Joints {
  mat4 u_joints[256];
};
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in uvec4 a_joints;
layout(location = 3) in vec4 a_weights;
out vec3 v_normal;
out vec4 v_color;
void main() {
  mat4 skin = a_weights.x * u_joints[a_joints.x] + a_weights.y * u_joints[a_joints.y] +
              a_weights.z * u_joints[a_joints.z] + a_weights.w * u_joints[a_joints.w];
  v_normal = mat3(skin) * a_normal;
  v_color = u_color;
  gl_Position = u_view_projection * skin * vec4(a_position, 1.0);
}
