// The texture environment (OpenGL 2.1 tables 3.22-3.24), for an RGB or RGBA texture on unit 0.
#if TEX_PROJECTIVE
in vec4 v_texcoord;  // (s, t, r, q): divided by q per fragment
  #define TEX_LOOKUP(sampler) textureProj(sampler, v_texcoord)
  #define TEX_ST (v_texcoord.xy / v_texcoord.w)
#else
in vec2 v_texcoord;  // q is 1 everywhere (no q generation, an affine texture matrix)
  #define TEX_LOOKUP(sampler) texture(sampler, v_texcoord)
  #define TEX_ST v_texcoord
#endif
uniform sampler2D u_tex;
uniform sampler2D u_tex_tint;   // debug view "levels": each mip level one solid colour
uniform vec4 u_env_color;       // GL_TEXTURE_ENV_COLOR (Cc, Ac)
uniform vec2 u_combine_scale;   // GL_RGB_SCALE, GL_ALPHA_SCALE
uniform vec2 u_tex_size;        // level 0's size in texels

#if ENV_MODE == 5
vec4 tex_source(int s, vec4 Ct, vec4 Cf) {
    return s == 0 ? Ct : s == 1 ? u_env_color : Cf;  // texture, constant, primary, previous
}
vec3 tex_rgb_operand(int op, vec4 v) {
    return op == 0 ? v.rgb : op == 1 ? 1.0 - v.rgb : op == 2 ? vec3(v.a) : vec3(1.0 - v.a);
}
float tex_alpha_operand(int op, vec4 v) {
    return op == 0 ? v.a : 1.0 - v.a;
}
#endif
