// Frustum's scene fragment shader: per-fragment (Phong) lighting, or the interpolated
// (Gouraud) / provoking-vertex (flat) colour, then OpenGL's fog.
in vec3 v_eye;
#if SHADING == 2
in vec3 v_normal;
in vec4 v_color;
#elif SHADING == 0
flat in vec4 v_front;
flat in vec4 v_back;
#else
in vec4 v_front;
in vec4 v_back;
#endif

uniform vec4 u_fog_color;
uniform vec3 u_fog;  // start, end, density
uniform vec4 u_view_z;  // the view matrix's third row: eye z of a lighting-frame point

out vec4 frag_color;

#include "lighting.glsl"

void main() {
#if SHADING == 2
  #if LIGHTING
    vec3 n = normalize(v_normal);
    #if TWO_SIDED
    if (!gl_FrontFacing) n = -n;
    #endif
    vec4 c = light_model(v_eye, n, v_color);
  #else
    vec4 c = v_color;
  #endif
#else
  #if LIGHTING && TWO_SIDED
    vec4 c = gl_FrontFacing ? v_front : v_back;
  #else
    vec4 c = v_front;
  #endif
#endif
#if FOG
  #if WORLD_SPACE
    float z = abs(dot(u_view_z, vec4(v_eye, 1.0)));  // OpenGL's fog distance: |eye z|
  #else
    float z = abs(v_eye.z);  // OpenGL's fog distance approximation: |eye z|
  #endif
  #if FOG == 1
    float f = (u_fog.y - z) / (u_fog.y - u_fog.x);
  #elif FOG == 2
    float f = exp(-u_fog.z * z);
  #else
    float f = exp(-(u_fog.z * z) * (u_fog.z * z));
  #endif
    f = clamp(f, 0.0, 1.0);
    c.rgb = mix(u_fog_color.rgb, c.rgb, f);
#endif
    frag_color = c;
}
