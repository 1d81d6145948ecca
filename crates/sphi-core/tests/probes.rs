//! The pressure probe next to a wall reads the fluid's pressure for either wall model.

use sphi_core::case::Case;
use sphi_core::diagnostics::pressure_at;
use sphi_core::particles::Vector;
use sphi_core::setup::build;

/// A column at rest with hydrostatic pressure, probed half a spacing above the bed, where
/// the probe's support holds as many boundary as fluid particles: within 5% of ρ0 g (H − y)
/// with boundary particles carrying the extrapolated pressure, and with walls that carry
/// none (`boundary.pressure = "none"`, p = 0 by convention) as well — there the boundary
/// particles' zeros would halve the reading if they were averaged in.
#[test]
fn a_probe_next_to_the_bed_reads_the_hydrostatic_pressure_for_both_wall_models() {
    for walls in ["extrapolated", "none"] {
        let text = format!(
            r#"
[domain]
min = [-0.05, -0.05]
max = [0.25, 0.25]
[particles]
spacing = 0.01
[[fluid]]
min = [0.0, 0.0]
max = [0.2, 0.1]
initial_pressure = "hydrostatic"
[[wall]]
points = [[0.0, 0.2], [0.0, 0.0], [0.2, 0.0], [0.2, 0.2]]
[physics]
c = 20.0
[pressure]
model = "tait"
[boundary]
force = "damped"
ks = 1.0e4
pressure = "{walls}"
[time]
end = 1.0
dt = 1.0e-6
"#
        );
        let case = Case::from_toml_str(&text, &[]).unwrap();
        let mut w = build::<2>(&case).unwrap();
        w.step().unwrap(); // the wall state is set at the start of a step
        let y = 0.005;
        let expected = 1000.0 * 9.81 * (0.1 - y);
        let p = pressure_at(&w, &Vector::<2>::new(0.1, y));
        assert!((p / expected - 1.0).abs() < 0.05, "walls {walls}: p = {p:.1} Pa, ρ0 g (H − y) = {expected:.1} Pa");
    }
}
