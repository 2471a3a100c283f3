//! Where the container's wall layer sits under the `volume` convention (docs/design.md §2.1,
//! eq. 2.1b): far enough outside the container's faces that the first layer of a block
//! tiled to a face reads rest density, so that the faces are where the water's volume ends.

use pf_core::kernel::CubicSpline;

/// Distance (m) from a face to the wall layer behind it: the `z` at which a particle of the
/// first layer of a rest-density cubic lattice (spacing `d = 2r`, its nearest wall-side layer
/// absent) reads `rho0` from its fluid (eq. 2.4) plus a flat Akinci layer of spacing `r`
/// (eq. 2.5), less the half cell between that layer and the face. About `1.2 r`.
pub fn wall_standoff(r: f64) -> f64 {
    let d = 2.0 * r;
    let kernel = CubicSpline::new(4.0 * r);
    let reach = 4_i32;
    // The fluid part: the first layer's own layer and those above it, each particle d^3 rho0.
    let mut fluid = 0.0;
    for i in -reach..=reach {
        for k in -reach..=reach {
            for j in 0..=reach {
                let (x, y, z) = (i as f64 * d, j as f64 * d, k as f64 * d);
                fluid += d.powi(3) * kernel.w((x * x + y * y + z * z).sqrt());
            }
        }
    }
    // The wall part at height y over the layer, over rho0: its sum over its own sum at 0.
    let wall_points = 2 * reach * 2;
    let layer = |y: f64| -> f64 {
        let mut sum = 0.0;
        for i in -wall_points..=wall_points {
            for k in -wall_points..=wall_points {
                let (x, z) = (i as f64 * r, k as f64 * r);
                sum += kernel.w((x * x + y * y + z * z).sqrt());
            }
        }
        sum
    };
    let at_plane = layer(0.0);
    let density = |y: f64| fluid + layer(y) / at_plane;
    // The density falls with the distance from the wall: bisect its crossing of 1.
    let (mut near, mut far) = (0.5 * d, 4.0 * r);
    for _ in 0..60 {
        let mid = 0.5 * (near + far);
        if density(mid) > 1.0 {
            near = mid;
        } else {
            far = mid;
        }
    }
    0.5 * (near + far) - 0.5 * d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_standoff_scales_with_the_radius_and_restores_rest_density() {
        // Without a standoff the first layer reads 1.547 rho0 (0.850 from the fluid and
        // 0.697 from the wall); the layer that gives 1 lies 1.2 r farther out.
        let at_1cm = wall_standoff(0.01);
        assert!((at_1cm / 0.01 - 1.2).abs() < 0.01, "{at_1cm}");
        let at_2cm = wall_standoff(0.02);
        assert!((at_2cm / at_1cm - 2.0).abs() < 1e-9, "{at_2cm} {at_1cm}");
    }
}
