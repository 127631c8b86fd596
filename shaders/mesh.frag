#version 330 core
// A key light from above-front, a fill from the camera, hemisphere ambient.
uniform vec3 u_light_dir;   // towards the light, world space, unit
uniform vec3 u_camera_dir;  // towards the camera, world space, unit
in vec3 v_normal;
in vec4 v_color;
out vec4 o_color;
void main() {
  vec3 n = normalize(v_normal);
  float key = max(dot(n, u_light_dir), 0.0);
  float fill = max(dot(n, u_camera_dir), 0.0);
  float sky = 0.5 + 0.5 * n.y;
  vec3 c = v_color.rgb * (0.25 + 0.15 * sky + 0.55 * key + 0.25 * fill);
  o_color = vec4(c, v_color.a);
}
