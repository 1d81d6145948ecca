//! Reading the STL surfaces of a case's `[[wall]] stl` walls (ASCII or binary, with the
//! `stl_io` crate); the set-up checks them (closed, oriented, non-degenerate) and places them.

use sphi_core::case::{Case, CaseError};
use std::path::Path;

/// Every STL wall's triangles, by wall index, in the file's units.
pub fn load(case: &Case) -> Result<Vec<(usize, Vec<[[f64; 3]; 3]>)>, CaseError> {
    let mut out = Vec::new();
    for (k, w) in case.wall.iter().enumerate() {
        if let Some(m) = &w.stl {
            out.push((k, read(Path::new(&m.file), &format!("wall[{k}].stl.file"))?));
        }
    }
    Ok(out)
}

/// The triangles of one STL file.
pub fn read(path: &Path, key: &str) -> Result<Vec<[[f64; 3]; 3]>, CaseError> {
    let bad = |msg: String| CaseError::Invalid { key: key.to_string(), msg };
    let mut f = std::fs::File::open(path).map_err(|e| bad(format!("cannot read {}: {e}", path.display())))?;
    let mesh = stl_io::read_stl(&mut f).map_err(|e| bad(format!("{} is not an STL file that can be read: {e}", path.display())))?;
    if mesh.faces.is_empty() {
        return Err(bad(format!("{} holds no triangle", path.display())));
    }
    let v = |i: usize| -> [f64; 3] {
        let p = mesh.vertices[i];
        [p[0] as f64, p[1] as f64, p[2] as f64]
    };
    Ok(mesh.faces.iter().map(|t| [v(t.vertices[0]), v(t.vertices[1]), v(t.vertices[2])]).collect())
}
