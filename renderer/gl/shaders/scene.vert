// Frustum's scene vertex shader: the skeleton.  Features (renderer/gl/features) include their
// chunks at the "#pragma frustum POINT" lines and switch them with #defines (ProgramKey).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_color;
layout(location = 4) in mat4 i_model;     // per instance (locations 4-7)
layout(location = 8) in mat3 i_normal;    // per instance (locations 8-10): cofactor of model
layout(location = 11) in vec4 i_color;    // per instance: the current colour (glColor)

uniform mat4 u_view;
uniform mat3 u_view_normal;
uniform mat4 u_viewproj;  // projection * view
// WORLD_SPACE: the view is rigid, so lighting is done in world coordinates (the same numbers
// as OpenGL's eye space, rotated): no per-vertex view transform of positions or normals.

out vec3 v_eye;
#if SHADING == 2
out vec3 v_normal;
out vec4 v_color;
#elif SHADING == 0
flat out vec4 v_front;
flat out vec4 v_back;
#else
out vec4 v_front;
out vec4 v_back;
#endif

#pragma frustum vertex_pars

void main() {
    vec4 world = i_model * vec4(a_position, 1.0);
    gl_Position = u_viewproj * world;
#pragma frustum vertex_position
#if NEEDS_EYE && WORLD_SPACE
    v_eye = world.xyz / world.w;  // "eye" here means the lighting frame: world coordinates
#elif NEEDS_EYE
    vec4 eye = u_view * world;
    v_eye = eye.xyz / eye.w;
#else
    v_eye = vec3(0.0);  // nothing reads it: no positional light, local viewer or fog
#endif
#if RIGID_NORMALS
    vec3 obj_n = mat3(i_model) * a_normal;
#else
    vec3 obj_n = i_normal * a_normal;
#endif
#if WORLD_SPACE
    vec3 lit_n = obj_n;
#else
    vec3 lit_n = u_view_normal * obj_n;
#endif
    vec4 color = i_color;
#pragma frustum vertex_color
#if SHADING == 2
    v_normal = lit_n;
    v_color = color;
#else
    v_front = color;
    v_back = color;
#pragma frustum vertex_lighting
#endif
#pragma frustum vertex_end
}
