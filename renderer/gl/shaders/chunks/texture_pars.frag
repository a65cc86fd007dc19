// The texture environment (OpenGL 2.1 tables 3.22-3.24), for an RGB or RGBA texture on unit 0.
uniform vec2 u_tex_size;        // level 0's size in texels
#if TEX_ARRAY
  #if TEX_PROJECTIVE
    #error "a texture array batch is not projective"
  #endif
flat in float v_layer;  // this instance's texture: a layer of the array
  #define TEX_AT(st) vec3(st, v_layer)
uniform sampler2DArray u_tex;
uniform sampler2DArray u_tex_tint;  // debug view "levels" (one layer: every lookup reads it)
#else
  #define TEX_AT(st) st
uniform sampler2D u_tex;
uniform sampler2D u_tex_tint;   // debug view "levels": each mip level one solid colour
#endif
#if TEX_PROJECTIVE
in vec4 v_texcoord;  // (s, t, r, q): divided by q per fragment
  #define TEX_ST (v_texcoord.xy / v_texcoord.w)
  #define TEX_LOOKUP_PLAIN(sampler) textureProj(sampler, v_texcoord)
#else
in vec2 v_texcoord;  // q is 1 everywhere (no q generation, an affine texture matrix)
  #define TEX_ST v_texcoord
  #define TEX_LOOKUP_PLAIN(sampler) texture(sampler, TEX_AT(v_texcoord))
#endif
#if TEX_CLAMP_S || TEX_CLAMP_T
// GL_CLAMP: the coordinate clamped to [0, 1] (the sampler clamps to the border), to the edge
// texels' centres where the filter that applies (magnify when a texel covers a pixel or more,
// else minify) is nearest; the level of detail still from the unclamped coordinate
uniform vec2 u_clamp_nearest;  // (magnification, minification within a level) is nearest
vec2 tex_clamped(vec2 st) {
    vec2 d = st * u_tex_size;
    float rho2 = max(dot(dFdx(d), dFdx(d)), dot(dFdy(d), dFdy(d)));
    float nearest = rho2 <= 1.0 ? u_clamp_nearest.x : u_clamp_nearest.y;
    vec2 lo = nearest * 0.5 / u_tex_size;
  #if TEX_CLAMP_S
    st.s = clamp(st.s, lo.s, 1.0 - lo.s);
  #endif
  #if TEX_CLAMP_T
    st.t = clamp(st.t, lo.t, 1.0 - lo.t);
  #endif
    return st;
}
  #define TEX_LOOKUP(sampler) textureGrad(sampler, TEX_AT(tex_clamped(TEX_ST)), dFdx(TEX_ST), dFdy(TEX_ST))
#else
  #define TEX_LOOKUP(sampler) TEX_LOOKUP_PLAIN(sampler)
#endif
uniform vec4 u_env_color;       // GL_TEXTURE_ENV_COLOR (Cc, Ac)
uniform vec2 u_combine_scale;   // GL_RGB_SCALE, GL_ALPHA_SCALE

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
