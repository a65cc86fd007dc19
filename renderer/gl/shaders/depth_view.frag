// The depth buffer as an image (the course's figure 2.11): raw window depth (0 at the near
// plane, black; 1 at the far plane and where nothing was drawn, white), or linearised: the
// eye-space distance mapped from [near, far] to [0, 1].
uniform sampler2D u_depth;
uniform int u_linear;       // 0 raw, 1 linear
uniform int u_perspective;  // the projection's kind, for linearising
uniform vec4 u_proj;        // (P[2][2], P[2][3], near, far)
out vec4 frag_color;

void main() {
    float d = texelFetch(u_depth, ivec2(gl_FragCoord.xy), 0).r;  // (copied at the same place)
    float v = d;
    if (u_linear == 1 && d < 1.0) {
        float ndc = 2.0 * d - 1.0;
        // eye z from NDC z: perspective z_e = -P23 / (ndc + P22); orthographic z_e = (ndc - P23) / P22
        float ze = u_perspective == 1 ? -u_proj.y / (ndc + u_proj.x) : (ndc - u_proj.y) / u_proj.x;
        v = clamp((-ze - u_proj.z) / (u_proj.w - u_proj.z), 0.0, 1.0);
    }
    frag_color = vec4(v, v, v, 1.0);
}
