//! The documented example (docs/CASES.md) and every shipped case parse and validate, so the
//! documentation cannot drift from the case format; every shipped case also with
//! `--set sph.scheme=sph-i`.

use sphi_core::case::Case;

#[test]
fn cases_md_example_is_a_valid_case() {
    let md = include_str!("../../../docs/CASES.md");
    let start = md.find("```toml\n").expect("a ```toml block in CASES.md") + "```toml\n".len();
    let end = start + md[start..].find("```").unwrap();
    let case = Case::from_toml_str(&md[start..end], &[]).unwrap_or_else(|e| panic!("CASES.md example: {e}"));
    // it is the shipped hydrostatic case
    let shipped = Case::from_toml_str(include_str!("../../../cases/hydrostatic.toml"), &[]).unwrap();
    assert_eq!(case, shipped, "docs/CASES.md example differs from cases/hydrostatic.toml");
}

#[test]
fn every_shipped_case_builds() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../cases");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let text = std::fs::read_to_string(&p).unwrap();
            // as shipped, and with the one SPH-i configuration, which must be valid for every
            // case without a case-specific key (issue 27 item 5)
            for set in [vec![], vec!["sph.scheme=sph-i".to_string()]] {
                let case = Case::from_toml_str(&text, &set).unwrap_or_else(|e| panic!("{} {set:?}: {e}", p.display()));
                let built = match case.dim {
                    3 => sphi_core::setup::build::<3>(&case).map(|w| w.particles().len()),
                    _ => sphi_core::setup::build::<2>(&case).map(|w| w.particles().len()),
                };
                built.unwrap_or_else(|e| panic!("{} {set:?}: {e}", p.display()));
                if !set.is_empty() {
                    assert_eq!((case.sph.order, case.sph.kernel.as_str()), (1, "quintic-spline"), "{}", p.display());
                }
            }
            n += 1;
        }
    }
    assert!(n >= 1);
}

#[test]
fn cases_md_3d_example_is_valid_and_has_the_shipped_tanks_geometry() {
    let md = include_str!("../../../docs/CASES.md");
    let sec = md.find("## Three dimensions").expect("a 3D section in CASES.md");
    let start = sec + md[sec..].find("```toml\n").unwrap() + "```toml\n".len();
    let end = start + md[start..].find("```").unwrap();
    let case = Case::from_toml_str(&md[start..end], &[]).unwrap_or_else(|e| panic!("CASES.md 3D example: {e}"));
    let shipped = Case::from_toml_str(include_str!("../../../cases/hydrostatic3d.toml"), &[]).unwrap();
    assert_eq!(case.dim, 3);
    assert_eq!((&case.domain, &case.fluid[0].min, &case.fluid[0].max), (&shipped.domain, &shipped.fluid[0].min, &shipped.fluid[0].max));
    assert_eq!(case.wall, shipped.wall);
    assert_eq!(case.probe, shipped.probe);
    assert_eq!(case.physics.gravity, shipped.physics.gravity);
    assert!((case.sound_speed() / shipped.sound_speed() - 1.0).abs() < 0.01);
    sphi_core::setup::build::<3>(&case).unwrap();
}
