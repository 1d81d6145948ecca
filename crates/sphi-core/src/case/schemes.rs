//! Named schemes: `sph.scheme = "<name>"` stands for a bundle of case keys (a method as a
//! user of DualSPHysics or PySPH would name it). The bundle's keys apply where the case
//! (or a `--set`) does not set them, so a case can name a scheme and still override single
//! keys. Named by `--set sph.scheme=<name>` instead, the bundle replaces the case file's keys
//! (only the other `--set` keys win): that runs a shipped case with another method.
//! docs/CASES.md lists them.

use super::{invalid, keys::parse_value, CaseError};

/// A named bundle: its name, what it is, and its keys (dotted key, TOML value).
pub struct NamedScheme {
    /// the value of `sph.scheme` that selects it
    pub name: &'static str,
    /// one-line description
    pub about: &'static str,
    /// the bundle's keys: (dotted key, value as TOML text)
    pub keys: &'static [(&'static str, &'static str)],
}

/// Standard weakly compressible SPH: Tait, Monaghan's artificial viscosity, n = 0, no
/// particle shifting (a case's own shifting, e.g. the dam break's δ+, is not WCSPH's).
const WCSPH: &[(&str, &str)] = &[
    ("sph.order", "0"),
    ("sph.kernel", "\"wendland-c2\""),
    ("pressure.model", "\"tait\""),
    ("pressure.delta", "0.0"),
    ("viscosity.artificial", "0.02"),
    ("sph.shifting", "0.0"),
    ("sph.shifting_volume_relaxation", "0.0"),
];

/// δ-SPH's keys (Molteni & Colagrossi 2009), without shifting as for WCSPH.
const DELTA_SPH: &[(&str, &str)] = &[
    ("pressure.delta", "0.1"),
    ("sph.order", "0"),
    ("sph.kernel", "\"wendland-c2\""),
    ("pressure.model", "\"tait\""),
    ("viscosity.artificial", "0.02"),
    ("sph.shifting", "0.0"),
    ("sph.shifting_volume_relaxation", "0.0"),
];

/// The SPH-i keys of the thesis's dam break (scripts/dambreak_validate.py).
const SPH_I: &[(&str, &str)] = &[
    ("pressure.model", "\"equation\""),
    ("sph.kernel", "\"quintic-spline\""),
    ("sph.neighbours", "19"),
    ("sph.lattice_correction", "true"),
    ("sph.surface_fallback", "0.9"),
    ("sph.shifting", "2.0"),
    // the shifting these keys were measured with (the completeness rule, no volume
    // relaxation, which the pressure equation could not take: it acts through ρ → p)
    ("sph.shifting_free_surface", "\"completeness\""),
    ("sph.shifting_volume_relaxation", "0.0"),
];

/// SPH-i n = 1 as one configuration for every case (issue 27 item 5; docs/VALIDATION.md,
/// "The one SPH-i configuration"): the FIT with ∇φ_1 of the quintic spline (consistent to
/// 1–2% from N_n 21, docs/THEORY.md "Lattice consistency"), the lattice correction, φ_1
/// blended into w where the support is truncated with the pair-symmetric weight (the tank
/// holds with it, the dam break needs it), the thesis's motion dr/dt = u (5.32) and
/// divergence (5.21), and δ+-SPH shifting aware of the free surface at each particle's |u|.
/// Set off because each lost particles in one shipped case at n = 1 (measured): the
/// gradient corrections (the dam break and the README wave), the energy-conserving
/// divergence alone (Taylor–Green), the largest-|u| shift (the dam break's front 32% off).
/// The closure (`pressure.model`, with the volume relaxation that acts through it), c, ν,
/// N_n and the diffusion terms stay the case's.
const SPH_I_ONE: &[(&str, &str)] = &[
    ("sph.order", "1"),
    ("sph.fit", "true"),
    ("sph.kernel", "\"quintic-spline\""),
    ("sph.lattice_correction", "true"),
    ("sph.surface_fallback", "0.9"),
    ("sph.surface_fallback_pair", "\"min\""),
    ("sph.motion", "\"defiltered\""),
    ("sph.divergence", "\"smoothed\""),
    ("sph.gradient_correction", "false"),
    ("sph.pressure_gradient_correction", "false"),
    ("sph.shifting", "2.0"),
    ("sph.shifting_velocity", "\"local\""),
    ("sph.shifting_free_surface", "\"delta-plus\""),
];

/// Every named scheme.
pub const SCHEMES: &[NamedScheme] = &[
    NamedScheme { name: "wcsph", about: "standard WCSPH: Tait, artificial viscosity 0.02, n = 0", keys: WCSPH },
    NamedScheme {
        name: "delta-sph",
        about: "δ-SPH (Molteni & Colagrossi 2009): WCSPH with density diffusion δ = 0.1",
        keys: DELTA_SPH,
    },
    NamedScheme {
        name: "delta-sph-nofit",
        about: "δ-SPH without the FIT (textbook WCSPH as DualSPHysics runs it)",
        keys: &[("sph.fit", "false")],
    },
    NamedScheme { name: "sph-i", about: "SPH-i n = 1, one configuration for every case: quintic spline, lattice correction, surface fallback, motion with u, δ+ shifting", keys: SPH_I_ONE },
    NamedScheme { name: "sph-i-1", about: "SPH-i n = 1: the pressure equation (5.30), quintic spline, N_n = 19, lattice correction, surface fallback, shifting", keys: &[("sph.order", "1")] },
    NamedScheme { name: "sph-i-2", about: "SPH-i n = 2 (as sph-i-1)", keys: &[("sph.order", "2")] },
    NamedScheme {
        name: "sph-i-1-cons",
        about: "SPH-i n = 1 with the energy-conserving divergence (sph.divergence = \"defiltered\")",
        keys: &[("sph.order", "1"), ("sph.divergence", "\"defiltered\"")],
    },
];

impl NamedScheme {
    /// Every key the scheme sets: its own, then (for `sph-i-<n>` and `delta-sph-<variant>`)
    /// the SPH-i or δ-SPH base's.
    pub fn all_keys(&self) -> impl Iterator<Item = &'static (&'static str, &'static str)> {
        let base: &'static [(&str, &str)] = if self.name.starts_with("sph-i-") {
            SPH_I
        } else if self.name.starts_with("delta-sph-") {
            DELTA_SPH
        } else {
            &[]
        };
        self.keys.iter().chain(base)
    }
}

/// The named scheme `name`, if there is one.
pub fn find(name: &str) -> Option<&'static NamedScheme> {
    SCHEMES.iter().find(|s| s.name == name)
}

/// The keys of the scheme the tree's `sph.scheme` names, set where the tree does not set
/// them — or, when an override (`set`: the keys the `--set` overrides gave) names the scheme,
/// wherever no other override sets them; an unknown name is an error naming the key.
pub(crate) fn apply(root: &mut toml::Table, set: &[&str]) -> Result<(), CaseError> {
    let Some(name) = root.get("sph").and_then(|s| s.get("scheme")) else { return Ok(()) };
    let Some(name) = name.as_str() else { return Err(invalid("sph.scheme", "must be a string, the name of a scheme")) };
    let known = || SCHEMES.iter().map(|s| s.name).collect::<Vec<_>>().join(", ");
    let s = find(name).ok_or_else(|| invalid("sph.scheme", format!("unknown scheme `{name}` (known: {})", known())))?;
    let forced = set.contains(&"sph.scheme");
    for (key, raw) in s.all_keys() {
        set_key(root, key, raw, forced && !set.contains(key));
    }
    Ok(())
}

/// Set `table.key = raw` if the table does not have the key, or always with `replace` (the
/// keys here are two levels).
fn set_key(root: &mut toml::Table, key: &str, raw: &str, replace: bool) {
    let (table, field) = key.split_once('.').expect("scheme keys are table.key");
    let t = root.entry(table.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
    if let toml::Value::Table(t) = t {
        if replace {
            t.insert(field.to_string(), parse_value(raw));
        } else {
            t.entry(field.to_string()).or_insert_with(|| parse_value(raw));
        }
    }
}
