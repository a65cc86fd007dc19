// The selection mask: drawn with the stencil test passing only where the main pass marked a
// selected instance, into the mask target's R8 texture.
out vec4 frag_color;

void main() {
    frag_color = vec4(1.0);
}
