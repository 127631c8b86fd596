#version 330 core
// Instanced, flat-shaded meshes (bones, joints, markers): one model matrix
// and colour per instance.
uniform mat4 u_view_projection;
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 i_model0;
layout(location = 3) in vec4 i_model1;
layout(location = 4) in vec4 i_model2;
layout(location = 5) in vec4 i_model3;
layout(location = 6) in vec4 i_color;
out vec3 v_normal;
out vec4 v_color;
void main() {
  mat4 model = mat4(i_model0, i_model1, i_model2, i_model3);
  // Instances are scaled non-uniformly (a bone is long and thin): normals
  // go through the inverse transpose.
  v_normal = transpose(inverse(mat3(model))) * a_normal;
  v_color = i_color;
  gl_Position = u_view_projection * model * vec4(a_position, 1.0);
}
