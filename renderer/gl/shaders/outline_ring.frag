// The selection outline: a pixel outside the mask with a mask pixel within 2 pixels
// (in x and y) gets the outline colour; every other pixel is discarded, so the model shows
// through.  Each bilinear tap at a texel corner is the mean of a 2x2 block of the mask, so
// 3 x 3 taps cover the 5 x 5 neighbourhood.
uniform sampler2D u_mask;  // R8, filtered linearly: 1 where a selected instance is visible
uniform ivec2 u_origin;    // the viewport's lower-left corner in window pixels
uniform vec4 u_color;

out vec4 frag_color;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy) - u_origin;
    if (texelFetch(u_mask, p, 0).r > 0.5) discard;  // inside: the model stays as it was drawn
    vec2 size = vec2(textureSize(u_mask, 0));
    float m = 0.0;
    for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 3; ++i) {
            vec2 corner = vec2(p) + vec2(float(i == 0 ? -1 : i), float(j == 0 ? -1 : j));
            m = max(m, texture(u_mask, corner / size).r);
        }
    }
    if (m < 0.1) discard;
    frag_color = u_color;
}
