    {
#if TEX_ARRAY
        v_layer = i_layer;
#endif
        vec4 tex_obj = vec4(a_position, 1.0);
#if TEX_HAS_UV
        vec4 tc = vec4(a_uv, 0.0, 1.0);
#else
        vec4 tc = vec4(0.0, 0.0, 0.0, 1.0);  // the current texture coordinate's default
#endif
#if TEX_EYE
        vec4 tex_eye = u_view * world;
#endif
#if TEXGEN_S == 3 || TEXGEN_T == 3
        // GL_SPHERE_MAP: r = u - 2 n (n . u), m = 2 sqrt(rx^2 + ry^2 + (rz + 1)^2)
  #if WORLD_SPACE
        vec3 tex_n = normalize(u_view_normal * lit_n);
  #else
        vec3 tex_n = normalize(lit_n);
  #endif
        vec3 tex_u = normalize(tex_eye.xyz);
        vec3 tex_r = tex_u - 2.0 * dot(tex_n, tex_u) * tex_n;
        float tex_m = 2.0 * sqrt(tex_r.x * tex_r.x + tex_r.y * tex_r.y + (tex_r.z + 1.0) * (tex_r.z + 1.0));
        vec2 tex_sphere = tex_r.xy / tex_m + 0.5;
#endif
#if TEX_OWN
  #define TEX_EYE_POINT tex_obj  /* planes given at the geometry's own modelview */
#else
  #define TEX_EYE_POINT tex_eye
#endif
#if TEXGEN_S == 1
        tc.s = dot(u_object_plane[0], tex_obj);
#elif TEXGEN_S == 2
        tc.s = dot(u_eye_plane[0], TEX_EYE_POINT);
#elif TEXGEN_S == 3
        tc.s = tex_sphere.x;
#endif
#if TEXGEN_T == 1
        tc.t = dot(u_object_plane[1], tex_obj);
#elif TEXGEN_T == 2
        tc.t = dot(u_eye_plane[1], TEX_EYE_POINT);
#elif TEXGEN_T == 3
        tc.t = tex_sphere.y;
#endif
#if TEXGEN_R == 1
        tc.p = dot(u_object_plane[2], tex_obj);
#elif TEXGEN_R == 2
        tc.p = dot(u_eye_plane[2], TEX_EYE_POINT);
#endif
#if TEXGEN_Q == 1
        tc.q = dot(u_object_plane[3], tex_obj);
#elif TEXGEN_Q == 2
        tc.q = dot(u_eye_plane[3], TEX_EYE_POINT);
#endif
#if TEX_PROJECTIVE
        v_texcoord = u_texture_matrix * tc;
#else  // q stays 1: only the s and t rows of the matrix matter (and r is 0 unless generated)
        v_texcoord = tc.s * u_texture_matrix[0].xy + tc.t * u_texture_matrix[1].xy + u_texture_matrix[3].xy;
  #if TEXGEN_R
        v_texcoord += tc.p * u_texture_matrix[2].xy;
  #endif
#endif
    }
