//! The value checks every table's validation uses; each error names the key.

use super::{invalid, CaseError};

/// A finite number.
pub(crate) fn finite(key: &str, v: f64) -> Result<(), CaseError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(invalid(key, format!("must be a finite number, got {v}")))
    }
}

/// A finite number > 0.
pub(crate) fn positive(key: &str, v: f64) -> Result<(), CaseError> {
    finite(key, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(invalid(key, format!("must be positive, got {v}")))
    }
}

/// A finite number ≥ 0.
pub(crate) fn nonneg(key: &str, v: f64) -> Result<(), CaseError> {
    finite(key, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(key, format!("must be ≥ 0, got {v}")))
    }
}

/// serde's default for the flags that are on unless a case turns them off.
pub(crate) fn yes() -> bool {
    true
}

/// A point or vector of the case's dimension: `dim` finite components.
pub(crate) fn components(key: &str, v: &[f64], dim: usize) -> Result<(), CaseError> {
    if v.len() != dim {
        return Err(invalid(key, format!("needs {dim} components (dim = {dim}), got {}", v.len())));
    }
    for &x in v {
        finite(key, x)?;
    }
    Ok(())
}
