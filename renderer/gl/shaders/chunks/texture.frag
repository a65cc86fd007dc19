    {
        vec4 Cf = c;  // the primary colour, lit
        vec4 Ct = TEX_LOOKUP(u_tex);  // an RGB texture reads alpha 1
#if ENV_MODE == 0
        c = Cf * Ct;                                        // GL_MODULATE
#elif ENV_MODE == 1
  #if TEX_RGBA
        c = vec4(mix(Cf.rgb, Ct.rgb, Ct.a), Cf.a);          // GL_DECAL
  #else
        c = vec4(Ct.rgb, Cf.a);
  #endif
#elif ENV_MODE == 2
        c = vec4(Cf.rgb * (1.0 - Ct.rgb) + u_env_color.rgb * Ct.rgb, Cf.a * Ct.a);  // GL_BLEND
#elif ENV_MODE == 3
  #if TEX_RGBA
        c = Ct;                                             // GL_REPLACE
  #else
        c = vec4(Ct.rgb, Cf.a);
  #endif
#elif ENV_MODE == 4
        c = vec4(min(Cf.rgb + Ct.rgb, 1.0), Cf.a * Ct.a);   // GL_ADD
#else
        // GL_COMBINE
        vec3 a0 = tex_rgb_operand(OP0_RGB, tex_source(SRC0_RGB, Ct, Cf));
        vec3 a1 = tex_rgb_operand(OP1_RGB, tex_source(SRC1_RGB, Ct, Cf));
        vec3 a2 = tex_rgb_operand(OP2_RGB, tex_source(SRC2_RGB, Ct, Cf));
        float b0 = tex_alpha_operand(OP0_ALPHA, tex_source(SRC0_ALPHA, Ct, Cf));
        float b1 = tex_alpha_operand(OP1_ALPHA, tex_source(SRC1_ALPHA, Ct, Cf));
        float b2 = tex_alpha_operand(OP2_ALPHA, tex_source(SRC2_ALPHA, Ct, Cf));
  #if COMBINE_RGB == 0
        vec3 rgb = a0;
  #elif COMBINE_RGB == 1
        vec3 rgb = a0 * a1;
  #elif COMBINE_RGB == 2
        vec3 rgb = a0 + a1;
  #elif COMBINE_RGB == 3
        vec3 rgb = a0 + a1 - 0.5;
  #elif COMBINE_RGB == 4
        vec3 rgb = a0 * a2 + a1 * (1.0 - a2);
  #elif COMBINE_RGB == 5
        vec3 rgb = a0 - a1;
  #else
        vec3 rgb = vec3(4.0 * dot(a0 - 0.5, a1 - 0.5));  // GL_DOT3_RGB(A)
  #endif
  #if COMBINE_ALPHA == 0
        float alpha = b0;
  #elif COMBINE_ALPHA == 1
        float alpha = b0 * b1;
  #elif COMBINE_ALPHA == 2
        float alpha = b0 + b1;
  #elif COMBINE_ALPHA == 3
        float alpha = b0 + b1 - 0.5;
  #elif COMBINE_ALPHA == 4
        float alpha = b0 * b2 + b1 * (1.0 - b2);
  #else
        float alpha = b0 - b1;
  #endif
        rgb = clamp(rgb * u_combine_scale.x, 0.0, 1.0);
  #if COMBINE_RGB == 7
        alpha = rgb.r;  // GL_DOT3_RGBA: the dot product goes to alpha too
  #else
        alpha = clamp(alpha * u_combine_scale.y, 0.0, 1.0);
  #endif
        c = vec4(rgb, alpha);
#endif
#if TEX_DEBUG == 1
        // which mip level is sampled: the tint texture has one solid colour per level
        vec4 tint = TEX_LOOKUP(u_tex_tint);
        float luma = dot(c.rgb, vec3(0.299, 0.587, 0.114));
        c.rgb = tint.rgb * (0.45 + 0.55 * luma);
#elif TEX_DEBUG == 2
        // texels per pixel: log2 of the footprint, blue (magnified) - green (1:1) - red
        vec2 st = TEX_ST * u_tex_size;
        float rho = max(length(dFdx(st)), length(dFdy(st)));
        float lam = clamp(log2(max(rho, 1e-6)) / 3.0, -1.0, 1.0);
        c.rgb = lam < 0.0 ? mix(vec3(0.0, 0.8, 0.0), vec3(0.1, 0.2, 1.0), -lam)
                          : mix(vec3(0.0, 0.8, 0.0), vec3(1.0, 0.1, 0.0), lam);
#endif
    }
