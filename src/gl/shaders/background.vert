// background.vert — one triangle covering the viewport (the environment
// behind everything, docs/model.md §9).
// @libraries: pipeline.glsl environment.glsl
void main()
{
    vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
    gl_Position = vec4(p, 1.0, 1.0);
}
