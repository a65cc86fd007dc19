uniform vec2 u_point_nudge;  // (points) 1/256 pixel in NDC: legacy GL's tie-breaking
