#include "marionette/render/shaders.hpp"

namespace marionette::shaders {

const char* const kLinesVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_colour;
layout(location = 2) in float a_size;
uniform mat4 u_model;
uniform mat4 u_view_projection;
out vec4 v_colour;
out vec3 v_world;
void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_colour = a_colour;
  gl_PointSize = a_size;
  gl_Position = u_view_projection * world;
}
)";

const char* const kLinesFragment = R"(#version 330 core
in vec4 v_colour;
in vec3 v_world;
uniform bool u_round_points;
uniform float u_fade_radius;  // > 0: fades out towards this distance from u_fade_centre (x, z: the grid)
uniform vec2 u_fade_centre;
out vec4 o_colour;
void main() {
  vec4 c = v_colour;
  if (u_round_points) {
    vec2 d = gl_PointCoord * 2.0 - 1.0;
    float r = dot(d, d);
    if (r > 1.0) discard;
    c.rgb *= 1.0 - 0.3 * r;  // a darker rim sets a joint apart from the bone behind it
  }
  if (u_fade_radius > 0.0) c.a *= 1.0 - smoothstep(0.4 * u_fade_radius, u_fade_radius, length(v_world.xz - u_fade_centre));
  o_colour = c;
}
)";

const char* const kSkinVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;  // bind pose
layout(location = 1) in vec3 a_normal;
layout(location = 2) in uvec4 a_joints0;  // influences 0-3 and 4-7, heaviest first
layout(location = 3) in uvec4 a_joints1;
layout(location = 4) in vec4 a_weights0;
layout(location = 5) in vec4 a_weights1;
layout(location = 6) in vec3 a_cpu_position;  // skinned on the CPU
layout(location = 7) in vec3 a_cpu_normal;

uniform samplerBuffer u_palette;
uniform int u_skinning;  // 0: skinned on the CPU, 1: linear blend, 2: dual quaternions
uniform int u_influences;
uniform bool u_stretch;  // some joint scales or shears: DQS blends the stretch too
uniform int u_shading;   // 0: lit, 1: weight colours, 2: LBS-DQS difference
uniform float u_difference_scale;  // 1 / the distance shown in full red
uniform mat4 u_model;
uniform mat4 u_view_projection;

out vec3 v_position;  // model space, for transform feedback
out vec3 v_normal;
out vec3 v_world;
out vec3 v_colour;

const int kPaletteTexels = 9;
vec4 texel(uint joint, int k) { return texelFetch(u_palette, int(joint) * kPaletteTexels + k); }
uint joint_of(int k) { return k < 4 ? a_joints0[k] : a_joints1[k - 4]; }
float weight_of(int k) { return k < 4 ? a_weights0[k] : a_weights1[k - 4]; }

// det(A) A^-T, column by column: the inverse transpose up to a positive factor, defined for any A.
mat3 cofactor(mat3 a) { return mat3(cross(a[1], a[2]), cross(a[2], a[0]), cross(a[0], a[1])); }
vec3 rotate(vec4 q, vec3 v) { return v + 2.0 * cross(q.xyz, cross(q.xyz, v) + q.w * v); }

void linear_blend(out vec3 p, out vec3 n) {
  vec4 r0 = vec4(0.0), r1 = vec4(0.0), r2 = vec4(0.0);
  for (int k = 0; k < u_influences; ++k) {
    uint j = joint_of(k);
    float w = weight_of(k);
    r0 += w * texel(j, 0);
    r1 += w * texel(j, 1);
    r2 += w * texel(j, 2);
  }
  vec4 q = vec4(a_position, 1.0);
  p = vec3(dot(r0, q), dot(r1, q), dot(r2, q));
  n = normalize(cofactor(transpose(mat3(r0.xyz, r1.xyz, r2.xyz))) * a_normal);
}

// Kavan et al. 2008, with the stretch of scaled or sheared joints blended linearly first, as the CPU does.
void dual_quaternion_blend(out vec3 p, out vec3 n) {
  vec4 pivot = texel(joint_of(0), 3);
  vec4 real = vec4(0.0), dual = vec4(0.0);
  vec3 s0 = vec3(0.0), s1 = vec3(0.0), s2 = vec3(0.0);
  for (int k = 0; k < u_influences; ++k) {
    uint j = joint_of(k);
    float w = weight_of(k);
    vec4 r = texel(j, 3);
    float signed_w = dot(r, pivot) < 0.0 ? -w : w;  // q and -q are one rotation: blend on the short arc
    real += signed_w * r;
    dual += signed_w * texel(j, 4);
    if (u_stretch) {
      s0 += w * texel(j, 5).xyz;
      s1 += w * texel(j, 6).xyz;
      s2 += w * texel(j, 7).xyz;
    }
  }
  float length_real = length(real);
  real /= length_real;
  dual /= length_real;
  vec3 t = 2.0 * (real.w * dual.xyz - dual.w * real.xyz + cross(real.xyz, dual.xyz));
  vec3 q = a_position, m = a_normal;
  if (u_stretch) {
    mat3 stretch = transpose(mat3(s0, s1, s2));
    q = stretch * q;
    m = cofactor(stretch) * m;
  }
  p = rotate(real, q) + t;
  n = normalize(rotate(real, m));
}

// Jet from a lighter blue, so that the shape still reads where the methods agree.
vec3 heat(float t) {
  t = 0.1 + 0.9 * clamp(t, 0.0, 1.0);
  return clamp(vec3(1.5 - abs(4.0 * t - 3.0), 1.5 - abs(4.0 * t - 2.0), 1.5 - abs(4.0 * t - 1.0)), 0.0, 1.0);
}

void main() {
  if (u_skinning == 1) {
    linear_blend(v_position, v_normal);
  } else if (u_skinning == 2) {
    dual_quaternion_blend(v_position, v_normal);
  } else {
    v_position = a_cpu_position;
    v_normal = a_cpu_normal;
  }
  v_colour = vec3(0.0);
  if (u_shading == 1) {
    for (int k = 0; k < u_influences; ++k) v_colour += weight_of(k) * texel(joint_of(k), 8).rgb;
  } else if (u_shading == 2) {
    vec3 linear_p, linear_n, dual_p, dual_n;
    linear_blend(linear_p, linear_n);
    dual_quaternion_blend(dual_p, dual_n);
    v_colour = heat(distance(linear_p, dual_p) * u_difference_scale);
  }
  vec4 world = u_model * vec4(v_position, 1.0);
  v_world = world.xyz;
  gl_Position = u_view_projection * world;
}
)";

const char* const kSkinFragment = R"(#version 330 core
in vec3 v_normal;
in vec3 v_world;
in vec3 v_colour;
uniform int u_shading;
uniform vec3 u_eye;
uniform vec3 u_key_light;   // unit vectors towards the lights, which follow the camera
uniform vec3 u_fill_light;
out vec4 o_colour;
void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;  // imported meshes are not always closed or consistently wound
  float key = max(dot(n, u_key_light), 0.0);
  float fill = max(dot(n, u_fill_light), 0.0);
  vec3 c;
  if (u_shading == 0) {
    vec3 h = normalize(u_key_light + normalize(u_eye - v_world));
    float ambient = mix(0.12, 0.24, 0.5 + 0.5 * n.y);  // sky above, ground below
    c = vec3(0.80, 0.69, 0.60) * (0.80 * key + 0.28 * fill + ambient) + 0.18 * pow(max(dot(n, h), 0.0), 32.0) * key;
  } else {
    c = v_colour * (0.45 + 0.55 * key + 0.15 * fill);  // colours stay readable; the light keeps the shape
  }
  o_colour = vec4(c, 1.0);
}
)";

}  // namespace marionette::shaders
