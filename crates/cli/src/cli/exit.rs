//! Exit codes other than 1 for errors: a comparison that could not be made
//! (a golden or image missing, unreadable, not a PNG; an output that would
//! overwrite its golden) exits 2, as `cmp` and `diff` do for trouble, so a
//! script can tell "differs" (1) from "could not compare" (2).

/// An error that exits with `code` (its message is the inner error's).
#[derive(Debug)]
pub struct Coded {
    pub code: u8,
    pub error: anyhow::Error,
}

impl std::fmt::Display for Coded {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:#}", self.error)
    }
}

impl std::error::Error for Coded {}

/// `e`, exiting with 2.
pub fn trouble(e: anyhow::Error) -> anyhow::Error {
    anyhow::Error::new(Coded { code: 2, error: e })
}

/// The exit code of an error: its [`Coded`] code, else 1.
pub fn code_of(e: &anyhow::Error) -> u8 {
    e.chain()
        .find_map(|c| c.downcast_ref::<Coded>())
        .map_or(1, |c| c.code)
}

#[cfg(test)]
mod tests {
    use super::*;
    use anyhow::anyhow;

    #[test]
    fn codes_survive_context() {
        let e = trouble(anyhow!("cannot read")).context("g.png");
        assert_eq!(code_of(&e), 2);
        assert_eq!(format!("{e:#}"), "g.png: cannot read");
        assert_eq!(code_of(&anyhow!("plain")), 1);
    }
}
