    gl_Position.xy += u_point_nudge * gl_Position.w;  // (points: features/points.py)
