// Frustum's scene fragment shader: the skeleton.  The colour c goes through the features'
// chunks in the fixed-function order: lighting (Phong), texture environment, fog.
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

out vec4 frag_color;

#pragma frustum fragment_pars

void main() {
#if SHADING == 2
    vec4 c = v_color;
#else
    vec4 c = v_front;
#endif
#pragma frustum fragment_lighting
#pragma frustum fragment_texture
#pragma frustum fragment_fog
    frag_color = c;
}
