//! STL walls (issue 30, item 2): a cube read from an ASCII or a binary STL file lays the same
//! boundary particles as the box wall it describes, as an obstacle and as a container; a
//! run with an STL wall keeps a copy of the surface; bad meshes and files are errors that
//! name the key.

use sphi_core::case::Case;
use sphi_core::particles::Kind;
use std::path::{Path, PathBuf};

type Tri = [[f64; 3]; 3];

/// The 12 triangles of the box [lo, hi], counter-clockwise seen from outside.
fn cube(lo: [f64; 3], hi: [f64; 3]) -> Vec<Tri> {
    let c = |i: usize| [if i & 1 == 0 { lo[0] } else { hi[0] }, if i & 2 == 0 { lo[1] } else { hi[1] }, if i & 4 == 0 { lo[2] } else { hi[2] }];
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    quads.iter().flat_map(|q| [[c(q[0]), c(q[1]), c(q[2])], [c(q[0]), c(q[2]), c(q[3])]]).collect()
}

fn normal(t: &Tri) -> [f64; 3] {
    let (u, v) = ([t[1][0] - t[0][0], t[1][1] - t[0][1], t[1][2] - t[0][2]], [t[2][0] - t[0][0], t[2][1] - t[0][1], t[2][2] - t[0][2]]);
    let n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    n.map(|x| x / l)
}

fn write_ascii(path: &Path, tris: &[Tri]) {
    let mut s = String::from("solid cube\n");
    for t in tris {
        let n = normal(t);
        s += &format!("facet normal {} {} {}\n outer loop\n", n[0], n[1], n[2]);
        for v in t {
            s += &format!("  vertex {:e} {:e} {:e}\n", v[0], v[1], v[2]);
        }
        s += " endloop\nendfacet\n";
    }
    s += "endsolid cube\n";
    std::fs::write(path, s).unwrap();
}

fn write_binary(path: &Path, tris: &[Tri]) {
    let mut b = vec![0u8; 80];
    b.extend((tris.len() as u32).to_le_bytes());
    for t in tris {
        for x in normal(t).iter().chain(t.iter().flatten()) {
            b.extend((*x as f32).to_le_bytes());
        }
        b.extend([0u8, 0]);
    }
    std::fs::write(path, b).unwrap();
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphi-test-stl-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A 3D tank with a wall given as `wall` (TOML of a [[wall]] table's keys).
fn tank(wall: &str) -> String {
    format!(
        r#"
dim = 3
[domain]
min = [-0.15, -0.15, -0.15]
max = [0.65, 0.45, 0.5]
[particles]
spacing = 0.05
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.2, 0.3, 0.2]
[[wall]]
{wall}
[physics]
c = 14.0
[boundary]
force = "none"
pressure = "extrapolated"
[time]
end = 0.02
"#
    )
}

/// Positions (in μm) and normals of the boundary particles, sorted.
fn walls_of(case: &Case) -> Vec<([i64; 3], [i64; 3])> {
    let meshes = sphi_cli::mesh::load(case).unwrap();
    let w = sphi_core::setup::build_from::<3>(case, None, &meshes).unwrap();
    let p = w.particles();
    let mut v: Vec<_> = (0..p.len())
        .filter(|&i| p.kind[i] == Kind::FixedBoundary)
        .map(|i| (std::array::from_fn(|a| (p.pos[i][a] * 1e6).round() as i64), std::array::from_fn(|a| (p.normal[i][a] * 1e6).round() as i64)))
        .collect();
    v.sort();
    v
}

#[test]
fn an_stl_cube_lays_the_box_walls_particles() {
    let dir = tmp("cube");
    // an obstacle in the middle of a box container (closed), the cube in a file of each kind
    let (lo, hi) = ([0.3, 0.05, 0.0], [0.5, 0.2, 0.15]);
    let container = "box = { min = [0.0, 0.0, 0.0], max = [0.6, 0.3, 0.4] }";
    let boxed = tank(&format!("{container}\n[[wall]]\nbox = {{ min = {lo:?}, max = {hi:?}, solid = \"inside\" }}"));
    let reference = walls_of(&Case::from_toml_str(&boxed, &[]).unwrap());
    assert!(reference.len() > 1000, "{}", reference.len());
    for (kind, write) in [("ascii", write_ascii as fn(&Path, &[Tri])), ("binary", write_binary)] {
        let f = dir.join(format!("cube_{kind}.stl"));
        write(&f, &cube(lo, hi));
        let text = tank(&format!("{container}\n[[wall]]\nstl = {{ file = {:?} }}", f.display().to_string()));
        let got = walls_of(&Case::from_toml_str(&text, &[]).unwrap());
        // the same particles; the normals the same where the nearest point is on a face
        // (at edges and corners the box takes the diagonal, the mesh the pseudo-normal's
        // feature: both unit vectors into the solid)
        assert_eq!(got.len(), reference.len(), "{kind}");
        let pos = |v: &[([i64; 3], [i64; 3])]| v.iter().map(|x| x.0).collect::<Vec<_>>();
        assert_eq!(pos(&got), pos(&reference), "{kind}: boundary particles differ");
        let same_normal = got.iter().zip(&reference).filter(|(a, b)| a.1 == b.1).count();
        assert!(same_normal as f64 > 0.9 * got.len() as f64, "{kind}: {same_normal} of {} normals agree", got.len());
    }
    // the same surface as a container (solid outside; no open face), scaled from millimetres
    let mm = dir.join("tank_mm.stl");
    write_binary(&mm, &cube([0.0; 3], [600.0, 300.0, 400.0]));
    let text = tank(&format!("stl = {{ file = {:?}, solid = \"outside\", scale = 0.001 }}", mm.display().to_string()));
    let got = walls_of(&Case::from_toml_str(&text, &[]).unwrap());
    let reference = walls_of(&Case::from_toml_str(&tank(container), &[]).unwrap());
    assert_eq!(got.iter().map(|x| x.0).collect::<Vec<_>>(), reference.iter().map(|x| x.0).collect::<Vec<_>>(), "container");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_stl_walls_name_the_key() {
    let dir = tmp("bad");
    let container = "box = { min = [0.0, 0.0, 0.0], max = [0.6, 0.3, 0.4] }";
    let err = |file: &Path| {
        let text = tank(&format!("{container}\n[[wall]]\nstl = {{ file = {:?} }}", file.display().to_string()));
        let case = Case::from_toml_str(&text, &[]).unwrap();
        match sphi_cli::mesh::load(&case) {
            Err(e) => e.to_string(),
            Ok(m) => sphi_core::setup::build_from::<3>(&case, None, &m).err().map(|e| e.to_string()).unwrap_or_default(),
        }
    };
    let junk = dir.join("junk.stl");
    std::fs::write(&junk, "this is not a mesh\n").unwrap();
    let e = err(&junk);
    assert!(e.contains("`wall[1].stl.file`") && e.contains("not an STL"), "{e}");
    let e = err(&dir.join("missing.stl"));
    assert!(e.contains("`wall[1].stl.file`") && e.contains("cannot read"), "{e}");
    let open = dir.join("open.stl");
    write_ascii(&open, &cube([0.3, 0.05, 0.0], [0.5, 0.2, 0.15])[..11]);
    let e = err(&open);
    assert!(e.contains("`wall[1].stl.file`") && e.contains("open"), "{e}");
    // an STL wall in a 2D case, and a bad scale, are case errors
    let two_d = "[domain]\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]\n[particles]\nspacing = 0.1\n[[fluid]]\nmin = [0.0, 0.0]\nmax = [0.5, 0.5]\n[[wall]]\nstl = { file = \"x.stl\" }\n[physics]\nc = 10.0\n[time]\nend = 1.0\n";
    let e = Case::from_toml_str(two_d, &[]).unwrap_err().to_string();
    assert!(e.contains("`wall[0].stl`") && e.contains("dim = 3"), "{e}");
    let e = Case::from_toml_str(&tank("stl = { file = \"x.stl\", scale = -1.0 }"), &[]).unwrap_err().to_string();
    assert!(e.contains("`wall[0].stl.scale`"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_run_with_an_stl_wall_keeps_its_surface_and_resumes() {
    let dir = tmp("run");
    write_ascii(&dir.join("obstacle.stl"), &cube([0.3, 0.05, 0.0], [0.5, 0.2, 0.15]));
    let case = dir.join("case.toml");
    // the file named relative to the case file
    std::fs::write(&case, tank("box = { min = [0.0, 0.0, 0.0], max = [0.6, 0.3, 0.4], open = [\"+z\"] }\n[[wall]]\nstl = { file = \"obstacle.stl\" }")).unwrap();
    let out = dir.join("out");
    let run = |args: &[&str]| sphi_cli::run_with(args.iter().map(|s| s.to_string()), &mut || false);
    assert_eq!(run(&["sphi", case.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()]), 0);
    assert!(out.join("wall1.stl").exists(), "the run directory keeps the surface");
    std::fs::remove_file(dir.join("obstacle.stl")).unwrap();
    assert_eq!(run(&["sphi", "resume", out.to_str().unwrap(), "--set", "time.end=0.04", "--quiet"]), 0);
    let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "completed");
    assert!(s["simulated_time"].as_f64().unwrap() >= 0.04 - 1e-9);
    std::fs::remove_dir_all(&dir).ok();
}
