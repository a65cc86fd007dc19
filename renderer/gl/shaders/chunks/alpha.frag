    {
        // glAlphaFunc: keep the fragment only when (alpha FUNC ref) holds, compared in the
        // colour buffer's precision (8 bits: u_alpha_ref is round(ref * 255)), as the GL spec
        // converts the reference to fixed point and as Mesa's own alpha test does
        float a = floor(clamp(c.a, 0.0, 1.0) * 255.0 + 0.5);
#if ALPHA_TEST == 1
        bool keep = false;              // GL_NEVER
#elif ALPHA_TEST == 2
        bool keep = a < u_alpha_ref;    // GL_LESS
#elif ALPHA_TEST == 3
        bool keep = a == u_alpha_ref;   // GL_EQUAL
#elif ALPHA_TEST == 4
        bool keep = a <= u_alpha_ref;   // GL_LEQUAL
#elif ALPHA_TEST == 5
        bool keep = a > u_alpha_ref;    // GL_GREATER
#elif ALPHA_TEST == 6
        bool keep = a != u_alpha_ref;   // GL_NOTEQUAL
#else
        bool keep = a >= u_alpha_ref;   // GL_GEQUAL
#endif
        if (!keep) discard;
    }
