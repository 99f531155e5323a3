//! A tiny rasteriser: arena, car and sonar rays into an RGB image (no image crate).
//!
//! Row 0 is the top of the image (largest y). Colours: `both` obstacles black,
//! `floor` obstacles dark grey, `tall` obstacles light blue, the car red with a
//! yellow front, sonar rays green up to their reading.

use crate::arena::{Layer, Shape};
use crate::config::N_SONARS;
use crate::world::World;

struct Canvas {
    w: usize,
    h: usize,
    px: Vec<u8>,
    scale: f32,
    origin: [f32; 2],
}

impl Canvas {
    fn to_px(&self, p: [f32; 2]) -> (f32, f32) {
        (
            (p[0] - self.origin[0]) * self.scale,
            self.h as f32 - 1.0 - (p[1] - self.origin[1]) * self.scale,
        )
    }

    fn to_world(&self, x: usize, y: usize) -> [f32; 2] {
        [
            self.origin[0] + x as f32 / self.scale,
            self.origin[1] + (self.h as f32 - 1.0 - y as f32) / self.scale,
        ]
    }

    fn put(&mut self, x: f32, y: f32, c: [u8; 3]) {
        if x >= 0.0 && y >= 0.0 && (x as usize) < self.w && (y as usize) < self.h {
            let i = 3 * (y as usize * self.w + x as usize);
            self.px[i..i + 3].copy_from_slice(&c);
        }
    }

    fn line(&mut self, a: [f32; 2], b: [f32; 2], c: [u8; 3]) {
        let (ax, ay) = self.to_px(a);
        let (bx, by) = self.to_px(b);
        let n = (bx - ax).abs().max((by - ay).abs()).ceil().max(1.0) as usize;
        for i in 0..=n {
            let t = i as f32 / n as f32;
            self.put(ax + (bx - ax) * t, ay + (by - ay) * t, c);
        }
    }

    fn fill(&mut self, shape: &Shape, c: [u8; 3]) {
        if let Shape::Segment { a, b } = *shape {
            return self.line(a, b, c);
        }
        let (lo, hi) = shape.bounds();
        let (x0, y1) = self.to_px(lo);
        let (x1, y0) = self.to_px(hi);
        let (wmax, hmax) = (self.w as f32 - 1.0, self.h as f32 - 1.0);
        let clampx = |v: f32| v.clamp(0.0, wmax) as usize;
        let clampy = |v: f32| v.clamp(0.0, hmax) as usize;
        for y in clampy(y0.floor())..=clampy(y1.ceil()) {
            for x in clampx(x0.floor())..=clampx(x1.ceil()) {
                if shape.contains(self.to_world(x, y)) {
                    self.put(x as f32, y as f32, c);
                }
            }
        }
        let (cx, cy) = self.to_px([0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])]);
        self.put(cx, cy, c); // thin legs stay visible at any scale
    }
}

/// Renders `world` into a `width × height` RGB image (`3 * width * height` bytes, row-major).
pub fn render(world: &World, width: usize, height: usize) -> Vec<u8> {
    let (lo, hi) = world.arena().bounds;
    let margin = 0.1;
    let span = [
        (hi[0] - lo[0]) + 2.0 * margin,
        (hi[1] - lo[1]) + 2.0 * margin,
    ];
    let scale = (width as f32 / span[0])
        .min(height as f32 / span[1])
        .max(1e-6);
    let mut cv = Canvas {
        w: width,
        h: height,
        px: vec![255; 3 * width * height],
        scale,
        origin: [lo[0] - margin, lo[1] - margin],
    };
    for pass in [Layer::Tall, Layer::Floor, Layer::Both] {
        let colour = match pass {
            Layer::Tall => [170, 200, 240],
            Layer::Floor => [90, 90, 90],
            Layer::Both => [0, 0, 0],
        };
        for o in world.arena().obstacles.iter().filter(|o| o.layer == pass) {
            cv.fill(&o.shape, colour);
        }
    }
    let reading = world.reading();
    for s in 0..N_SONARS {
        for (o, d) in world.sonar_rays(s) {
            let r = reading.sonar[s];
            cv.line(o, [o[0] + d[0] * r, o[1] + d[1] * r], [40, 170, 60]);
        }
    }
    let pose = world.pose();
    let cfg = world.config();
    let [hx, hy] = cfg.half_extents();
    cv.fill(
        &Shape::Box {
            center: [pose.x, pose.y],
            half_extents: [hx, hy],
            rotation: pose.heading,
        },
        [210, 40, 40],
    );
    let (s, c) = pose.heading.sin_cos();
    let nose = [pose.x + c * 0.8 * hx, pose.y + s * 0.8 * hx];
    cv.fill(
        &Shape::Circle {
            center: nose,
            radius: 0.4 * hy,
        },
        [250, 210, 40],
    );
    cv.px
}
