#if SHADING == 2
    {
        vec3 n = normalize(v_normal);
        bool back = false;
  #if TWO_SIDED
        back = !gl_FrontFacing;  // the back material, the normal reversed
        if (back) n = -n;
  #endif
        c = light_model(v_eye, n, v_color, back);
    }
#elif TWO_SIDED
    c = gl_FrontFacing ? v_front : v_back;
#endif
