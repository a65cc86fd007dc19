    color = a_color;  // per-vertex colours replace the current colour
