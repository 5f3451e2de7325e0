//! Errors of the Euler-spiral core: only bad input (non-finite numbers, a
//! wrong point count, a non-positive tolerance). Finite input never fails.

/// Why a segment could not be converted or flattened.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EulerError {
    #[error("segment has {0} points; expected 2 (line), 3 (quad) or 4 (cubic)")]
    PointCount(usize),
    #[error("segment point {index} is not finite: ({x}, {y})")]
    NonFinitePoint { index: usize, x: f32, y: f32 },
    #[error("tolerance {0} is not a finite positive number")]
    BadTolerance(f32),
    #[error("offset {0} is not finite")]
    BadOffset(f32),
}

pub(crate) fn check_tol(tol: f32) -> Result<(), EulerError> {
    if tol.is_finite() && tol > 0.0 {
        Ok(())
    } else {
        Err(EulerError::BadTolerance(tol))
    }
}
