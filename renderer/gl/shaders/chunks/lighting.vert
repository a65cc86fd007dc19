  #if LIGHTING
    vec3 n = normalize(lit_n);
    v_front = light_model(v_eye, n, color, false);
    #if TWO_SIDED
    v_back = light_model(v_eye, -n, color, true);
    #else
    v_back = v_front;
    #endif
  #endif
