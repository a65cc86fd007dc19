#if SHADING == 2
    {
        vec3 n = normalize(v_normal);
  #if TWO_SIDED
        if (!gl_FrontFacing) n = -n;
  #endif
        c = light_model(v_eye, n, v_color);
    }
#elif TWO_SIDED
    c = gl_FrontFacing ? v_front : v_back;
#endif
