// Instanced rounded boxes (rectangles, bars, discs) with analytic antialiasing:
// each instance is a box in world metres; the fragment shader evaluates the
// signed distance to its rounded outline and fades one pixel wide, so edges
// are smooth at any DPI without MSAA.

struct Globals {
    view: mat4x4<f32>,
    // x: metres per physical pixel (the antialiasing width).
    params: vec4<f32>,
};
@group(0) @binding(0) var<uniform> globals: Globals;

struct Instance {
    @location(0) center: vec2<f32>,
    @location(1) half_size: vec2<f32>,
    // x: rotation (rad, counter-clockwise), y: corner radius (m).
    @location(2) angle_radius: vec2<f32>,
    // Premultiplied-alpha-ready sRGB colour with straight alpha.
    @location(3) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) position: vec4<f32>,
    @location(0) local: vec2<f32>,
    @location(1) half_size: vec2<f32>,
    @location(2) radius: f32,
    @location(3) color: vec4<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32, inst: Instance) -> VertexOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    // Grow the quad by two pixels so the antialiased fringe is not clipped.
    let margin = 2.0 * globals.params.x;
    let local = corners[vertex] * (inst.half_size + vec2<f32>(margin, margin));
    let c = cos(inst.angle_radius.x);
    let s = sin(inst.angle_radius.x);
    let world = inst.center + vec2<f32>(c * local.x - s * local.y, s * local.x + c * local.y);
    var out: VertexOut;
    out.position = globals.view * vec4<f32>(world, 0.0, 1.0);
    out.local = local;
    out.half_size = inst.half_size;
    out.radius = inst.angle_radius.y;
    out.color = inst.color;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let r = min(in.radius, min(in.half_size.x, in.half_size.y));
    let q = abs(in.local) - in.half_size + vec2<f32>(r, r);
    let dist = length(max(q, vec2<f32>(0.0, 0.0))) + min(max(q.x, q.y), 0.0) - r;
    let coverage = clamp(0.5 - dist / globals.params.x, 0.0, 1.0);
    let a = in.color.a * coverage;
    return vec4<f32>(in.color.rgb * a, a);
}
