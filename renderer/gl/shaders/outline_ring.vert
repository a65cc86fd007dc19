// One point per 4x4 block of pixels of the ring's rectangle, 4 pixels wide, so that only the
// blocks along the selection's silhouette run the fragment shader (a full-screen pass would
// sample the mask at every pixel, which costs as much as the outline is allowed in total).
// The coarse mask holds each 4x4 block's mean: the block is drawn when it or a neighbour holds
// a mask pixel and not all its own pixels are mask; else the point is culled.
uniform sampler2D u_coarse;  // R8, filtered linearly, one texel per block (outline_coarse.frag)
uniform ivec3 u_blocks;    // the rectangle's first block (x, y) and its width in blocks
uniform vec2 u_viewport;   // the viewport's size in pixels

void main() {
    ivec2 b = u_blocks.xy + ivec2(gl_VertexID % u_blocks.z, gl_VertexID / u_blocks.z);
    vec2 size = vec2(textureSize(u_coarse, 0));
    // a bilinear tap at a texel corner is the mean of the 2 x 2 blocks round it: 4 taps cover
    // the block and its 8 neighbours
    float any_mask = 0.0;
    for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 2; ++i) {
            any_mask = max(any_mask, textureLod(u_coarse, (vec2(b) + vec2(i, j)) / size, 0.0).r);
        }
    }
    float all_mask = texelFetch(u_coarse, clamp(b, ivec2(0), ivec2(size) - 1), 0).r;
    bool near = any_mask > 0.5 / 255.0 && all_mask < 254.5 / 255.0;
    vec2 centre = (vec2(b) * 4.0 + 2.0) / u_viewport * 2.0 - 1.0;
    gl_Position = near ? vec4(centre, 0.0, 1.0) : vec4(2.0, 2.0, 2.0, 1.0);  // outside: culled
    gl_PointSize = 4.0;
}
