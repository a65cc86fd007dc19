uniform vec4 u_fog_color;
uniform vec3 u_fog;  // start, end, density
uniform vec4 u_view_z;  // the view matrix's third row: eye z of a lighting-frame point
