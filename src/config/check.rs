//! Range checks on configuration values, keeping the first failure as a one-line message.

use std::fmt::Debug;

/// Collects the first out-of-range value of a configuration.
#[derive(Default)]
pub struct Check {
    first: Option<String>,
    /// Prepended to every key: the table that a nested configuration sits in.
    prefix: String,
}

impl Check {
    fn fail(&mut self, message: String) {
        let message = format!("{}{message}", self.prefix);
        self.first.get_or_insert(message);
    }

    /// Checks a configuration nested in table `table` (`sim` for `[sim.env]`), its keys named
    /// from the file's top.
    pub fn nested(&mut self, table: &str, f: impl FnOnce(&mut Check)) {
        let mut inner = Check {
            first: None,
            prefix: format!("{}{table}.", self.prefix),
        };
        f(&mut inner);
        if let Some(m) = inner.first {
            self.first.get_or_insert(m);
        }
    }

    /// `value` must lie in `[lo, hi]`.
    pub fn within<T: PartialOrd + Debug>(&mut self, key: &str, value: T, lo: T, hi: T) {
        if !(value >= lo && value <= hi) {
            self.fail(format!(
                "{key} = {value:?} is out of range: allowed {lo:?} ..= {hi:?}"
            ));
        }
    }

    /// `range` must be `[min, max]` with `min <= max`, both in `[lo, hi]`.
    pub fn range<T: PartialOrd + Debug + Copy>(&mut self, key: &str, range: [T; 2], lo: T, hi: T) {
        let ok = range[0] >= lo && range[1] <= hi && range[0] <= range[1];
        if !ok {
            self.fail(format!(
                "{key} = {range:?} is not allowed: expected [min, max] with {lo:?} <= min <= max <= {hi:?}"
            ));
        }
    }

    /// A free-form condition on one key.
    pub fn holds(&mut self, key: &str, ok: bool, what: &str) {
        if !ok {
            self.fail(format!("{key}: {what}"));
        }
    }

    /// The first failure, if any.
    pub fn into_error(self) -> Option<String> {
        self.first
    }
}
