//! Pictures of particles (plotters, pure-Rust text from an embedded DejaVu font): an
//! orthographic view, fluid drawn back to front coloured by speed with a colour bar, boundary
//! and obstacle samples drawn faintly; a PNG, or the frames of an animated GIF.

use std::path::Path;

use pf_core::{Aabb, Vec3};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{ReportError, Result};
use crate::font::register_font;
use pf_schema::{rename_into_place, temporary_beside};

/// The direction of view.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// Looking along -z: x to the right, y up.
    Front,
    /// Looking down along -y: x to the right, -z up.
    Top,
    /// Isometric: turned 35 degrees about y, tilted 30 degrees down.
    Iso,
}

impl View {
    /// Screen x, screen y (up) and depth (larger is nearer) of a point.
    fn project(self, p: &Vec3) -> (f64, f64, f64) {
        match self {
            View::Front => (p.x, p.y, p.z),
            View::Top => (p.x, -p.z, p.y),
            View::Iso => {
                let (sa, ca) = 35f64.to_radians().sin_cos();
                let (sb, cb) = 30f64.to_radians().sin_cos();
                let (x, z) = (ca * p.x + sa * p.z, -sa * p.x + ca * p.z);
                (x, cb * p.y - sb * z, sb * p.y + cb * z)
            }
        }
    }
}

/// What one picture shows.
pub struct Picture<'a> {
    /// Fluid positions.
    pub fluid: &'a [Vec3],
    /// Fluid speeds (m/s).
    pub speed: &'a [f64],
    /// Boundary and obstacle samples.
    pub boundary: &'a [Vec3],
    /// Particle radius (m).
    pub radius: f64,
    /// The caption.
    pub title: String,
}

/// The frame of a set of pictures: the region shown and the top of the speed scale.
#[derive(Clone, Copy, Debug)]
pub struct Framing {
    /// The view.
    pub view: View,
    /// The box shown (the boundary's, or the fluid's when there is none).
    pub region: Aabb,
    /// Speed shown in the brightest colour (m/s).
    pub max_speed: f64,
}

/// The framing of a scene: its boundary's box (or the fluid's), and a speed scale up to the
/// free-fall speed from the top of the fluid, `sqrt(2 g H)` (at least 0.5 m/s).
pub fn framing_of(view: View, boundary: &[Vec3], fluid: &[Vec3], gravity: f64) -> Framing {
    let fluid_box = Aabb::around(fluid);
    let region = Aabb::around(boundary)
        .or(fluid_box)
        .unwrap_or(Aabb::new(Vec3::zeros(), Vec3::repeat(1.0)));
    let height = fluid_box.map_or(0.0, |b| b.max.y - region.min.y);
    Framing {
        view,
        region,
        max_speed: (2.0 * gravity * height).sqrt().max(0.5),
    }
}

/// Image size in pixels.
pub(crate) const SIZE: (u32, u32) = (960, 640);

/// A speed on a blue-cyan-yellow-red scale (0 to `max`).
pub(crate) fn speed_colour(speed: f64, max: f64) -> RGBColor {
    const STOPS: [(f64, [f64; 3]); 5] = [
        (0.0, [30.0, 60.0, 200.0]),
        (0.3, [20.0, 180.0, 230.0]),
        (0.55, [90.0, 210.0, 110.0]),
        (0.8, [250.0, 210.0, 40.0]),
        (1.0, [220.0, 40.0, 30.0]),
    ];
    let t = (speed / max).clamp(0.0, 1.0);
    let k = STOPS.iter().position(|s| s.0 >= t).unwrap_or(4).max(1);
    let ((t0, a), (t1, b)) = (STOPS[k - 1], STOPS[k]);
    let f = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
    let c = |i: usize| (a[i] + (b[i] - a[i]) * f).round() as u8;
    RGBColor(c(0), c(1), c(2))
}

/// The speed colour bar at the right edge, with its labels.
fn draw_colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    max_speed: f64,
    margin: f64,
) -> Result<()> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| ReportError::draw(e);
    let (w, h) = area.dim_in_pixel();
    let (bx, by0, by1) = (
        w as i32 - 70,
        margin as i32 + 20,
        h as i32 - 2 * margin as i32,
    );
    for y in by0..=by1 {
        let t = (by1 - y) as f64 / (by1 - by0) as f64;
        let colour = speed_colour(t * max_speed, max_speed);
        area.draw(&Rectangle::new(
            [(bx, y), (bx + 18, y + 1)],
            colour.filled(),
        ))
        .map_err(err)?;
    }
    let text = ("sans-serif", 14).into_font().color(&BLACK);
    area.draw_text("speed (m/s)", &text, (bx - 20, by0 - 20))
        .map_err(err)?;
    area.draw_text(&format!("{:.2}", max_speed), &text, (bx + 22, by0 - 6))
        .map_err(err)?;
    area.draw_text("0", &text, (bx + 22, by1 - 8))
        .map_err(err)?;
    Ok(())
}

/// Draws a picture onto `area`.
pub(crate) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    picture: &Picture,
    framing: &Framing,
) -> Result<()> {
    register_font();
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| ReportError::draw(e);
    area.fill(&WHITE).map_err(err)?;
    let (w, h) = area.dim_in_pixel();
    let bar = 90.0;
    let margin = 30.0;
    let corners: Vec<(f64, f64)> = (0..8)
        .map(|k| {
            let b = &framing.region;
            let p = Vec3::new(
                if k & 1 == 0 { b.min.x } else { b.max.x },
                if k & 2 == 0 { b.min.y } else { b.max.y },
                if k & 4 == 0 { b.min.z } else { b.max.z },
            );
            let (x, y, _) = framing.view.project(&p);
            (x, y)
        })
        .collect();
    let (x0, x1) = corners
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), c| (a.min(c.0), b.max(c.0)));
    let (y0, y1) = corners
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), c| (a.min(c.1), b.max(c.1)));
    let scale =
        ((w as f64 - bar - 2.0 * margin) / (x1 - x0)).min((h as f64 - 3.0 * margin) / (y1 - y0));
    let to_px = |x: f64, y: f64| -> (i32, i32) {
        (
            (margin + (x - x0) * scale) as i32,
            (h as f64 - margin - (y - y0) * scale) as i32,
        )
    };
    // Boundary first, faintly; then the fluid from far to near.
    let faint = RGBColor(175, 175, 175);
    for p in picture.boundary {
        let (x, y, _) = framing.view.project(p);
        area.draw_pixel(to_px(x, y), &faint).map_err(err)?;
    }
    let mut order: Vec<(f64, usize)> = picture
        .fluid
        .iter()
        .enumerate()
        .map(|(i, p)| (framing.view.project(p).2, i))
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let radius = ((picture.radius * scale).round() as i32).max(1);
    for (_, i) in order {
        let (x, y, _) = framing.view.project(&picture.fluid[i]);
        let colour = speed_colour(picture.speed[i], framing.max_speed);
        area.draw(&Circle::new(to_px(x, y), radius, colour.filled()))
            .map_err(err)?;
    }
    draw_colour_bar(area, framing.max_speed, margin)?;
    area.draw_text(
        &picture.title,
        &("sans-serif", 16).into_font().color(&BLACK),
        (margin as i32, 8),
    )
    .map_err(err)?;
    Ok(())
}

/// Renders one picture to a PNG file, atomically (drawn beside it, then moved into place).
pub fn render_png(path: &Path, picture: &Picture, framing: &Framing) -> Result<()> {
    let tmp = temporary_beside(path);
    {
        let area = BitMapBackend::new(&tmp, SIZE).into_drawing_area();
        draw(&area, picture, framing)?;
        area.present()
            .map_err(|e| ReportError::output(&tmp, format!("cannot write the PNG: {e:?}")))?;
    }
    Ok(rename_into_place(&tmp, path)?)
}

/// An animated GIF being written frame by frame.
pub struct Gif<'a> {
    area: DrawingArea<BitMapBackend<'a>, Shift>,
    path: &'a Path,
}

impl<'a> Gif<'a> {
    /// Starts a GIF at `path` showing a frame every `delay_ms`.
    pub fn create(path: &'a Path, delay_ms: u32) -> Result<Self> {
        let backend = BitMapBackend::gif(path, (SIZE.0 / 2 * 3 / 2, SIZE.1 / 2 * 3 / 2), delay_ms)
            .map_err(|e| ReportError::output(path, format!("cannot create the GIF: {e:?}")))?;
        Ok(Self {
            area: backend.into_drawing_area(),
            path,
        })
    }

    /// Appends one frame.
    pub fn push(&mut self, picture: &Picture, framing: &Framing) -> Result<()> {
        draw(&self.area, picture, framing)?;
        self.area
            .present()
            .map_err(|e| ReportError::output(self.path, format!("cannot write a GIF frame: {e:?}")))
    }
}
