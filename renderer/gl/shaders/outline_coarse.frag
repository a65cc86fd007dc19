// The coarse mask: one texel per 4x4 block of pixels, the mean of the block's mask.  Each
// bilinear tap at a texel corner is the mean of a 2x2 block, so 4 taps give the 4x4 mean
// (exactly 0 when no pixel of the block is mask, exactly 1 when all are).
uniform sampler2D u_mask;  // R8, filtered linearly

out vec4 frag_color;

void main() {
    vec2 base = floor(gl_FragCoord.xy) * 4.0;
    vec2 size = vec2(textureSize(u_mask, 0));
    float m = texture(u_mask, (base + vec2(1.0, 1.0)) / size).r + texture(u_mask, (base + vec2(3.0, 1.0)) / size).r
            + texture(u_mask, (base + vec2(1.0, 3.0)) / size).r + texture(u_mask, (base + vec2(3.0, 3.0)) / size).r;
    frag_color = vec4(0.25 * m);
}
