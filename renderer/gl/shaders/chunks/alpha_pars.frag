uniform float u_alpha_ref;  // glAlphaFunc's reference in 8-bit fixed point: round(ref * 255)
