// The selection outline: a pixel outside the mask with a mask pixel within RADIUS pixels
// (a disc) gets the outline colour; every other pixel is discarded, so the model shows through.
uniform sampler2D u_mask;  // R8, the size of the viewport; 1 where a selected instance is visible
uniform ivec2 u_origin;    // the viewport's lower-left corner in window pixels
uniform vec4 u_color;

out vec4 frag_color;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy) - u_origin;
    ivec2 hi = textureSize(u_mask, 0) - 1;
    if (texelFetch(u_mask, p, 0).r > 0.5) discard;  // inside: the model stays as it was drawn
    float m = 0.0;
    for (int dy = -RADIUS; dy <= RADIUS; ++dy) {
        for (int dx = -RADIUS; dx <= RADIUS; ++dx) {
            if (dx * dx + dy * dy > RADIUS * RADIUS + RADIUS) continue;
            m = max(m, texelFetch(u_mask, clamp(p + ivec2(dx, dy), ivec2(0), hi), 0).r);
        }
    }
    if (m < 0.5) discard;
    frag_color = u_color;
}
