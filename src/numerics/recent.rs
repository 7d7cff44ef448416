//! The last few evaluations of an expensive function of one variable, so that a bracket search,
//! the root finder or minimiser started on it and the caller asking for the answer's value
//! share evaluations (argmin's Brent solvers evaluate the bracket ends themselves).

use std::cell::RefCell;

/// How many evaluations are kept.
const KEPT: usize = 8;

/// A small cache of the latest evaluations (the oldest drops out), keyed by the exact argument.
#[derive(Debug)]
pub struct Recent<T> {
    entries: RefCell<Vec<(f64, T)>>,
    misses: std::cell::Cell<u64>,
}

impl<T: Clone> Default for Recent<T> {
    fn default() -> Self {
        Self {
            entries: RefCell::new(Vec::with_capacity(KEPT)),
            misses: std::cell::Cell::new(0),
        }
    }
}

impl<T: Clone> Recent<T> {
    /// The value at `x`: the kept one if `x` was evaluated lately (bit-for-bit the same
    /// argument), else `f(x)`, kept.
    ///
    /// # Errors
    /// Whatever `f` returns (a failure is not kept).
    pub fn get<E>(&self, x: f64, f: impl FnOnce(f64) -> Result<T, E>) -> Result<T, E> {
        if let Some((_, v)) = self
            .entries
            .borrow()
            .iter()
            .find(|(k, _)| k.to_bits() == x.to_bits())
        {
            return Ok(v.clone());
        }
        self.misses.set(self.misses.get() + 1);
        let v = f(x)?;
        let mut e = self.entries.borrow_mut();
        if e.len() == KEPT {
            e.remove(0);
        }
        e.push((x, v.clone()));
        Ok(v)
    }

    /// Evaluations of `f` so far (the cost; hits are free).
    pub fn evaluations(&self) -> u64 {
        self.misses.get()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repeats_are_free_and_old_entries_fall_out() {
        let r = Recent::default();
        let calls = std::cell::Cell::new(0u64);
        let f = |x: f64| -> Result<f64, ()> {
            calls.set(calls.get() + 1);
            Ok(x * x)
        };
        assert_eq!(r.get(3.0, f), Ok(9.0));
        assert_eq!(r.get(3.0, f), Ok(9.0));
        assert_eq!(calls.get(), 1);
        for k in 0..KEPT {
            r.get(k as f64 + 10.0, f).unwrap();
        }
        assert_eq!(r.get(3.0, f), Ok(9.0));
        assert_eq!(calls.get(), 2 + KEPT as u64);
        assert_eq!(r.evaluations(), calls.get());
        // a failure is returned and not kept
        assert_eq!(r.get(-1.0, |_| Err::<f64, _>("bad")), Err("bad"));
        assert_eq!(r.get(-1.0, f), Ok(1.0));
    }
}
