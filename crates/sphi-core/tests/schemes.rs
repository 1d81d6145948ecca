//! Named schemes (`sph.scheme`): a bundle of case keys that applies where the case does
//! not set a key itself, so a case names a method and still overrides single keys.

use sphi_core::case::{Case, CaseError, PressureModel};

const TANK: &str = r#"
[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]
[particles]
spacing = 0.02
[[fluid]]
min = [0.0, 0.0]
max = [1.0, 0.3]
[physics]
c = 17.0
[sph]
scheme = "delta-sph"
[time]
end = 0.01
"#;

#[test]
fn a_named_scheme_sets_its_keys() {
    let c = Case::from_toml_str(TANK, &[]).unwrap();
    assert_eq!(c.sph.scheme.as_deref(), Some("delta-sph"));
    assert_eq!(c.pressure.model, PressureModel::Tait);
    assert_eq!(c.pressure.delta, 0.1);
    assert_eq!(c.viscosity.artificial, 0.02);
    assert_eq!((c.sph.order, c.sph.kernel.as_str()), (0, "wendland-c2"));
    // the world's scheme carries the name and the parts
    let w = sphi_core::setup::build::<2>(&c).unwrap();
    assert_eq!(w.scheme.name, "delta-sph");
    assert_eq!(w.scheme.density_diffusion.map(|d| d.delta), Some(0.1));
    // without a name: "custom", and the default closure (the pressure equation)
    let plain = Case::from_toml_str(&TANK.replace("scheme = \"delta-sph\"", ""), &[]).unwrap();
    assert_eq!(sphi_core::setup::build::<2>(&plain).unwrap().scheme.name, "custom");
    assert_eq!(plain.pressure.model, PressureModel::Equation);
}

#[test]
fn a_case_key_or_an_override_wins_over_the_scheme() {
    let text = TANK.replace("[time]", "[pressure]\ndelta = 0.05\n[time]");
    let c = Case::from_toml_str(&text, &["viscosity.artificial=0.1".into()]).unwrap();
    assert_eq!(c.pressure.delta, 0.05, "the case's own key");
    assert_eq!(c.viscosity.artificial, 0.1, "the override");
    assert_eq!(c.pressure.model, PressureModel::Tait, "the scheme's, where the case is silent");
    // the SPH-i bundles share their keys and differ in the order
    let s = Case::from_toml_str(&TANK.replace("delta-sph", "sph-i-2"), &[]).unwrap();
    assert_eq!((s.sph.order, s.sph.kernel.as_str(), s.sph.neighbours), (2, "quintic-spline", Some(19.0)));
    assert_eq!(s.pressure.model, PressureModel::Equation);
}

#[test]
fn an_unknown_scheme_is_an_error_naming_the_key_and_line() {
    let e = Case::from_toml_str(&TANK.replace("delta-sph", "delta-plus-plus"), &[]).unwrap_err();
    let CaseError::AtLine { line, source } = &e else { panic!("{e}") };
    assert_eq!(*line, 13, "{e}"); // `scheme = …` is line 13 of TANK
    assert!(source.to_string().contains("sph.scheme") && source.to_string().contains("delta-sph"), "{e}");
    // a resolved case (scheme and its keys written out) reads back as the same case
    let c = Case::from_toml_str(TANK, &[]).unwrap();
    assert_eq!(Case::from_toml_str(&c.to_toml(), &[]).unwrap(), c);
}

#[test]
fn a_scheme_named_by_an_override_replaces_the_case_keys() {
    // the case file names δ-SPH and sets its own kernel; `--set sph.scheme=sph-i` runs the
    // same case with the one SPH-i configuration: the bundle replaces the file's keys
    let text = TANK.replace("scheme = \"delta-sph\"", "scheme = \"delta-sph\"\nkernel = \"wendland-c2\"\nshifting = 6.0");
    let c = Case::from_toml_str(&text, &["sph.scheme=sph-i".into(), "sph.shifting=1.5".into()]).unwrap();
    assert_eq!(c.sph.scheme.as_deref(), Some("sph-i"));
    assert_eq!((c.sph.order, c.sph.kernel.as_str()), (1, "quintic-spline"), "the bundle over the file's kernel");
    assert_eq!(c.sph.shifting, 1.5, "another override still wins over the bundle");
    assert!(c.sph.fit && c.sph.lattice_correction && !c.sph.gradient_correction);
    // what the bundle does not name stays the case file's
    assert_eq!(c.physics.c, Some(17.0));
    // in the file, the same name leaves the file's keys alone
    let f = Case::from_toml_str(&text.replace("delta-sph", "sph-i"), &[]).unwrap();
    assert_eq!((f.sph.order, f.sph.kernel.as_str(), f.sph.shifting), (1, "wendland-c2", 6.0));
}

/// docs/CASES.md's table of named schemes lists, for each scheme, every key its bundle sets;
/// the table and `schemes::SCHEMES` must agree (a row per scheme, the same keys and values).
#[test]
fn the_scheme_table_of_the_docs_lists_every_key_of_every_bundle() {
    use sphi_core::case::schemes::SCHEMES;
    use std::collections::BTreeMap;
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/CASES.md")).unwrap();
    let table = doc.split("### Named schemes").nth(1).expect("CASES.md has the named-scheme table");
    // a `key = value` in backticks, parsed as TOML so that the docs' and code's spellings of
    // a value compare by value
    let parse = |kv: &str| -> Option<(String, toml::Value)> {
        let (k, v) = kv.split_once(" = ")?;
        let (t, f) = k.split_once('.')?;
        if !(t.chars().chain(f.chars()).all(|c| c.is_ascii_lowercase() || c == '_')) {
            return None;
        }
        let v: toml::Table = toml::from_str(&format!("v = {v}")).ok()?;
        Some((k.to_string(), v["v"].clone()))
    };
    let mut rows: BTreeMap<String, BTreeMap<String, toml::Value>> = BTreeMap::new();
    for line in table.lines().skip_while(|l| !l.starts_with('|')).take_while(|l| l.starts_with('|')).skip(2) {
        let cells: Vec<&str> = line.split('|').collect();
        let name = cells[1].trim().trim_matches('`').to_string();
        let keys = cells[2].split('`').skip(1).step_by(2).filter_map(parse).collect();
        assert!(rows.insert(name.clone(), keys).is_none(), "CASES.md lists `{name}` twice");
    }
    for s in SCHEMES {
        let code: BTreeMap<String, toml::Value> =
            s.all_keys().map(|(k, v)| parse(&format!("{k} = {v}")).expect("a scheme key parses")).collect();
        let doc = rows.remove(s.name).unwrap_or_else(|| panic!("CASES.md has no row for the scheme `{}`", s.name));
        assert_eq!(doc, code, "CASES.md's row of `{}` against schemes.rs", s.name);
    }
    assert!(rows.is_empty(), "CASES.md lists schemes schemes.rs does not have: {:?}", rows.keys());
}
