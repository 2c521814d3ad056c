#include "render/shaders.h"

namespace imc::render::shaders {

const char* const kLitVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
layout(location = 3) in vec2 a_uv;
uniform mat4 u_view_proj;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
out vec3 v_world;
out vec3 v_normal;
out vec4 v_color;
out vec2 v_uv;
void main() {
  vec4 w = u_model * vec4(a_position, 1.0);
  v_world = w.xyz;
  v_normal = u_normal_matrix * a_normal;
  v_color = a_color;
  v_uv = a_uv;
  gl_Position = u_view_proj * w;
}
)";

const char* const kLitFragment = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
in vec4 v_color;
in vec2 v_uv;
uniform vec3 u_light_dir;      // unit, towards the light
uniform vec3 u_eye;
uniform int u_texture_mode;    // 0 vertex colour, 1 times detail texture, 2 material blend
uniform float u_uv_scale;
uniform sampler2D u_detail;
uniform sampler2D u_material0; // sand  (weight r)
uniform sampler2D u_material1; // grass (weight g)
uniform sampler2D u_material2; // rock  (weight b)
uniform sampler2D u_material3; // snow  (weight a)
uniform vec3 u_emissive;
uniform float u_alpha;
uniform vec3 u_tint;           // multiplies the vertex colour (overlays)
uniform int u_cursor_on;
uniform vec3 u_cursor_pos;
uniform float u_cursor_radius;
uniform float u_cursor_alpha;  // opacity of the disk at its centre
uniform int u_shadow_on;
uniform sampler2DShadow u_shadow_map;  // always unit 5 (shadow_map.h)
uniform mat4 u_light_view_proj;
out vec4 frag_color;
float light_visibility() {
  if (u_shadow_on == 0) return 1.0;
  vec4 lp = u_light_view_proj * vec4(v_world, 1.0);
  vec3 c = lp.xyz / lp.w * 0.5 + 0.5;
  if (c.z >= 1.0) return 1.0;
  return texture(u_shadow_map, vec3(c.xy, c.z - 0.0015));
}
void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec2 uv = v_uv * u_uv_scale;
  vec3 base = v_color.rgb * u_tint;
  float alpha = v_color.a;
  if (u_texture_mode == 1) {
    base *= texture(u_detail, uv).rgb;
  } else if (u_texture_mode == 2) {
    vec4 w = max(v_color, vec4(0.0));
    float sum = w.r + w.g + w.b + w.a;
    w = sum > 0.0 ? w / sum : vec4(0.0, 1.0, 0.0, 0.0);
    base = texture(u_material0, uv).rgb * w.r + texture(u_material1, uv).rgb * w.g +
           texture(u_material2, uv).rgb * w.b + texture(u_material3, uv).rgb * w.a;
    base *= texture(u_detail, uv * 0.25).rgb;
    alpha = 1.0;
  }
  vec3 l = normalize(u_light_dir);
  vec3 v = normalize(u_eye - v_world);
  vec3 h = normalize(l + v);
  float visibility = light_visibility();
  float diffuse = max(dot(n, l), 0.0) * visibility;
  float specular = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), 32.0) * visibility : 0.0;
  vec3 color = base * (0.35 + 0.65 * diffuse) + vec3(0.15 * specular) + u_emissive;
  if (u_cursor_on != 0) {
    float d = distance(v_world, u_cursor_pos);
    float r = u_cursor_radius;
    if (d < r) {
      // The influence falls off towards the border: strong yellow at the centre.
      float t = 1.0 - d / r;
      color = mix(color, vec3(1.0, 0.85, 0.1), u_cursor_alpha * (0.25 + 0.75 * t));
    }
    float width = max(fwidth(d) * 1.5, 1e-5);
    float ring = 1.0 - smoothstep(0.5 * width, width, abs(d - r));
    color = mix(color, vec3(1.0), ring);
  }
  frag_color = vec4(color, alpha * u_alpha);
}
)";

const char* const kSimpleVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
uniform mat4 u_view_proj;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform vec3 u_light_dir;
uniform vec3 u_emissive;
uniform vec3 u_tint;
out vec4 v_color;
void main() {
  vec3 n = normalize(u_normal_matrix * a_normal);
  float diffuse = abs(dot(n, normalize(u_light_dir)));
  v_color = vec4(a_color.rgb * u_tint * (0.35 + 0.65 * diffuse) + u_emissive, a_color.a);
  gl_Position = u_view_proj * (u_model * vec4(a_position, 1.0));
}
)";

const char* const kSimpleFragment = R"(#version 330 core
in vec4 v_color;
uniform float u_alpha;
out vec4 frag_color;
void main() { frag_color = vec4(v_color.rgb, v_color.a * u_alpha); }
)";

const char* const kUnlitVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 2) in vec4 a_color;
layout(location = 3) in vec2 a_uv;
uniform mat4 u_view_proj;
uniform mat4 u_model;
uniform float u_point_size;
out vec4 v_color;
out vec2 v_uv;
void main() {
  v_color = a_color;
  v_uv = a_uv;
  gl_PointSize = u_point_size;
  gl_Position = u_view_proj * (u_model * vec4(a_position, 1.0));
}
)";

const char* const kUnlitFragment = R"(#version 330 core
in vec4 v_color;
in vec2 v_uv;
uniform int u_use_attribute_color;  // 0: u_color only (shadows, edges)
uniform vec4 u_color;
uniform int u_use_texture;
uniform sampler2D u_image;
out vec4 frag_color;
void main() {
  vec4 c = u_use_attribute_color != 0 ? v_color * u_color : u_color;
  if (u_use_texture != 0) c *= texture(u_image, v_uv);
  frag_color = c;
}
)";

const char* const kSkyVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_view_proj;
uniform vec3 u_eye;
out vec3 v_dir;
void main() {
  v_dir = a_position;
  gl_Position = u_view_proj * vec4(u_eye + a_position, 1.0);
}
)";

const char* const kSkyFragment = R"(#version 330 core
in vec3 v_dir;
out vec4 frag_color;
void main() {
  vec3 d = normalize(v_dir);
  float az = atan(d.z, d.x);
  float hills = 0.06 + 0.035 * sin(3.0 * az + 0.7) + 0.02 * sin(7.0 * az + 2.1) + 0.01 * sin(17.0 * az);
  vec3 zenith = vec3(0.23, 0.45, 0.78);
  vec3 horizon = vec3(0.72, 0.82, 0.92);
  vec3 c = mix(horizon, zenith, clamp(d.y * 1.6, 0.0, 1.0));
  if (d.y < hills) c = mix(vec3(0.30, 0.42, 0.28), vec3(0.45, 0.55, 0.45), clamp((hills - d.y) * 4.0, 0.0, 1.0));
  frag_color = vec4(c, 1.0);
}
)";

}  // namespace imc::render::shaders
